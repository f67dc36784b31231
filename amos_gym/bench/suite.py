"""The benchmark run: train every contender on every task and seed, then evaluate them all the
same way (:func:`amos_gym.rollout.evaluate` / :func:`~amos_gym.rollout.evaluate_policy`).

A job is (task, contender, training seed); the paper's controllers have no training and one
job each. A job trains (evolution through :func:`evolve.api.evolve`, RL through
:mod:`.agents`), then runs ``evaluation.episodes`` deterministic episodes on the held-out
seeds ``evaluation.seed + i`` (and, on obstacle tasks, the held-out arenas
``evaluation.arena_seed + i``) under every robustness condition, and writes
``eval/<task>/<contender>/<seed>.json`` atomically. Jobs run on ``workers`` processes. A run
that stopped (Ctrl-C stops the running jobs at once) is resumed by running the same folder
again: finished jobs are skipped, unfinished training continues from its checkpoint.

Folder: ``config.yaml`` (resolved), ``train/<task>/<contender>/<seed>/`` (evolution run folders
or RL training folders), ``eval/...``, then the report (:mod:`.report`).
"""

from __future__ import annotations

import json
import signal
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path
from typing import Any

import numpy as np

from amos_gym.bench.conditions import conditions, key
from amos_gym.bench.contenders import OBJECTIVE, kind_of
from amos_gym.records import write_json

#: Metrics kept per episode (names of :data:`amos_gym.rollout.metrics.METRICS`).
METRICS = ("episode_return", "forward_velocity", "distance", "cost_of_transport", "fell",
           "collision_events", "stuck_time", "ground_covered", "duration")  # fmt: skip


@dataclass(frozen=True)
class Job:
    task: str
    contender: str
    seed: int | None  # None: no training (the paper's controller)

    @property
    def tag(self) -> str:
        return "paper" if self.seed is None else f"seed{self.seed}"

    def train_dir(self, out: Path) -> Path:
        return out / "train" / self.task / self.contender / self.tag

    def eval_file(self, out: Path) -> Path:
        return out / "eval" / self.task / self.contender / f"{self.tag}.json"


def jobs(cfg: dict[str, Any]) -> list[Job]:
    """Every job of a config, the costliest kinds first (so that workers finish together)."""
    out = []
    for cname, c in cfg["contenders"].items():
        for t in c["tasks"]:
            seeds = cfg["train_seeds"] if kind_of(cfg, cname).trains else [None]
            out += [Job(t, cname, s) for s in seeds]
    return sorted(out, key=lambda j: kind_of(cfg, j.contender).cost)


# ---------------------------------------------------------------------------- tasks
def eval_task(cfg: dict[str, Any], job: Job, env_kwargs: dict[str, Any]):
    """The :class:`~amos_gym.rollout.Task` a contender is evaluated on (its kind names the
    controller: ENS3's networks are sensor-driven, so they run as ``sensor`` on every task)."""
    from amos_gym.rollout import Task

    t = cfg["tasks"][job.task]
    controller = kind_of(cfg, job.contender).controller(t)
    return Task(t["env_id"], float(t["seconds"]), controller, OBJECTIVE, env_kwargs)


def heldout(cfg: dict[str, Any], task: Any) -> tuple[list[int], list[dict[str, Any]] | None]:
    """Held-out episode seeds and, for obstacle tasks, held-out arenas as reset options."""
    from amos_gym.envs.obstacles import ObstaclesScenario

    ev = cfg["evaluation"]
    seeds = [ev["seed"] + i for i in range(ev["episodes"])]
    if isinstance(task.scenario(), ObstaclesScenario):
        return seeds, [{"arena_seed": ev["arena_seed"] + i} for i in range(ev["episodes"])]
    return seeds, None


# ---------------------------------------------------------------------------- training
def train(cfg: dict[str, Any], out: Path, job: Job) -> dict[str, Any]:
    """Train (or finish training) one job; ``{env_steps, wall_time}``."""
    task = eval_task(cfg, job, dict(cfg["tasks"][job.task]["env_kwargs"]))
    return kind_of(cfg, job.contender).train(cfg, job, out, task.steps)


