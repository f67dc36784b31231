"""Training rates of the benchmark's contenders, and the full profile's wall time from them.

Each trainable (contender, task) pair of a bench config trains once for a short budget through
the suite's own code (``amos_gym.bench.suite.train``: evolution through ``evolve.api.evolve``,
RL through ``amos_gym.bench.agents``) in a temporary folder, one core, and its env steps per
CPU second are measured. The estimate multiplies each job's budget by its pair's rate, adds the
held-out evaluation (episodes x conditions x steps at the paper controller's evaluate rate) and
divides by the workers. ::

    python benchmarks/bench_rates.py configs/bench.yaml [--steps 20000] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.bench.conditions import conditions
from amos_gym.bench.config import load_config
from amos_gym.bench.contenders import kind_of
from amos_gym.bench.suite import Job, eval_task, heldout, jobs, train


def _short(cfg: dict, contender: str, task: str, steps: int) -> dict:
    """``cfg`` with one job's budget cut to ``steps`` and no snapshots."""
    c = json.loads(json.dumps(cfg))
    c["contenders"][contender]["budgets"][task] = steps
    c["snapshots"] = []
    c["checkpoint_every"] = steps
    return c


def rates(cfg: dict, steps: int) -> dict[tuple[str, str], float]:
    """Env steps per CPU second of every trainable (contender, task) pair."""
    import torch

    torch.set_num_threads(1)
    out: dict[tuple[str, str], float] = {}
    for cname, c in cfg["contenders"].items():
        if not kind_of(cfg, cname).trains:
            continue
        for t in c["tasks"]:
            # SAC: one gradient step per env step after its random start (~60 steps/s)
            n = min(steps, 10_000) if c["kind"] == "sac" else steps
            short = _short(cfg, cname, t, n)
            with tempfile.TemporaryDirectory() as d:
                c0 = time.process_time()
                res = train(short, Path(d), Job(t, cname, 0))
                cpu = time.process_time() - c0
            out[cname, t] = res["env_steps"] / cpu
            print(f"{cname:>14} {t:<15} {out[cname, t]:8.0f} env steps/s")
    return out


def eval_rate(cfg: dict) -> dict[str, float]:
    """Env steps per CPU second of the paper controller's held-out evaluation per task."""
    out = {}
    for t, spec in cfg["tasks"].items():
        job = Job(t, "paper", None)
        f = kind_of(cfg, "paper").evaluator(cfg, job, Path("."))
        task = eval_task(cfg, job, {**spec["env_kwargs"], **spec["eval_kwargs"]},
                         spec["eval_seconds"])  # fmt: skip
        seeds, opts, phases = heldout(cfg, task)
        c0 = time.process_time()
        ev = f(task, seeds, opts, phases)
        out[t] = ev.env_steps / (time.process_time() - c0)
    return out


def estimate(cfg: dict, r: dict, ev: dict) -> dict:
    """Core seconds of every job's training and evaluation, and the wall time on the workers."""
    train_s = eval_s = 0.0
    for job in jobs(cfg):
        spec = cfg["tasks"][job.task]
        n_cond = len(conditions({**spec["env_kwargs"], **spec["eval_kwargs"]},
                                cfg["conditions"], cfg.get("randomized")))  # fmt: skip
        steps = round(spec["eval_seconds"] / 0.04) * cfg["evaluation"]["episodes"]
        if kind_of(cfg, job.contender).trains:
            b = cfg["contenders"][job.contender]["budgets"][job.task]
            train_s += b / r[job.contender, job.task]
            n_cond += sum(1 for s in cfg["snapshots"] if s < b)
        eval_s += n_cond * steps / ev[job.task]
    return {"train_core_hours": train_s / 3600, "eval_core_hours": eval_s / 3600,
            "wall_hours": (train_s + eval_s) / 3600 / cfg["workers"]}  # fmt: skip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("config")
    p.add_argument("--steps", type=int, default=20_000)
    p.add_argument("--json")
    a = p.parse_args()
    cfg = load_config(a.config)
    r, ev = rates(cfg, a.steps), eval_rate(cfg)
    est = estimate(cfg, r, ev)
    print(
        f"{len(jobs(cfg))} jobs: training {est['train_core_hours']:.1f} core-hours, evaluation "
        f"{est['eval_core_hours']:.1f}; {est['wall_hours']:.1f} h on {cfg['workers']} workers"
    )
    if a.json:
        Path(a.json).write_text(
            json.dumps(
                {
                    "rates": {f"{c}/{t}": v for (c, t), v in r.items()},
                    "eval_rates": ev,
                    "estimate": est,
                },
                indent=1,
            )
        )


if __name__ == "__main__":
    main()
