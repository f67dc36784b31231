"""What one episode leaves behind: :class:`Trace`, arrays per control step.

Every episode of the project, from a single env (:func:`amos_gym.rollout.run_episode`) or from a
batch of rows (:func:`amos_gym.rollout.evaluate`), is recorded as a ``Trace``; the metrics of
:mod:`amos_gym.rollout.metrics` are pure functions of it.

Index ``k`` of every per-step array is the state *after* control step ``k + 1``; the state at
reset is kept apart (``start_position``, ``start_yaw``). ``T`` is the number of steps taken.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Info values that every env step reports and every Trace records, shape (T,) each.
STEP_INFO = (
    "forward_velocity",  # m/s, displacement over the step along the mid-step heading / dt
    "lateral_velocity",  # m/s, the same across the heading (+ = left)
    "yaw_rate",  # rad/s, heading change over the step / dt
    "power",  # W, sum over actuators of |force * velocity| at the end of the step
    "positive_power",  # W, sum over actuators of max(force * velocity, 0) at the end of the step
    "ud",  # true (noise-free) upside-down signal UD in [0, 1]
    "in_collision",  # 1.0 while a robot geom touches an obstacle (obstacle tasks), else 0.0
    "flipped",  # 1.0 while a task script holds the robot upside down (reflex task), else 0.0
)


@dataclass
class Trace:
    """One episode, arrays per control step (see the module docstring for the indexing)."""

    robot: str  # "wd06" or "wd08"
    dt: float  # control period (s), env.dt
    mass: float  # robot mass (kg), for the cost of transport
    gravity: float  # |g| (m/s^2)
    action_names: tuple[str, ...]
    leg_names: tuple[str, ...]
    start_position: np.ndarray  # (3,) trunk x, y, z at reset (m)
    start_yaw: float  # heading at reset (rad)
    position: np.ndarray  # (T, 3) trunk x, y, z (m)
    yaw: np.ndarray  # (T,) heading (rad), wrapped to (-pi, pi]
    reward: np.ndarray  # (T,)
    info: dict[str, np.ndarray]  # STEP_INFO keys (and task extras), each (T,)
    foot_contacts: np.ndarray  # (T, n_legs) foot-contact observation (noise-free sensor, [0, 1])
    terminated: bool = False
    truncated: bool = False
    diverged: bool = False
    actions: np.ndarray | None = None  # (T, n_actions) when recorded
    observations: dict[str, np.ndarray] = field(default_factory=dict)  # group -> (T, k)
    signals: dict[str, np.ndarray] = field(default_factory=dict)  # controller signals -> (T,)
    labels: list[str] = field(default_factory=list)  # pattern label per step (schedules)

    @property
    def steps(self) -> int:
        return int(self.yaw.shape[0])

    @property
    def t(self) -> np.ndarray:
        """Time (s) at the end of each step, (T,)."""
        return (np.arange(self.steps) + 1) * self.dt

    @property
    def xy(self) -> np.ndarray:
        """Trunk (x, y) including the reset state, (T + 1, 2)."""
        return np.vstack([self.start_position[None, :2], self.position[:, :2]])
