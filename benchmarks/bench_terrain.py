"""What the rough-terrain envs cost and how far the paper's forward gait gets on them.

``python benchmarks/bench_terrain.py`` prints

1. raw ``mj_step`` time (us) of the flat walking model and of the rough model on each terrain
   kind, from the same gait state, interleaved in one run (the best of ``--reps``);
2. with ``--gait``: the progress (m along +x in 40 s) of ``LocomotionPolicy(robot,
   pattern="forward")`` on each kind at a few heights, over a few seeds (``--seeds``).
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import mujoco
import numpy as np

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.control import LocomotionPolicy
from amos_gym.rollout import run_episode

KINDS = {
    "flat": ("AmosWD06-v1", {}),
    "blocks": ("AmosWD06Rough-v0", {"terrain": "blocks", "terrain_height": 0.02}),
    "steps": ("AmosWD06Rough-v0", {"terrain": "steps", "terrain_height": 0.02}),
    "slope": ("AmosWD06Rough-v0", {"terrain": "slope", "slope_angle": 10.0}),
    "obstacle": ("AmosWD06Rough-v0", {"terrain": "obstacle", "obstacle_height": 0.5}),
}
#: (kind, argument, values) of the gait survey.
SURVEY = (
    ("blocks", "terrain_height", (0.01, 0.02, 0.04)),
    ("steps", "terrain_height", (0.01, 0.02, 0.04)),
    ("slope", "slope_angle", (5.0, 10.0, 20.0)),
    ("obstacle", "obstacle_height", (0.25, 0.5, 1.0)),
)


def physics_cost(reps: int = 7, nstep: int = 500) -> dict[str, float]:
    """us per raw mj_step of each kind's model, from its state after 2 s of the gait."""
    states = {}
    for name, (env_id, kwargs) in KINDS.items():
        env = gym.make(env_id, **kwargs)
        run_episode(env, LocomotionPolicy("wd06", pattern="forward"), 0, steps=50)
        u = env.unwrapped
        start = mujoco.MjData(u.model)
        mujoco.mj_copyData(start, u.model, u.data)
        states[name] = (u.model, start, mujoco.MjData(u.model), env)
    best = dict.fromkeys(states, np.inf)
    for _ in range(reps):
        for name, (model, start, data, _) in states.items():
            mujoco.mj_copyData(data, model, start)
            t = time.perf_counter()
            mujoco.mj_step(model, data, nstep=nstep)
            best[name] = min(best[name], (time.perf_counter() - t) / nstep * 1e6)
    for *_, env in states.values():
        env.close()
    return best


def gait_progress(seeds: int = 3) -> list[tuple[str, str, float, list[float]]]:
    """(kind, argument, value, progress per seed) of the forward gait in 40 s (1000 steps)."""
    out = []
    for kind, arg, values in SURVEY:
        for value in values:
            env = gym.make("AmosWD06Rough-v0", terrain=kind, **{arg: value})
            got = []
            for seed in range(seeds):
                trace = run_episode(env, LocomotionPolicy("wd06", pattern="forward"), seed)
                got.append(float(trace.xy[-1, 0]))
            env.close()
            out.append((kind, arg, value, got))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=7)
    parser.add_argument("--gait", action="store_true", help="also run the gait survey")
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    cost = physics_cost(args.reps)
    print(f"raw mj_step (us, best of {args.reps}), WD06:")
    for name, us in cost.items():
        print(f"  {name:9s} {us:6.1f}  x{us / cost['flat']:.2f}")
    if args.gait:
        print(f"forward gait, progress in 40 s (m), seeds 0..{args.seeds - 1}:")
        for kind, arg, value, got in gait_progress(args.seeds):
            runs = ", ".join(f"{g:.2f}" for g in got)
            print(f"  {kind:9s} {arg}={value:<5g} mean {np.mean(got):.2f}  ({runs})")


if __name__ == "__main__":
    main()
