"""The walking reward's velocity window, swept: which behaviour each window scores highest.

``AmosWalkEnv`` tracks the commanded velocity through a Gaussian kernel. Within a control step
a walking trunk lurches, so a kernel on per-step velocities (``velocity_window=0``) scores
standing still above walking at the command, and any learner of the task return learns to
stand. This sweep runs, on ``AmosWD06-v0`` (command ``forward``, 10 s, seeds 0..2), the paper's
forward and backward gaits, marching on the spot and a zero action (the robot stands), for
each window, and prints their mean returns. ``python -m amos_gym.experiments.reward_window``
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from amos_gym.control import LocomotionPolicy
from amos_gym.rollout import Task, evaluate_policy

WINDOWS = (0.0, 0.2, 0.5, 1.0, 2.0)
BEHAVIOURS = ("forward", "backward", "marching", "stand")


class Stand:
    """Zero motor outputs on every row: the servos hold the posture of activation 0."""

    def __init__(self, n_actions: int) -> None:
        self.n = n_actions

    def predict(self, obs: np.ndarray, deterministic: bool = True):
        return np.zeros((len(obs), self.n)), None

    def reset(self) -> None:
        pass


def returns(window: float, seeds: Sequence[int] = (0, 1, 2), seconds: float = 10.0) -> dict:
    """``{behaviour: mean return}`` on ``AmosWD06-v0`` with ``velocity_window=window``."""
    task = Task("AmosWD06-v0", seconds, "forward", "episode_return", {"velocity_window": window})
    out = {}
    for b in BEHAVIOURS:

        def make(rows, b=b):
            if b == "stand":
                return Stand(rows.actuation.n)
            return LocomotionPolicy(rows.robot.name, pattern=b)

        out[b] = float(evaluate_policy(task, make, seeds).metrics["episode_return"].mean())
    return out


def table(windows: Sequence[float] = WINDOWS) -> str:
    """The sweep as a markdown table."""
    lines = ["| velocity_window (s) | " + " | ".join(BEHAVIOURS) + " |",
             "|" + "---|" * (len(BEHAVIOURS) + 1)]  # fmt: skip
    for w in windows:
        r = returns(w)
        lines.append(f"| {w:g} | " + " | ".join(f"{r[b]:.1f}" for b in BEHAVIOURS) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    print(table())
