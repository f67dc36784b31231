"""The one recorder of episodes: :class:`Recorder`, the traces of 1 or R rows.

It is fed only with what the envs return: the reset info (the start pose and the episode's
constants ``robot``, ``dt``, ``mass``, ``gravity``, ``action_names``, ``leg_names``) and, for
each step, (obs, reward, terminated, truncated, info) of the rows stepped. So
:func:`~.episode.run_episode` (one env, plain Python values) and :func:`~.evaluate.evaluate`
(R rows of :class:`~amos_gym.envs.core.Rows`, arrays) record every value of a
:class:`~.trace.Trace` the same way. A step writes whole arrays (no loop over rows); the
per-row traces are cut once, at the end.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from amos_gym.rollout.trace import STEP_INFO, Trace


class Recorder:
    """The traces of the episodes that start with the reset info ``reset_info`` (one row: plain
    values, as a Gymnasium env returns them; R rows: arrays of length R, as ``Rows`` returns them).

    ``structure`` (group -> slice of the observation) records those observation groups;
    ``actions=True`` records the actions. Capacity grows as the episodes do.
    """

    def __init__(
        self,
        reset_info: Mapping[str, Any],
        *,
        structure: Mapping[str, slice] | None = None,
        actions: bool = False,
        capacity: int = 64,
    ) -> None:
        start = [np.asarray(reset_info[k], dtype=float).ravel() for k in _POSITION]
        n = len(start[0])
        self.n = n
        self.start_position = np.stack(start, axis=1)
        self.start_yaw = np.asarray(reset_info["yaw"], dtype=float).reshape(n)
        self.robot = np.asarray(reset_info["robot"]).reshape(n)
        self.dt = np.asarray(reset_info["dt"], dtype=float).reshape(n)
        self.mass = np.asarray(reset_info["mass"], dtype=float).reshape(n)
        self.gravity = np.asarray(reset_info["gravity"], dtype=float).reshape(n)
        self.action_names = np.asarray(reset_info["action_names"]).reshape(n, -1)
        self.leg_names = np.asarray(reset_info["leg_names"]).reshape(n, -1)
        self.structure = dict(structure or {})
        self.length = np.zeros(n, dtype=np.int64)
        self.terminated = np.zeros(n, dtype=bool)
        self.truncated = np.zeros(n, dtype=bool)
        self.diverged = np.zeros(n, dtype=bool)
        cap = max(1, int(capacity))
        self._arrays: dict[str, np.ndarray] = {
            "position": np.zeros((n, cap, 3)),
            "yaw": np.zeros((n, cap)),
            "reward": np.zeros((n, cap)),
            "foot_contacts": np.zeros((n, cap, self.leg_names.shape[1])),
            **{f"info.{k}": np.zeros((n, cap)) for k in STEP_INFO},
            **{
                f"obs.{k}": np.zeros((n, cap, sl.stop - sl.start))
                for k, sl in self.structure.items()
            },
        }
        if actions:
            self._arrays["actions"] = np.zeros((n, cap, self.action_names.shape[1]))

    def _grow(self) -> None:
        for key, a in self._arrays.items():
            grown = np.zeros((a.shape[0], 2 * a.shape[1], *a.shape[2:]))
            grown[:, : a.shape[1]] = a
            self._arrays[key] = grown

    def record(
        self,
        rows: np.ndarray,
        obs: Any,
        reward: Any,
        terminated: Any,
        truncated: Any,
        info: Mapping[str, Any],
        actions: Any = None,
    ) -> np.ndarray:
        """Record one step of ``rows`` (indices into the R rows) from what the step returned;
        return the bool mask (len(rows),) of the rows whose episode ended with it."""
        rows = np.asarray(rows, dtype=np.intp)
        t = self.length[rows]
        if len(t) and int(t.max()) >= self._arrays["yaw"].shape[1]:
            self._grow()
        arrays = self._arrays
        position = arrays["position"]
        for axis, key in enumerate(_POSITION):
            position[rows, t, axis] = info[key]
        arrays["yaw"][rows, t] = info["yaw"]
        arrays["reward"][rows, t] = reward
        arrays["foot_contacts"][rows, t] = info["foot_contacts"]
        for key in STEP_INFO:
            if key in info:
                arrays[f"info.{key}"][rows, t] = info[key]
        if self.structure:
            o = np.asarray(obs)
            for key, sl in self.structure.items():
                arrays[f"obs.{key}"][rows, t] = o[..., sl]
        if actions is not None and "actions" in arrays:
            arrays["actions"][rows, t] = actions
        self.length[rows] = t + 1
        term = np.asarray(terminated, dtype=bool).reshape(len(rows))
        trunc = np.asarray(truncated, dtype=bool).reshape(len(rows))
        ended = term | trunc
        if ended.any():
            done = rows[ended]
            self.terminated[done] = term[ended]
            self.truncated[done] = trunc[ended]
            self.diverged[done] = np.asarray(info["diverged"], dtype=bool).reshape(len(rows))[ended]
        return ended

    def traces(self) -> list[Trace]:
        """One :class:`Trace` per row, of the steps recorded."""
        a = self._arrays
        out = []
        for i in range(self.n):
            steps = int(self.length[i])
            out.append(
                Trace(
                    robot=str(self.robot[i]),
                    dt=float(self.dt[i]),
                    mass=float(self.mass[i]),
                    gravity=float(self.gravity[i]),
                    action_names=tuple(self.action_names[i].tolist()),
                    leg_names=tuple(self.leg_names[i].tolist()),
                    start_position=self.start_position[i],
                    start_yaw=float(self.start_yaw[i]),
                    position=a["position"][i, :steps],
                    yaw=a["yaw"][i, :steps],
                    reward=a["reward"][i, :steps],
                    info={k: a[f"info.{k}"][i, :steps] for k in STEP_INFO},
                    foot_contacts=a["foot_contacts"][i, :steps],
                    terminated=bool(self.terminated[i]),
                    truncated=bool(self.truncated[i]),
                    diverged=bool(self.diverged[i]),
                    actions=a["actions"][i, :steps] if "actions" in a else None,
                    observations={k: a[f"obs.{k}"][i, :steps] for k in self.structure},
                )
            )
        return out


_POSITION = ("x_position", "y_position", "z_position")
