"""The benchmark run: train every contender on every task and seed, then evaluate them all the
same way (:func:`amos_gym.rollout.evaluate` / :func:`~amos_gym.rollout.evaluate_policy`).

A job is (task, contender, training seed); the paper's controllers and the standing baseline
have no training and one job each. A job trains (evolution through :func:`evolve.api.evolve`,
RL through :mod:`.agents`) for its budget, keeping its controller at the config's snapshots,
then runs ``evaluation.episodes`` deterministic episodes (of the task's ``eval_seconds``, with
its ``eval_kwargs``) on the held-out seeds ``evaluation.seed + i`` under every robustness
condition, and each snapshot's controller on the same episodes at nominal, and writes
``eval/<task>/<contender>/<seed>.json`` atomically. Held-out episodes differ in more than their
start noise: on obstacle tasks each has its held-out arena ``evaluation.arena_seed + i``;
walking episodes start at a heading uniform in [-pi, pi) and a position uniform in
+-``evaluation.position`` m (drawn from the episode seed; ``evaluation.start``); and the
controllers' CPGs start at a phase seeded by the episode seed (``evaluation.phases``).
Jobs run on ``workers`` processes. A run that stopped (Ctrl-C stops the running jobs at
once) is resumed by running the same folder again: finished jobs are skipped, unfinished
training continues from its checkpoint. With a time limit (``amos bench --time-limit``) the
run starts no job whose estimated time (:func:`estimated_seconds`: the wall time of the run's
finished jobs of the same task and contender, else the training time its kind's rate gives)
would end after it, so a session of known length ends between jobs.

Folder: ``config.yaml`` (resolved), ``train/<task>/<contender>/<seed>/`` (evolution run folders
or RL training folders), ``eval/...``, then the report (:mod:`.report`).
"""

from __future__ import annotations

import json
import signal
import time
import traceback
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path
from typing import Any

import numpy as np

from amos_gym.bench.conditions import conditions, key
from amos_gym.bench.contenders import OBJECTIVE, SAMPLED_SEED, job_cost, kind_of
from amos_gym.records import now, write_json

#: Metrics kept per episode (names of :data:`amos_gym.rollout.metrics.METRICS`).
METRICS = ("episode_return", "forward_velocity", "distance", "cost_of_transport", "fell",
           "collision_events", "stuck_time", "ground_covered", "duration",
           "x_position")  # fmt: skip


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
    """Every job of a config, in :func:`~.contenders.job_cost` order (the untrained baselines,
    then the trained jobs shortest first)."""
    out = []
    for cname, c in cfg["contenders"].items():
        for t in c["tasks"]:
            seeds = cfg["train_seeds"] if kind_of(cfg, cname).trains else [None]
            out += [Job(t, cname, s) for s in seeds]
    return sorted(out, key=lambda j: job_cost(cfg, j))


# ---------------------------------------------------------------------------- tasks
def eval_task(
    cfg: dict[str, Any], job: Job, env_kwargs: dict[str, Any], seconds: float | None = None
):
    """The :class:`~amos_gym.rollout.Task` a contender runs on (its kind names the controller:
    ENS3's networks are sensor-driven, so they run as ``sensor`` on every task; a ``paper``
    contender's ``reflexes`` are the controller's); ``seconds``: default the training
    episodes'."""
    from amos_gym.rollout import Task

    t, c = cfg["tasks"][job.task], cfg["contenders"][job.contender]
    kind = kind_of(cfg, job.contender)
    reflexes = c.get("reflexes", False) if kind.family == "paper" else False
    return Task(t["env_id"], float(seconds or t["seconds"]), kind.controller(t), OBJECTIVE,
                env_kwargs, reflexes=reflexes)  # fmt: skip


def is_walking(task: Any) -> bool:
    from amos_gym.envs.walk import WalkScenario

    return isinstance(task.scenario(), WalkScenario)


def heldout(
    cfg: dict[str, Any], task: Any
) -> tuple[list[int], list[dict[str, Any]] | None, list[int] | None]:
    """Held-out episode seeds, their reset options (obstacle tasks: held-out arenas; walking
    tasks: a start heading and position drawn from the seed) and the controllers' CPG phase
    seeds (the episode seeds, or None)."""
    from amos_gym.envs.obstacles import ObstaclesScenario

    ev = cfg["evaluation"]
    seeds = [ev["seed"] + i for i in range(ev["episodes"])]
    phases = list(seeds) if ev.get("phases", False) else None
    if isinstance(task.scenario(), ObstaclesScenario):
        return seeds, [{"arena_seed": ev["arena_seed"] + i} for i in range(len(seeds))], phases
    if ev.get("start", False) and is_walking(task):
        return seeds, [start_options(s, float(ev["position"])) for s in seeds], phases
    return seeds, None, phases


