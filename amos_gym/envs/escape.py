"""Escape from a pursuer approaching from behind: ``AmosWD06Escape-v0``, ``AmosWD08Escape-v0``."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
from gymnasium import utils

from amos_gym.envs.base import AmosEnv

#: Half sizes (m) of the pursuer box: thin along the chase, wide and tall so the rear IR sees it.
PURSUER_HALF = (0.05, 0.25, 0.15)
_PARK = (-100.0, 0.0, 10.0)

_HIDDEN, _APPROACH, _RETREAT, _GONE = 0, 1, 2, 3
PHASES = ("hidden", "approach", "retreat", "gone")


class AmosEscapeEnv(AmosEnv):
    r"""AMOS-WD06 / AMOS-WD08 chased by a pursuer that comes from behind and falls back.

    ## Description
    The paper's predator escape (Sects. 6.1 and 7.2, Fig. 22): an object approaching from behind
    raises the rear IR reading ``IR_RP``; NP2 then speeds up the CPG, and the machine walks away
    at up to 3.9 times its normal speed. Here the pursuer is a mocap box (``pursuer``; no
    collisions, seen by the IR rays) on the robot's rear axis, at a gap ``g`` behind the rear IR
    sensor.

    Speed profile (all times in s from the episode start, speeds in m/s, world frame):

    1. ``hidden`` until t0 ~ U(``start_time_range``) (seeded by the reset RNG);
    2. ``approach`` for ``approach_time``: it appears at gap ``start_gap`` and closes in at
       ``approach_speed``; each step ``g <- max(min_gap, g + ds - approach_speed * dt)``, with ds
       the robot's own forward displacement, so walking away at more than ``approach_speed``
       opens the gap;
    3. ``retreat`` for ``retreat_time``: it falls back at ``retreat_speed``
       (``g <- g + ds + retreat_speed * dt``), so ``IR_RP`` decreases gradually;
    4. ``gone``: parked out of sight.

    The box stays behind the robot as it turns (it is kept on the heading axis through the rear
    IR sensor), so the rear IR can see it during the whole chase.

    ## Action Space
    As in ``AmosWalkEnv``: 18 (WD06) or 24 (WD08) motor outputs in [-1, 1], motor order
    ``TR1, CR1, FR1, ...`` (``env.unwrapped.action_names``).

    ## Observation Space
    As in ``AmosObstaclesEnv``: ``joint_angles``, ``foot_contacts``, ``ir``, ``ud``,
    ``orientation``, ``velocities`` (``observation_structure``). The pursuer is sensed only
    through ``IR_RP`` (index 6 of the ``ir`` group).

    ## Rewards
    ``reward = reward_distance + reward_forward - ctrl_cost - contact_cost``:

    - ``reward_distance = distance_weight * min(g, safe_gap) / safe_gap`` while the pursuer is
      visible (approach, retreat), and ``distance_weight`` while it is hidden or gone: the
      distance kept from the pursuer;
    - ``reward_forward = forward_weight * v_forward`` (trunk displacement along its heading / dt);
    - ``ctrl_cost``, ``contact_cost`` as in ``AmosWalkEnv``.

    ``info`` holds ``pursuer_gap`` (m; -1 when hidden or gone), ``pursuer_phase`` and
    ``pursuer_start_time``.

    ## Starting State
    As in ``AmosWalkEnv``: the home posture at the origin facing +x.

    ## Episode End
    - Termination: upside down (UD > 0.75) if ``terminate_when_upside_down``.
    - Truncation: 750 steps (30 s) through ``TimeLimit``; divergence as in ``AmosWalkEnv``.

    ## Arguments
    ``distance_weight`` (1.0), ``forward_weight`` (2.0), ``safe_gap`` (0.5 m),
    ``start_time_range`` ((2.0, 6.0) s), ``start_gap`` (0.6 m), ``approach_speed`` (0.15),
    ``approach_time`` (10.0 s), ``retreat_speed`` (0.08), ``retreat_time`` (8.0 s),
    ``min_gap`` (0.02 m), and every argument of ``AmosWalkEnv`` except the command ones.

    ## Version History
    * v0: initial version.
    """

    def __init__(
        self,
        robot: str = "wd06",
        distance_weight: float = 1.0,
        forward_weight: float = 2.0,
        safe_gap: float = 0.5,
        start_time_range: tuple[float, float] = (2.0, 6.0),
        start_gap: float = 0.6,
        approach_speed: float = 0.15,
        approach_time: float = 10.0,
        retreat_speed: float = 0.08,
        retreat_time: float = 8.0,
        min_gap: float = 0.02,
        **kwargs: Any,
    ) -> None:
        self._w_distance = float(distance_weight)
        self._w_forward = float(forward_weight)
        self._safe_gap = float(safe_gap)
        self._start_range = (float(start_time_range[0]), float(start_time_range[1]))
        self._start_gap = float(start_gap)
        self._v_approach = float(approach_speed)
        self._t_approach = float(approach_time)
        self._v_retreat = float(retreat_speed)
        self._t_retreat = float(retreat_time)
        self._min_gap = float(min_gap)
        AmosEnv.__init__(self, robot=robot, **kwargs)
        utils.EzPickle.__init__(
            self,
            robot=robot,
            distance_weight=distance_weight,
            forward_weight=forward_weight,
            safe_gap=safe_gap,
            start_time_range=start_time_range,
            start_gap=start_gap,
            approach_speed=approach_speed,
            approach_time=approach_time,
            retreat_speed=retreat_speed,
            retreat_time=retreat_time,
            min_gap=min_gap,
            **kwargs,
        )
        self._pursuer = int(self.model.body_mocapid[self.model.body("pursuer").id])

    def _edit_spec(self, spec: mujoco.MjSpec) -> None:
        body = spec.worldbody.add_body(name="pursuer", mocap=True, pos=list(_PARK))
        body.add_geom(
            name="pursuer_geom",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=list(PURSUER_HALF),
            rgba=[0.8, 0.15, 0.1, 1.0],
            contype=0,
            conaffinity=0,
        )

    def _task_reset(self, qpos: np.ndarray, qvel: np.ndarray) -> None:
        self._t0 = float(self.np_random.uniform(*self._start_range))
        self._phase = _HIDDEN
        self._gap = math.nan
        self._t = 0.0
        self._last_ds = 0.0
        self.data.mocap_pos[self._pursuer] = _PARK
        self.data.mocap_quat[self._pursuer] = (1.0, 0.0, 0.0, 0.0)

    def _place_pursuer(self) -> None:
        d = self.data
        if self._phase in (_HIDDEN, _GONE):
            d.mocap_pos[self._pursuer] = _PARK
            return
        yaw = self._yaw
        c, s = math.cos(yaw), math.sin(yaw)
        rx, ry, _ = d.site_xpos[self._rp_site].tolist()
        back = self._gap + PURSUER_HALF[0]
        d.mocap_pos[self._pursuer] = (rx - c * back, ry - s * back, PURSUER_HALF[2] + 1e-3)
        d.mocap_quat[self._pursuer] = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))

    def _task_pre_step(self) -> None:
        # The pursuer's pose for the coming step, from the state at its start.
        dt = self.dt
        t = self._t
        ds = self._last_ds
        if self._phase == _HIDDEN and t >= self._t0:
            self._phase, self._gap = _APPROACH, self._start_gap
        elif self._phase == _APPROACH:
            self._gap = max(self._min_gap, self._gap + ds - self._v_approach * dt)
            if t >= self._t0 + self._t_approach:
                self._phase = _RETREAT
        elif self._phase == _RETREAT:
            self._gap = self._gap + ds + self._v_retreat * dt
            if t >= self._t0 + self._t_approach + self._t_retreat:
                self._phase, self._gap = _GONE, math.nan
        self._place_pursuer()
        self._t = t + dt

    def _task_info(self) -> dict[str, Any]:
        return {
            "pursuer_gap": -1.0 if math.isnan(self._gap) else self._gap,
            "pursuer_phase": PHASES[self._phase],
            "pursuer_start_time": self._t0,
        }

    def _task_reward(self, a: np.ndarray, k: dict[str, Any]) -> tuple[float, bool]:
        self._last_ds = k["forward_velocity"] * self.dt
        if self._phase in (_APPROACH, _RETREAT):
            r_dist = self._w_distance * min(self._gap, self._safe_gap) / self._safe_gap
        else:
            r_dist = self._w_distance
        r_fwd = self._w_forward * k["forward_velocity"]
        k["reward_distance"] = r_dist
        k["reward_forward"] = r_fwd
        return r_dist + r_fwd, False
