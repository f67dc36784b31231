"""Protective reflex when turned upside down: ``AmosWD06Reflex-v0``, ``AmosWD08Reflex-v0``."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from amos_gym.envs.base import AmosEnv
from amos_gym.envs.core import Info, Rows, Scenario


class ReflexScenario(Scenario):
    """The reflex task of :class:`AmosReflexEnv` (its docstring is the specification)."""

    def __init__(
        self,
        robot: str = "wd06",
        posture_weight: float = 1.0,
        forward_weight: float = 10.0,
        flip_time_range: tuple[float, float] = (2.0, 4.0),
        hold_time_range: tuple[float, float] = (4.0, 6.0),
        flip_clearance: float = 0.01,
        contact_cost_weight: float = 0.0,
        terminate_when_upside_down: bool = False,
        **kwargs: Any,
    ) -> None:
        super().__init__(
            robot=robot,
            contact_cost_weight=contact_cost_weight,
            terminate_when_upside_down=terminate_when_upside_down,
            **kwargs,
        )
        self.w_posture = float(posture_weight)
        self.w_forward = float(forward_weight)
        self.flip_range = (float(flip_time_range[0]), float(flip_time_range[1]))
        self.hold_range = (float(hold_time_range[0]), float(hold_time_range[1]))
        self.clearance = float(flip_clearance)
        self.posture = self.robot.reflex_activation

    def bind(self, rows: Rows) -> None:
        n, m = rows.n, rows.model
        self.geoms = np.flatnonzero(
            (m.body_rootid[m.geom_bodyid] == rows.index.root_body)
            & ((m.geom_contype != 0) | (m.geom_conaffinity != 0))
        )
        self.t = np.zeros(n)
        self.flipped = np.zeros(n, dtype=bool)
        self.t_flip = np.zeros(n)
        self.t_unflip = np.zeros(n)

    def reset_row(self, rows: Rows, r: int, qpos, qvel, options) -> None:
        rng = rows.rngs[r]
        self.t[r] = 0.0
        self.flipped[r] = False
        self.t_flip[r] = float(rng.uniform(*self.flip_range))
        self.t_unflip[r] = self.t_flip[r] + float(rng.uniform(*self.hold_range))

    def _lowest_point(self, m: mujoco.MjModel, d: mujoco.MjData) -> float:
        """Lowest z of the robot's collision geoms (boxes, capsules, spheres exactly)."""
        g = self.geoms
        size = m.geom_size[g]
        rz = np.abs(d.geom_xmat[g][:, 6:9])  # |R[2, :]|: z extent per local axis
        typ = m.geom_type[g]
        ext = m.geom_rbound[g].copy()
        box = typ == mujoco.mjtGeom.mjGEOM_BOX
        ext[box] = (rz[box] * size[box]).sum(axis=1)
        cap = typ == mujoco.mjtGeom.mjGEOM_CAPSULE
        ext[cap] = size[cap, 0] + rz[cap, 2] * size[cap, 1]
        sph = typ == mujoco.mjtGeom.mjGEOM_SPHERE
        ext[sph] = size[sph, 0]
        return float((d.geom_xpos[g, 2] - ext).min())

    def _flip(self, rows: Rows, r: int) -> None:
        """Turn row r's robot over about its heading axis (see the env docstring)."""
        m, d, a = rows.model, rows.datas[r], rows.index.qadr
        yaw = float(rows.yaw[r])
        turn = np.array([0.0, math.cos(yaw), math.sin(yaw), 0.0])  # 180 deg about heading
        quat = np.zeros(4)
        mujoco.mju_mulQuat(quat, turn, d.qpos[a + 3 : a + 7].copy())
        d.qpos[a + 3 : a + 7] = quat
        d.qvel[:] = 0.0
        mujoco.mj_kinematics(m, d)
        d.qpos[a + 2] += self.clearance - self._lowest_point(m, d)
        mujoco.mj_forward(m, d)

    def pre_step(self, rows: Rows, idx: np.ndarray) -> None:
        for r in idx.tolist():
            t = float(self.t[r])
            if not self.flipped[r] and self.t_flip[r] <= t < self.t_unflip[r]:
                self._flip(rows, r)
                self.flipped[r] = True
            elif self.flipped[r] and t >= self.t_unflip[r]:
                self._flip(rows, r)
                self.flipped[r] = False
            self.t[r] = t + rows.dt

    def info(self, rows: Rows, idx: np.ndarray) -> Info:
        return {
            "flipped": self.flipped[idx].copy(),
            "flip_time": self.t_flip[idx].copy(),
            "unflip_time": self.t_unflip[idx].copy(),
        }

    def reward(self, rows: Rows, idx: np.ndarray, k: Info, a: np.ndarray):
        ud = k["ud"]
        e = rows.sensing.joint_norm(rows.v[idx]) - self.posture
        err = np.einsum("ij,ij->i", e, e) / e.shape[1]
        r_post = self.w_posture * ud * (1.0 - err / 4.0)
        r_fwd = self.w_forward * (1.0 - ud) * k["forward_velocity"]
        k["reward_posture"] = r_post
        k["reward_forward"] = r_fwd
        k["posture_error"] = err
        return r_post + r_fwd, np.zeros(len(idx), dtype=bool)