def start_options(seed: int, position: float) -> dict[str, Any]:
    """A walking episode's start, drawn from its seed: heading U[-pi, pi), position U(+-p)^2."""
    rng = np.random.default_rng([int(seed), 1])  # a stream of its own beside the env's
    heading = float(rng.uniform(-np.pi, np.pi))
    x, y = (float(v) for v in rng.uniform(-position, position, 2))
    return {"heading": heading, "position": (x, y)}


# ---------------------------------------------------------------------------- training
def train(cfg: dict[str, Any], out: Path, job: Job) -> dict[str, Any]:
    """Train (or finish training) one job; ``{env_steps, wall_time, budget, snapshots}``."""
    task = eval_task(cfg, job, dict(cfg["tasks"][job.task]["env_kwargs"]))
    return kind_of(cfg, job.contender).train(cfg, job, out, task.steps)


def _evaluated(ev: Any, task: Any, opts: list | None, phases: list | None) -> dict[str, Any]:
    """An evaluation's record; on rough terrain with ``progress``: the trunk's final x over
    the episode length (m/s; an episode that ended early keeps the x it reached)."""
    from amos_gym.envs.rough import RoughScenario

    metrics = {m: ev.metrics[m][0].tolist() for m in METRICS}
    if isinstance(task.scenario(), RoughScenario):
        metrics["progress"] = (ev.metrics["x_position"][0] / task.seconds).tolist()
    return {
        "seeds": list(ev.seeds),
        "options": opts,
        "phases": phases,
        "env_steps": ev.env_steps,
        "wall_time": round(ev.wall_time, 3),
        "metrics": metrics,
    }


def run_job(
    cfg: dict[str, Any], out: str | Path, job: Job, start: int | None = None
) -> dict[str, Any]:
    """Train and evaluate one job; writes and returns its eval record. Its ``run`` entry says
    when the job began and finished (UTC) and under which start of the run (``start``: the
    index in ``starts.json``, whose entry names the code version and machine)."""
    out = Path(out)
    path = job.eval_file(out)
    if path.is_file():
        return json.loads(path.read_text())
    began = now()
    trained = train(cfg, out, job)
    f = kind_of(cfg, job.contender).evaluator(cfg, job, out)
    t = cfg["tasks"][job.task]
    nominal = {**t["env_kwargs"], **t["eval_kwargs"]}
    done: dict[tuple, dict[str, Any]] = {}
    record: dict[str, Any] = {"task": job.task, "contender": job.contender, "seed": job.seed,
                              "kind": cfg["contenders"][job.contender]["kind"],
                              "training": trained, "conditions": {}, "snapshots": []}  # fmt: skip
    t0 = time.perf_counter()
    grid = conditions(nominal, cfg["conditions"], cfg.get("randomized"))
    for name, kwargs in grid.items():
        k = key(kwargs)
        if k not in done:
            task = eval_task(cfg, job, kwargs, t["eval_seconds"])
            seeds, opts, phases = heldout(cfg, task)
            ev = f(task, seeds, opts, phases)
            done[k] = {"env_kwargs": kwargs, **_evaluated(ev, task, opts, phases)}
        record["conditions"][name] = done[k]
    task = eval_task(cfg, job, nominal, t["eval_seconds"])
    seeds, opts, phases = heldout(cfg, task)
    for snap in trained.get("snapshots", []):
        ev = f(task, seeds, opts, phases, snapshot=snap["budget"])
        record["snapshots"].append(
            {**snap, "metrics": _evaluated(ev, task, opts, phases)["metrics"]}
        )
    sampled = kind_of(cfg, job.contender).sampled_evaluator(cfg, job, out)
    if sampled is not None:  # the side check: SB3 agents with their action noise, at nominal
        ev = sampled(task, seeds, opts, phases)
        record["sampled"] = {"torch_seed": SAMPLED_SEED, **_evaluated(ev, task, opts, phases)}
    record["eval_wall_time"] = round(time.perf_counter() - t0, 3)
    record["run"] = {"start": start, "began": began, "finished": now()}
    write_json(path, record)
    return record


