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
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path
from typing import Any

import numpy as np

from amos_gym.bench.conditions import conditions, key
from amos_gym.bench.config import EVOLUTION, RL
from amos_gym.records import write_json

#: Metrics kept per episode (names of :data:`amos_gym.rollout.metrics.METRICS`).
METRICS = ("episode_return", "forward_velocity", "distance", "cost_of_transport", "fell",
           "collision_events", "stuck_time", "ground_covered", "duration")  # fmt: skip
#: What the evolution contenders maximise: the task's return, as RL does.
OBJECTIVE = "episode_return"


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
    order = {"sac": 0, "residual": 1, "ppo": 2, "ens3": 3, "cmaes": 4, "paper": 5}
    out = []
    for cname, c in cfg["contenders"].items():
        for t in c["tasks"]:
            seeds = [None] if c["kind"] == "paper" else cfg["train_seeds"]
            out += [Job(t, cname, s) for s in seeds]
    return sorted(out, key=lambda j: order[cfg["contenders"][j.contender]["kind"]])


# ---------------------------------------------------------------------------- tasks
def eval_task(cfg: dict[str, Any], job: Job, env_kwargs: dict[str, Any]):
    """The :class:`~amos_gym.rollout.Task` a contender is evaluated on (ENS3's networks are
    sensor-driven controllers, so they run as ``sensor`` on every task)."""
    from amos_gym.rollout import Task

    t = cfg["tasks"][job.task]
    kind = cfg["contenders"][job.contender]["kind"]
    controller = "sensor" if kind == "ens3" else t["controller"]
    return Task(t["env_id"], float(t["seconds"]), controller, OBJECTIVE, env_kwargs)


def heldout(cfg: dict[str, Any], task: Any) -> tuple[list[int], list[dict[str, Any]] | None]:
    """Held-out episode seeds and, for obstacle tasks, held-out arenas as reset options."""
    from amos_gym.envs.obstacles import ObstaclesScenario

    ev = cfg["evaluation"]
    seeds = [ev["seed"] + i for i in range(ev["episodes"])]
    if isinstance(task.scenario(), ObstaclesScenario):
        return seeds, [{"arena_seed": ev["arena_seed"] + i} for i in range(ev["episodes"])]
    return seeds, None


def hyperparams(cfg: dict[str, Any], job: Job):
    """The RL Zoo section of an RL job, with the contender's overrides and the budget."""
    from amos_gym.bench import zoo

    c = cfg["contenders"][job.contender]
    env_id = cfg["tasks"][job.task]["env_id"]
    hp = zoo.load(c["hyperparams"], RL[c["kind"]], env_id)
    section = {**hp.raw, **c["override"], "n_timesteps": cfg["budget"]}
    return zoo.parse(section, RL[c["kind"]], env_id)


def evolve_config(cfg: dict[str, Any], job: Job, steps: int) -> dict[str, Any]:
    """The evolution config (:mod:`evolve.config` keys) of an evolution job, its generations
    sized to the budget: ``budget // ((popsize * seeds + 1) * steps)`` generations, each
    ``popsize`` candidates on the training seeds and the generation's best once more on one
    held-out seed."""
    t, c = cfg["tasks"][job.task], cfg["contenders"][job.contender]
    kind, seed = c["kind"], int(job.seed)
    n = int(t["evolve"]["seeds"])
    per_gen = (c["popsize"] * n + 1) * steps
    search: dict[str, Any] = {"start": "paper"}
    if kind == "ens3":
        search["empty"] = list(t["evolve"]["empty"])
        if t["evolve"]["frozen"] is not None:
            search["frozen"] = list(t["evolve"]["frozen"])
        strategy = {"name": "ens3", "popsize": c["popsize"]}
    else:
        search["params"] = list(t["evolve"]["params"])
        strategy = {"name": "cmaes", "popsize": c["popsize"], "sigma0": c["sigma0"]}
    return {
        "name": f"{job.task}_{job.contender}_{job.tag}",
        "seed": seed,
        "generations": max(1, cfg["budget"] // per_gen),
        "task": {
            "env_id": t["env_id"],
            "seconds": float(t["seconds"]),
            "controller": "sensor" if kind == "ens3" else t["controller"],
            "objective": OBJECTIVE,
            "env_kwargs": dict(t["env_kwargs"]),
        },
        "search": search,
        "strategy": strategy,
        # training episodes: seeds 100 * seed + i, never the held-out ones (>= evaluation.seed)
        "evaluation": {
            "seeds": [100 * seed + i for i in range(n)],
            "heldout_seeds": [100 * seed + 50],
            "threads": 1,
            "chunk_size": c["popsize"],
        },
        "backend": {"name": "serial", "workers": 1},
    }


def _evolve(d: Path, ecfg: dict[str, Any]) -> dict[str, Any]:
    """Run (or continue, from its checkpoint) the evolution ``ecfg`` in ``d`` through
    :func:`evolve.api.evolve`; ``{env_steps, wall_time}`` of its result."""
    from evolve.api import evolve
    from evolve.config import resolve

    res = evolve(resolve(ecfg), d, resume=True)
    return {"env_steps": res.env_steps, "wall_time": round(res.wall_time, 3)}


# ---------------------------------------------------------------------------- training
def train(cfg: dict[str, Any], out: Path, job: Job) -> dict[str, Any]:
    """Train (or finish training) one job; ``{env_steps, wall_time}``."""
    kind = cfg["contenders"][job.contender]["kind"]
    if kind == "paper":
        return {"env_steps": 0, "wall_time": 0.0}
    d = job.train_dir(out)
    task = eval_task(cfg, job, dict(cfg["tasks"][job.task]["env_kwargs"]))
    if kind in EVOLUTION:
        return _evolve(d, evolve_config(cfg, job, task.steps))
    from amos_gym.bench import agents

    hp = hyperparams(cfg, job)
    res = agents.train(d, hp, dict(cfg["tasks"][job.task]["env_kwargs"]), task.steps,
                       int(job.seed), cfg["budget"], cfg["checkpoint_every"])  # fmt: skip
    return {"env_steps": res["env_steps"], "wall_time": res["wall_time"]}


def _evaluator(cfg: dict[str, Any], out: Path, job: Job) -> Callable[[Any, list, Any], Any]:
    """``f(task, seeds, options) -> Evaluation`` for the job's trained contender."""
    from amos_gym.rollout import evaluate, evaluate_policy

    c = cfg["contenders"][job.contender]
    kind = c["kind"]
    if kind == "paper":
        from amos_gym.experiments.presets import variant

        params = variant(c["preset"])
        return lambda task, seeds, opts: evaluate(task, [params], seeds, threads=1, options=opts)
    d = job.train_dir(out)
    if kind in EVOLUTION:
        best = d / "best.json"
        return lambda task, seeds, opts: evaluate(task, [best], seeds, threads=1, options=opts)
    from amos_gym.bench import agents

    hp = hyperparams(cfg, job)
    return lambda task, seeds, opts: evaluate_policy(
        task, lambda rows: agents.batch_policy(d, hp, rows), seeds, threads=1, options=opts
    )


def run_job(cfg: dict[str, Any], out: str | Path, job: Job) -> dict[str, Any]:
    """Train and evaluate one job; writes and returns its eval record."""
    out = Path(out)
    path = job.eval_file(out)
    if path.is_file():
        return json.loads(path.read_text())
    trained = train(cfg, out, job)
    f = _evaluator(cfg, out, job)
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
