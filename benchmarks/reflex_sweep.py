"""Tuning sweep of the leg reflexes on the rough task's TRAIN terrains (never the eval split).

``python benchmarks/reflex_sweep.py [--robot wd06] [--seeds 0-5] [--seconds 20] [--set k=v ...]``
prints mean progress +- std over the seeds per terrain condition for reflexes off, the
settings given, and (``--fire``) the reflexes' firing fractions per leg. Every run has
``sensor_noise=0.05``, ``terrain_split="train"``. The results are in docs/reflexes.md.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import amos_gym  # noqa: F401
from amos_gym.neural.params import ParameterSet
from amos_gym.rollout import Task, evaluate

CONDITIONS = {
    "flat": {"terrain": "blocks", "terrain_height": 0.0},
    "blocks1": {"terrain": "blocks", "terrain_height": 0.01},
    "blocks2": {"terrain": "blocks", "terrain_height": 0.02},
    "blocks3": {"terrain": "blocks", "terrain_height": 0.03},
    "steps1": {"terrain": "steps", "terrain_height": 0.01},
    "steps2": {"terrain": "steps", "terrain_height": 0.02},
    "obst15": {"terrain": "obstacle", "obstacle_height": 0.15},
    "obst25": {"terrain": "obstacle", "obstacle_height": 0.25},
}


def task(robot: str, cond: str, seconds: float, reflexes, reach=None) -> Task:
    env = f"AmosWD0{robot[-1]}Rough-v0"
    kw = {**CONDITIONS[cond], "terrain_split": "train", "sensor_noise": 0.05}
    if reflexes in ("backbone", "all"):
        kw["drive_backbone"] = True
    if reach is not None:
        kw["ctr_reach"] = reach
    return Task(env, seconds, "forward", "x_position", kw, reflexes=reflexes)


def progress(robot, cond, seconds, reflexes, seeds, sets=None, reach=None) -> np.ndarray:
    """x progress (m) per parameter set (rows) and seed (columns)."""
    sets = sets or [{}]
    pop = []
    for s in sets:
        ps = ParameterSet()
        for k, v in s.items():
            ps[k] = v
        pop.append(ps)
    ev = evaluate(task(robot, cond, seconds, reflexes, reach), pop, seeds)
    return ev.metrics["x_position"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot", default="wd06")
    ap.add_argument("--seeds", default="0-5")
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--conds", default=",".join(CONDITIONS))
    ap.add_argument("--reflexes", default="off,legs")
    ap.add_argument("--sets", default="[{}]", help="JSON list of {param: value} settings")
    ap.add_argument("--reach", default=None, help="below,above degrees (default: preset's)")
    a = ap.parse_args()
    lo, hi = (int(x) for x in a.seeds.split("-"))
    seeds = list(range(lo, hi + 1))
    sets = json.loads(a.sets)
    reach = None if a.reach is None else tuple(float(x) for x in a.reach.split(","))
    for cond in a.conds.split(","):
        for refl in a.reflexes.split(","):
            t0 = time.time()
            r = False if refl == "off" else refl
            x = progress(
                a.robot, cond, a.seconds, r, seeds, sets if r else None, reach if r else None
            )
            for s, row in zip(sets if r else [{}], x, strict=True):
                print(
                    f"{a.robot} {cond:8s} {refl:5s} {json.dumps(s):40s} "
                    f"{row.mean():6.2f} +- {row.std():4.2f}  ({time.time() - t0:.0f} s)",
                    flush=True,
                )


if __name__ == "__main__":
    main()