def _worker(
    cfg: dict[str, Any], out: str, job: Job, start: int | None = None
) -> tuple[Job, str | None]:
    import torch

    torch.set_num_threads(1)  # one job per core: the workers are the parallelism
    try:
        run_job(cfg, out, job, start)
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


def estimated_seconds(
    cfg: dict[str, Any], job: Job, done: list[dict[str, Any]] | None = None
) -> float:
    """A job's estimated wall seconds. Where ``done`` (the run's eval records, :func:`records`)
    holds finished jobs of its task and contender: the longest of their wall times (training and
    evaluation, as recorded). Else its training on one core (its budget over its kind's
    ``rate``, the estimate that orders the jobs; 0 for the untrained ones), which leaves out its
    evaluation."""
    same = [r for r in done or () if (r["task"], r["contender"]) == (job.task, job.contender)]
    walls = [(r.get("training") or {}).get("wall_time", 0.0) + r.get("eval_wall_time", 0.0)
             for r in same]  # fmt: skip
    return float(max(walls)) if walls else job_cost(cfg, job)[1]


def run(
    cfg: dict[str, Any],
    out: str | Path,
    progress: bool = True,
    time_limit: float | None = None,
    left: list[Job] | None = None,
    start: int | None = None,
) -> list[tuple[Job, str]]:
    """Every job of ``cfg`` not yet done in ``out``; returns the failures (job, traceback). A
    ``KeyboardInterrupt`` stops the running jobs and propagates (the folder resumes).

    ``time_limit`` (seconds from now): start no job after it, nor one whose
    :func:`estimated_seconds` (from this run's finished jobs where it has some) would end after
    it, but a later, shorter one that fits; the running jobs finish. The jobs not started
    are appended to ``left`` (a later ``--resume`` runs them): a session or a cluster
    allocation of known length ends without cutting a job off half-way. ``start``: this
    start's index in ``starts.json`` (:func:`.report.log_start`), recorded by every job."""
    from tqdm import tqdm

    out = Path(out)
    todo = [j for j in jobs(cfg) if not j.eval_file(out).is_file()]
    end = None if time_limit is None else time.monotonic() + float(time_limit)

    def take() -> Job | None:
        """The first queued job that fits in the time left (removed from the queue)."""
        if end is None:
            return queue.pop(0) if queue else None
        done = records(out)
        for i, job in enumerate(queue):
            if time.monotonic() + estimated_seconds(cfg, job, done) <= end:
                return queue.pop(i)
        return None

    failures: list[tuple[Job, str]] = []
    bar = tqdm(total=len(jobs(cfg)), initial=len(jobs(cfg)) - len(todo), unit="job",
               desc=cfg["name"], disable=None if progress else True)  # fmt: skip
    queue = list(todo)  # shortest first
    try:
        if cfg["workers"] == 1:
            while (job := take()) is not None:
                job, err = _worker(cfg, str(out), job, start)
                bar.update()
                if err:
                    failures.append((job, err))
        else:
            ctx = get_context("forkserver")
            pool = ProcessPoolExecutor(cfg["workers"], mp_context=ctx, initializer=_ignore_ctrl_c)
            try:
                running = set()
                while queue or running:
                    while len(running) < cfg["workers"] and (job := take()) is not None:
                        running.add(pool.submit(_worker, cfg, str(out), job, start))
                    if not running:
                        break  # what is left does not fit
                    done, running = wait(running, return_when=FIRST_COMPLETED)
                    for fut in done:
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
    if left is not None:
        left += queue
    return failures


def finished(cfg: dict[str, Any], out: str | Path) -> list[Job]:
    """The jobs of ``cfg`` whose eval record is in ``out``."""
    return [j for j in jobs(cfg) if j.eval_file(Path(out)).is_file()]


def records(out: str | Path) -> list[dict[str, Any]]:
    """Every finished job's eval record in ``out``."""
    return [json.loads(p.read_text()) for p in sorted(Path(out).glob("eval/*/*/*.json"))]


def summary(values: list[float]) -> tuple[float, float]:
    """(mean, std with ddof = 1) of finite values (NaN, NaN if none; std NaN for one value)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if not v.size:
        return float("nan"), float("nan")
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else float("nan")