class AmosReflexEnv(AmosEnv):
    r"""AMOS-WD06 / AMOS-WD08 turned upside down during the episode and turned back later.

    ## Description
    The paper's self-protective reflex (Sect. 6.1, Fig. 21, note 7): when the machine is turned
    upside down, the UD signal (through NP1 and I1) drives all joints into a protective posture,
    and it walks on when it is turned back. Here a script turns the robot over at a seeded time
    and back again later.

    How the robot is turned (in ``_flip``, before the physics of a control step): the free
    joint's orientation is rotated by 180 degrees about the trunk's horizontal heading axis
    (``qpos[3:7] <- q_axis(heading, pi) * qpos[3:7]``), the trunk is lifted so that the lowest
    robot collision geom is ``flip_clearance`` above the floor, all velocities are zeroed, and
    ``mj_forward`` recomputes the state. The same rotation turns it back.

    Timing (s, drawn from the reset RNG): flip at t1 ~ U(``flip_time_range``), back at
    t1 + U(``hold_time_range``).

    ## Action Space
    As in ``AmosWalkEnv``: 18 (WD06) or 24 (WD08) motor outputs in [-1, 1], motor order
    ``TR1, CR1, FR1, ...`` (``env.unwrapped.action_names``).

    ## Observation Space
    As in ``AmosObstaclesEnv`` (``observation_structure``); the ``ud`` group carries the signal
    that NP1 preprocesses.

    ## Rewards
    ``reward = reward_posture + reward_forward - ctrl_cost - contact_cost`` with UD the true
    (noise-free) upside-down signal:

    - ``reward_posture = posture_weight * UD * (1 - mean((q - P)^2) / 4)``: closeness of the
      normalised joint angles q (``joint_angles`` group, in [-1, 1]) to the posture P of
      ``robot.reflex_activation`` (paper note 7: front TC +1, other TC -1, CTr +1, FTi +1);
    - ``reward_forward = forward_weight * (1 - UD) * v_forward``: walking forward while upright;
    - ``ctrl_cost`` as in ``AmosWalkEnv``; ``contact_cost_weight`` defaults to 0 here (the
      trunk lies on the floor while upside down).

    ``info`` holds ``flipped``, ``flip_time``, ``unflip_time`` and ``posture_error``.

    ## Starting State
    As in ``AmosWalkEnv``: the home posture at the origin facing +x.

    ## Episode End
    - Termination: none (``terminate_when_upside_down`` defaults to False here).
    - Truncation: 500 steps (20 s) through ``TimeLimit``; divergence as in ``AmosWalkEnv``.

    ## Arguments
    ``posture_weight`` (1.0), ``forward_weight`` (10.0), ``flip_time_range`` ((2.0, 4.0) s),
    ``hold_time_range`` ((4.0, 6.0) s), ``flip_clearance`` (0.01 m), and every argument of
    ``AmosWalkEnv`` except the command ones.

    ## Version History
    * v0: initial version.
    """

    scenario_class = ReflexScenario

    @property
    def posture(self) -> np.ndarray:
        """The note-7 posture in motor activations (``RobotSpec.reflex_activation``)."""
        return self.scenario.posture