def run_job(cfg: dict[str, Any], out: str | Path, job: Job) -> dict[str, Any]:
    """Train and evaluate one job; writes and returns its eval record."""
    out = Path(out)
    path = job.eval_file(out)
    if path.is_file():
        return json.loads(path.read_text())
    trained = train(cfg, out, job)
    f = kind_of(cfg, job.contender).evaluator(cfg, job, out)
    t = cfg["tasks"][job.task]
    done: dict[tuple, dict[str, Any]] = {}
    record: dict[str, Any] = {"task": job.task, "contender": job.contender, "seed": job.seed,
                              "kind": cfg["contenders"][job.contender]["kind"],
                              "training": trained, "conditions": {}}  # fmt: skip
    t0 = time.perf_counter()
    for name, kwargs in conditions(t["env_kwargs"], cfg["conditions"]).items():
        k = key(kwargs)
        if k not in done:
            task = eval_task(cfg, job, kwargs)
            seeds, opts = heldout(cfg, task)
            ev = f(task, seeds, opts)
            done[k] = {
                "env_kwargs": kwargs,
                "seeds": list(ev.seeds),
                "arena_seeds": None if opts is None else [o["arena_seed"] for o in opts],
                "env_steps": ev.env_steps,
                "wall_time": round(ev.wall_time, 3),
                "metrics": {m: ev.metrics[m][0].tolist() for m in METRICS},
            }
        record["conditions"][name] = done[k]
    record["eval_wall_time"] = round(time.perf_counter() - t0, 3)
    write_json(path, record)
    return record


def _worker(cfg: dict[str, Any], out: str, job: Job) -> tuple[Job, str | None]:
    import torch

    torch.set_num_threads(1)  # one job per core: the workers are the parallelism
    try:
        run_job(cfg, out, job)
        return job, None
    except Exception:  # one failed job must not lose the others; reported at the end
        return job, traceback.format_exc()


def _ignore_ctrl_c() -> None:
    """A pool worker leaves Ctrl-C to the main process, which stops it (:func:`_stop`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel the waiting jobs and end the running ones now: every record is written
    atomically, so a job killed half-way leaves its checkpoints and no eval record."""
    pool.shutdown(wait=False, cancel_futures=True)
    terminate = getattr(pool, "terminate_workers", None)  # Python >= 3.14
    if terminate is not None:
        terminate()
        return
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for proc in procs:
        proc.terminate()
    for proc in procs:
        proc.join(10)


def run(cfg: dict[str, Any], out: str | Path, progress: bool = True) -> list[tuple[Job, str]]:
    """Every job of ``cfg`` not yet done in ``out``; returns the failures (job, traceback). A
    ``KeyboardInterrupt`` stops the running jobs and propagates (the folder resumes)."""
    from tqdm import tqdm

    out = Path(out)
    todo = [j for j in jobs(cfg) if not j.eval_file(out).is_file()]
    failures: list[tuple[Job, str]] = []
    bar = tqdm(total=len(jobs(cfg)), initial=len(jobs(cfg)) - len(todo), unit="job",
               desc=cfg["name"], disable=None if progress else True)  # fmt: skip
    try:
        if cfg["workers"] == 1:
            for j in todo:
                job, err = _worker(cfg, str(out), j)
                bar.update()
                if err:
                    failures.append((job, err))
        else:
            ctx = get_context("forkserver")
            pool = ProcessPoolExecutor(cfg["workers"], mp_context=ctx, initializer=_ignore_ctrl_c)
            try:
                futs = [pool.submit(_worker, cfg, str(out), j) for j in todo]
                for fut in as_completed(futs):
                    job, err = fut.result()
                    bar.set_postfix_str(f"{job.task}/{job.contender}/{job.tag}")
                    bar.update()
                    if err:
                        failures.append((job, err))
            except BaseException:
                _stop(pool)
                raise
            pool.shutdown()
    finally:
        bar.close()
    return failures


def finished(cfg: dict[str, Any], out: str | Path) -> list[Job]:
    """The jobs of ``cfg`` whose eval record is in ``out``."""
    return [j for j in jobs(cfg) if j.eval_file(Path(out)).is_file()]


def records(out: str | Path) -> list[dict[str, Any]]:
    """Every finished job's eval record in ``out``."""
    return [json.loads(p.read_text()) for p in sorted(Path(out).glob("eval/*/*/*.json"))]


def summary(values: list[float]) -> tuple[float, float]:
    """(mean, std) of finite values (NaN, NaN if none)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return (float(v.mean()), float(v.std())) if v.size else (float("nan"), float("nan"))
