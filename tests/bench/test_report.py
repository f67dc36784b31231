"""report.write on a synthetic results folder: 5 seeds x 2 tasks x (stand, paper, cmaes, ppo),
with snapshots, learning curves and two conditions."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

METRICS = ("episode_return", "forward_velocity", "distance", "cost_of_transport", "fell",
           "collision_events", "stuck_time", "ground_covered", "duration")  # fmt: skip
TASKS = {"wd06_walk": ("AmosWD06-v0", 290.0), "wd08_walk": ("AmosWD08-v0", 320.0)}
STAND = 180.0
#: mean return per contender on top of the task's paper return (trained: + seed noise)
LEVEL = {"cmaes": 50.0, "ppo": -60.0}
BUDGET = 300_000
SNAPSHOTS = [100_000, 300_000]


def synthetic_config() -> dict[str, Any]:
    tasks = {t: {"env_id": env, "seconds": 10.0, "eval_seconds": 10.0, "controller": "forward",
                 "env_kwargs": {}, "paper": {"speed": 0.065}}
             for t, (env, _) in TASKS.items()}  # fmt: skip
    every = list(TASKS)
    return {
        "name": "synthetic", "profile": "quick", "tasks": tasks,
        "contenders": {
            "stand": {"kind": "stand", "tasks": every, "budgets": {}},
            "paper": {"kind": "paper", "preset": "paper", "tasks": every, "budgets": {}},
            "cmaes": {"kind": "cmaes", "tasks": every, "budgets": dict.fromkeys(every, BUDGET),
                      "popsize": 8, "sigma0": 0.15},
            "ppo": {"kind": "ppo", "tasks": every, "budgets": dict.fromkeys(every, BUDGET),
                    "hyperparams": "configs/rl/ppo.yml", "override": {}},
        },
        "train_seeds": [0, 1, 2, 3, 4], "snapshots": SNAPSHOTS,
        "evaluation": {"episodes": 4, "seed": 10000, "arena_seed": 20000},
        "conditions": {"randomized": {"randomize": True}},
    }  # fmt: skip


def _metrics(rng: np.random.Generator, ret: float, n: int = 4) -> dict[str, list[float]]:
    m = {k: rng.uniform(0, 1, n).round(4).tolist() for k in METRICS}
    m["episode_return"] = (ret + rng.normal(0, 2.0, n)).tolist()
    m["fell"] = [0.0] * n
    m["forward_velocity"] = (0.05 + 0.0001 * (ret - 250) + rng.normal(0, 0.002, n)).tolist()
    return m


def write_synthetic(out: Path) -> dict[str, Any]:
    """A results folder as the suite writes it; its config."""
    import yaml

    cfg = synthetic_config()
    rng = np.random.default_rng(0)
    (out / "eval").mkdir(parents=True)
    (out / "config.yaml").write_text(yaml.safe_dump(cfg))
    (out / "starts.json").write_text(json.dumps([{"time": "2026-01-01T00:00:00+00:00",
        "command": "amos bench synthetic.yaml --out X", "code_version": "abc1234"}]))  # fmt: skip
    for task, (_, paper) in TASKS.items():
        for cname, c in cfg["contenders"].items():
            seeds = cfg["train_seeds"] if c["kind"] in ("cmaes", "ppo") else [None]
            for seed in seeds:
                if seed is None:
                    base = STAND if c["kind"] == "stand" else paper
                    rec = {"task": task, "contender": cname, "seed": None, "kind": c["kind"],
                           "training": {"env_steps": 0, "wall_time": 0.0, "budget": 0},
                           "snapshots": []}  # fmt: skip
                else:
                    base = paper + LEVEL[cname] + rng.normal(0, 5.0)
                    steps = BUDGET + (352 if cname == "ppo" else -2250)
                    rec = {"task": task, "contender": cname, "seed": seed, "kind": c["kind"],
                           "training": {"env_steps": steps, "wall_time": 100.0 + seed,
                                        "budget": BUDGET},
                           "snapshots": [{"budget": b, "env_steps": b + 100,
                                          "wall_time": 30.0 * b / 100_000,
                                          "metrics": _metrics(rng, STAND + (base - STAND) * b
                                                              / BUDGET)}
                                         for b in SNAPSHOTS]}  # fmt: skip
                    _train_dir(out, task, cname, seed, c["kind"], base, rng)
                rec["conditions"] = {
                    cond: {"env_kwargs": {}, "seeds": [10000, 10001, 10002, 10003],
                           "options": None, "env_steps": 2000, "wall_time": 1.0,
                           "metrics": _metrics(rng, base - (0 if cond == "nominal" else 10))}
                    for cond in ("nominal", "randomized")
                }  # fmt: skip
                rec["eval_wall_time"] = 2.0
                tag = "paper" if seed is None else f"seed{seed}"
                f = out / "eval" / task / cname / f"{tag}.json"
                f.parent.mkdir(parents=True, exist_ok=True)
                f.write_text(json.dumps(rec))
    return cfg


def _train_dir(out: Path, task: str, cname: str, seed: int, kind: str, final: float,
               rng: np.random.Generator) -> None:  # fmt: skip
    d = out / "train" / task / cname / f"seed{seed}"
    if kind == "cmaes":
        d.mkdir(parents=True)
        cols = ["generation", "evaluations", "env_steps", "best", "mean", "heldout_best",
                "spread", "wall_time"]  # fmt: skip
        with open(d / "progress.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            for g in range(10):
                best = STAND + (final - STAND) * (g + 1) / 10
                w.writerow([g, 17 * (g + 1), 29_750 * (g + 1), best, best - 10, best - 5, 0.1,
                            3.0 * g])  # fmt: skip
    else:
        seg = d / "monitor" / "seg0"
        seg.mkdir(parents=True)
        with open(seg / "0.monitor.csv", "w") as f:
            f.write('#{"t_start": 0.0, "env_id": "x"}\nr,l,t\n')
            for i in range(300):
                r = STAND + (final - STAND) * i / 300 + rng.normal(0, 5)
                f.write(f"{r},1000,{i * 0.5}\n")


@pytest.fixture()
def folder(tmp_path: Path) -> tuple[dict[str, Any], Path]:
    out = tmp_path / "out"
    return write_synthetic(out), out
