"""Record the inputs of the exported-controller tests: ``tests/export/data/<robot>_obstacles.npz``.

The sensor rows (``SENSOR_NAMES``) and the foot contacts that the sensor-driven policy with leg
reflexes sees in ``AmosWD06Obstacles-v0`` / ``AmosWD08Obstacles-v0``, 1,000 control steps
(episodes are restarted with the next seed if one ends). Stored as float32: the tests feed the
same (float64-cast) rows to every implementation, so the rounding is part of the inputs.

    PYTHONPATH=$PWD python tests/export/record_inputs.py
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np

import amos_gym  # noqa: F401  (registers the envs)
from amos_gym.control.policies import SensorDrivenPolicy

STEPS = 1000
OUT = Path(__file__).parent / "data"


def record(robot: str, steps: int = STEPS, seed: int = 0) -> dict[str, np.ndarray]:
    env = gym.make(f"Amos{robot.upper()}Obstacles-v0")
    policy = SensorDrivenPolicy.from_env(env, reflexes="legs")
    sensors, contacts = [], []
    obs, _ = env.reset(seed=seed)
    policy.reset()
    while len(sensors) < steps:
        o2 = np.asarray(obs, dtype=float)[None]
        sensors.append(np.clip(o2[0, policy._sensor_idx], 0.0, 1.0))
        contacts.append(policy.reflex_inputs(o2)["contacts"][0])
        action, _ = policy.predict(obs)
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            seed += 1
            obs, _ = env.reset(seed=seed)
            policy.reset()
    env.close()
    return {
        "sensors": np.array(sensors, dtype=np.float32),
        "contacts": np.array(contacts, dtype=np.float32),
    }


def main() -> None:
    OUT.mkdir(exist_ok=True)
    for robot in ("wd06", "wd08"):
        data = record(robot)
        np.savez_compressed(OUT / f"{robot}_obstacles.npz", **data)
        s, c = data["sensors"], data["contacts"]
        print(
            f"{robot}: {len(s)} steps, sensors in [{s.min():.3f}, {s.max():.3f}], "
            f"IR rows > 0: {(s[:, 1:] > 0).any(axis=1).mean():.2f}, contacts mean {c.mean():.2f}"
        )


if __name__ == "__main__":
    main()
