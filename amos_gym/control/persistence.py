"""Turn persistence, a fix beyond the paper for the ping-pong trap of NP4 in gaps.

Off by default in every experiment (``enabled=False`` is the paper's controller), so that the
published controller stays measurable as it is.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.contract import CONTROL_DT
from amos_gym.control.policies import ParamsArg, SensorDrivenPolicy
from amos_gym.neural import SensorDrivenController

#: NP4's outputs, the state that a held turn sets (o1 on: turn right, o2 on: turn left).
NP4_OUTPUTS = ("NP4.o1", "NP4.o2")
#: Default heading change (deg) that a persistent turn must reach before it is released.
PERSIST_DEG = 90.0
#: Longest a persistent turn may be held (s), in case the robot cannot turn.
PERSIST_MAX_S = 12.0
#: A held turn is released once NP4 has been clear (both outputs off) this long (s).
PERSIST_CLEAR_S = 1.0


class PersistentTurnPolicy(SensorDrivenPolicy):
    """The sensor-driven controller with *turn persistence* (beyond the paper; off by default).

    In gaps (a box next to a wall) NP4 turns right, the turn brings the other obstacle into the
    left sensors, NP4 switches to a left turn, and so on: the robot ping-pongs in place. Sensor
    space cannot see this; the heading can. When NP4 starts a spot turn (exactly one of o1_NP4,
    o2_NP4 positive), this policy remembers its direction and the heading. Until the heading has
    changed by ``min_turn_deg`` (or ``max_lock_s`` has passed, or NP4 has been clear, both
    outputs off, for ``clear_release_s``: the robot walked away), a reversal of the turn by NP4
    (the other output coming on, also after a short clear spell) is overridden: the NP4 state is
    set back to the held direction (o1, o2 = +-1, -+1), so I4 and I5 follow through the normal
    routing of Fig. 28 and the NP4 recurrence carries on from there. Backward walking (both
    outputs on) is left alone. After the release NP4 runs freely; a new turn onset starts a new
    hold.

    The heading is the integral of the trunk's yaw rate (``velocities`` group, element 5: the
    angular velocity about the trunk z-axis). ``enabled=False`` gives the paper's controller.
    """

    def __init__(
        self,
        robot: str = "wd06",
        params: ParamsArg = None,
        observation_structure: Mapping[str, slice] | None = None,
        min_turn_deg: float = PERSIST_DEG,
        max_lock_s: float = PERSIST_MAX_S,
        clear_release_s: float = PERSIST_CLEAR_S,
        dt: float = CONTROL_DT,
        enabled: bool = True,
    ) -> None:
        super().__init__(robot, params=params, observation_structure=observation_structure)
        if "velocities" not in self.observation_structure:
            raise ValueError("PersistentTurnPolicy needs the 'velocities' observation group")
        self.min_turn = math.radians(float(min_turn_deg))
        self.max_lock = float(max_lock_s)
        self.clear_release = float(clear_release_s)
        self.dt = float(dt)
        self.enabled = bool(enabled)
        self._wz = self.observation_structure["velocities"].start + 5
        self.locks = 0  # turns held so far (all rows)
        self.forced = 0  # steps on which a reversal was overridden (all rows)
        self._init_state(1)

    @classmethod
    def from_env(  # type: ignore[override]
        cls, env: gym.Env, params: ParamsArg = None, **kw: Any
    ) -> PersistentTurnPolicy:
        u = env.unwrapped
        return cls(
            u.robot.name,
            params=params,
            observation_structure=u.observation_structure,
            dt=float(u.dt),
            **kw,
        )

    def _init_state(self, n: int) -> None:
        self.heading = np.zeros(n)
        self._locked = np.zeros(n, dtype=bool)
        self._dir = np.zeros(n)
        self._h0 = np.zeros(n)
        self._t = np.zeros(n)
        self._prev = np.zeros(n)
        self._clear_t = np.zeros(n)

    def _make(self, batch: int) -> SensorDrivenController:
        c = super()._make(batch)
        for name in NP4_OUTPUTS:
            c.index_of(name, "PersistentTurnPolicy")
        if getattr(self, "_locked", None) is None or self._locked.shape[0] != batch:
            self._init_state(batch)
        return c

    def reset(self, seed: int | None = None) -> None:
        super().reset(seed)
        self._init_state(self.controller.batch)

    def _batch(self, obs: np.ndarray, episode_start: np.ndarray | None) -> tuple[np.ndarray, bool]:
        obs2, single = super()._batch(obs, episode_start)
        if episode_start is not None and self._locked.shape[0] == obs2.shape[0]:
            rows = np.asarray(episode_start, dtype=bool).reshape(-1)
            for a in (self.heading, self._dir, self._h0, self._t, self._prev, self._clear_t):
                a[rows] = 0.0
            self._locked[rows] = False
        return obs2, single

    @property
    def locked(self) -> np.ndarray:
        """Rows whose turn is being held."""
        return self._locked.copy()

    def _act(self, obs2: np.ndarray) -> np.ndarray:
        out = self.controller.step(self.sensors(obs2))
        if not self.enabled:
            return out
        self.heading += obs2[:, self._wz] * self.dt
        o1, o2 = (self.controller.signal(k) for k in NP4_OUTPUTS)
        # NP4's own turn: +1 right (o1 on, I5 = 1), -1 left (o2 on), 0 none or both (backward)
        free = np.where(
            (o1 > 0.0) & (o2 <= 0.0), 1.0, np.where((o2 > 0.0) & (o1 <= 0.0), -1.0, 0.0)
        )
        lk = self._locked
        self._t[lk] += self.dt
        clear = (o1 <= 0.0) & (o2 <= 0.0)
        self._clear_t = np.where(lk & clear, self._clear_t + self.dt, 0.0)
        done = lk & (
            (np.abs(self.heading - self._h0) >= self.min_turn)
            | (self._t >= self.max_lock)
            | (self._clear_t >= self.clear_release)
        )
        lk &= ~done
        onset = ~lk & (free != 0.0) & (free != self._prev)
        if onset.any():
            self._dir[onset] = free[onset]
            self._h0[onset] = self.heading[onset]
            self._t[onset] = 0.0
            lk |= onset
            self.locks += int(onset.sum())
        force = lk & (free == -self._dir)  # NP4 reverses the turn too early: ping-pong
        if force.any():
            rows = np.flatnonzero(force)
            d = self._dir[rows]
            self.controller.set_outputs(NP4_OUTPUTS, np.column_stack([d, -d]), rows)
            free[rows] = d
            self.forced += len(rows)
        self._prev = free
        return out
