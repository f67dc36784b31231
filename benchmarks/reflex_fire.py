"""How often each leg reflex fires (fraction of control steps, per leg) on a rough-task
condition: ``python benchmarks/reflex_fire.py [robot] [cond ...]`` (train split, sensor noise
0.05, 4 seeds, 20 s). Searching "fires" while its accumulated error A exceeds 2 (a CTr shift
of about 8 degrees with search_ctr 4), elevation
while ER > 0.5."""

from __future__ import annotations

import sys

import gymnasium as gym
import numpy as np

import amos_gym  # noqa: F401
from amos_gym.contract import leg_layout
from amos_gym.control import LocomotionPolicy
from amos_gym.neural.motor_stage import REFLEX_REACH

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from reflex_sweep import CONDITIONS


def fire(robot: str, cond: str, seeds=range(4), steps: int = 500, params=None):
    env_id = f"AmosWD0{robot[-1]}Rough-v0"
    n = 6 if robot == "wd06" else 8
    legs = [leg.name for leg in leg_layout(n)]
    sr, er = np.zeros(n), np.zeros(n)
    for seed in seeds:
        env = gym.make(
            env_id,
            **CONDITIONS[cond],
            terrain_split="train",
            sensor_noise=0.05,
            ctr_reach=REFLEX_REACH,
        )
        pol = LocomotionPolicy(
            robot,
            reflexes="legs",
            params=params,
            observation_structure=env.unwrapped.observation_structure,
        )
        obs, _ = env.reset(seed=seed)
        pol.reset(seed)
        for _ in range(steps):
            act, _ = pol.predict(obs)
            obs, *_ = env.step(act)
            c = pol.controller
            sr += [c.signal(f"SR.{leg}")[0] * 1.0 > 2.0 for leg in legs]
            er += [c.signal(f"ER.{leg}")[0] > 0.5 for leg in legs]
        env.close()
    k = steps * len(seeds)
    return legs, sr / k, er / k


if __name__ == "__main__":
    robot = sys.argv[1] if len(sys.argv) > 1 else "wd06"
    for cond in sys.argv[2:] or ["flat", "blocks2"]:
        legs, s, e = fire(robot, cond)
        for name, frac in (("search", s), ("elevate", e)):
            cells = " ".join(f"{leg}:{v:.2f}" for leg, v in zip(legs, frac, strict=True))
            print(f"{robot} {cond:8s} {name:8s} {cells}")
