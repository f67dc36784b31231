"""Actuation: motor-neuron outputs -> position-servo targets, with servo latency.

One code path for every env and every row of a batch. An action row is one motor output in
[-1, 1] per leg joint in the contract's motor order (``TR1, CR1, FR1, ...``; with
``drive_backbone`` then ``BJ``, with ``drive_tail`` then ``tail_yaw, tail_pitch``); it is clipped
to [-1, 1] and mapped linearly onto the robot's walking range of each joint
(``RobotSpec.activation_to_target``: -1 -> ``act_low``, +1 -> ``act_high``), BJ and the tail onto
their control ranges (0 -> the middle of the range). ``ctr_reach = (below, above)`` degrees
(the scenario's option; (0, 0) by default) widens the CTr map only: -1 -> ``act_low - below``,
+1 -> ``act_high + above``, linear, the room AMOS II's motor mapping leaves its leg reflexes
(the searching reflex lowers a foot below the stance end of the range, the elevation reflex
lifts it above the swing end; ``amos_gym.neural.motor_stage`` maps the paper gait onto it
unchanged). With ``servo_latency = L`` the servos
receive the target of L control steps before (the start posture for the first L steps).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from amos_gym.envs.scene import BACKBONE, TAIL, SceneIndex


class Actuation:
    """Checks action rows and maps them onto servo targets (see the module docstring)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        index: SceneIndex,
        drive_tail: bool,
        drive_backbone: bool = False,
        ctr_reach: tuple[float, float] = (0.0, 0.0),
    ) -> None:
        self.robot = robot = index.robot
        self.ctr_reach = (float(ctr_reach[0]), float(ctr_reach[1]))
        #: the leg map's mid and half range (rad) with the CTr reach; None: the robot's own
        self.leg_map: tuple[np.ndarray, np.ndarray] | None = None
        if self.ctr_reach != (0.0, 0.0):
            lo, hi = np.array(robot.act_low, dtype=float), np.array(robot.act_high, dtype=float)
            ctr = np.arange(1, robot.n_joints, 3)  # T, C, F per leg
            lo[ctr] -= math.radians(self.ctr_reach[0])
            hi[ctr] += math.radians(self.ctr_reach[1])
            self.leg_map = (0.5 * (hi + lo), 0.5 * (hi - lo))
        #: actuators driven after the legs: BJ (``drive_backbone``), then the tail
        extra = ((BACKBONE,) if drive_backbone else ()) + (TAIL if drive_tail else ())
        self.names: tuple[str, ...] = tuple(robot.motor_names) + extra
        self.n = len(self.names)
        self.extra = bool(extra)
        if extra:  # their own linear map, onto each one's control (else joint) range
            lo, hi = [], []
            for name in extra:
                aid = model.actuator(name).id
                if model.actuator_ctrllimited[aid]:
                    a, b = model.actuator_ctrlrange[aid]
                else:
                    a, b = model.jnt_range[model.actuator_trnid[aid, 0]]
                lo.append(a)
                hi.append(b)
            self.extra_mid = 0.5 * (np.array(hi) + np.array(lo))
            self.extra_half = 0.5 * (np.array(hi) - np.array(lo))

    def check(self, actions: np.ndarray) -> np.ndarray:
        """Action rows (R, n) as float64; ValueError naming a wrong shape or NaN / inf entries."""
        a = np.asarray(actions, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != self.n:
            want = f"(n_envs, {self.n})" if a.ndim == 2 else f"({self.n},)"
            got = a.shape if a.ndim == 2 else a.shape[1:] if a.ndim > 2 else a.shape
            raise ValueError(
                f"action has shape {got}, expected {want} "
                f"(one motor output per joint: {', '.join(self.names)})"
            )
        # one reduction if every entry is finite (ndarray.sum without its wrapper)
        if not math.isfinite(np.add.reduce(a, axis=None)) and not np.isfinite(a).all():
            row = int(np.argwhere(~np.isfinite(a))[0, 0])
            bad = "NaN" if np.isnan(a[row]).any() else "inf"
            where = [self.names[i] for i in np.flatnonzero(~np.isfinite(a[row]))]
            at = f" in row {row}" if a.shape[0] > 1 else ""
            raise ValueError(f"action contains {bad} at {', '.join(where)}{at}")
        return a

    def targets(self, a: np.ndarray) -> np.ndarray:
        """Servo targets (R, n) in rad of checked action rows (clipped to [-1, 1] first): the
        legs through ``RobotSpec.activation_to_target`` (CTr widened by ``ctr_reach``), BJ and
        the tail through their ranges."""
        if not self.extra:
            return self._legs(a)
        nj = self.robot.n_joints
        extra = np.clip(a[:, nj:], -1.0, 1.0) * self.extra_half + self.extra_mid
        return np.concatenate([self._legs(a[:, :nj]), extra], axis=1)

    def _legs(self, a: np.ndarray) -> np.ndarray:
        if self.leg_map is None:
            return self.robot.activation_to_target(a)
        mid, half = self.leg_map
        return np.clip(a, -1.0, 1.0) * half + mid


class ServoDelay:
    """Per-row FIFO of servo targets: a target takes effect ``latency`` control steps later.

    ``latency`` is every row's; :meth:`set_latency` gives a row its own (up to ``max_latency``:
    the queues hold that many targets, a row reads its own length of them)."""

    def __init__(self, rows: int, latency: int, width: int, max_latency: int = 0) -> None:
        self.latency = int(latency)
        self._buf = np.zeros((rows, max(self.latency, int(max_latency)), width))
        self._head = np.zeros(rows, dtype=np.intp)
        self._lat = np.full(rows, self.latency, dtype=np.intp)  # each row's latency
        self._uniform = True  # every row at ``latency``

    def set_latency(self, row: int, latency: int) -> None:
        """Row ``row``'s latency from its next :meth:`reset` on (<= ``max_latency``)."""
        if not 0 <= latency <= self._buf.shape[1]:
            raise ValueError(f"latency {latency} outside 0..{self._buf.shape[1]}")
        self._lat[row] = latency
        self._uniform = self._uniform and latency == self.latency

    def reset(self, rows: np.ndarray, held: np.ndarray) -> None:
        """Fill the queues of ``rows`` with the targets ``held`` (width,) (the start posture)."""
        if self._buf.shape[1]:
            self._buf[rows] = held
            self._head[rows] = 0

    def push(self, rows: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """Enqueue ``targets`` (len(rows), width); return the targets that take effect now."""
        if not self._uniform:
            return self._push_rows(rows, targets)
        if not self.latency:
            return targets
        h = self._head[rows]
        out = self._buf[rows, h].copy()
        self._buf[rows, h] = targets
        self._head[rows] = (h + 1) % self.latency
        return out

    def _push_rows(self, rows: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """:meth:`push` with a latency per row."""
        lat = self._lat[rows]
        on = lat > 0
        out = np.array(targets, dtype=np.float64, copy=True)
        r = rows[on]
        h = self._head[r]
        out[on] = self._buf[r, h]
        self._buf[r, h] = targets[on]
        self._head[r] = (h + 1) % lat[on]
        return out
