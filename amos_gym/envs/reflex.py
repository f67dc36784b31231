"""Protective reflex when turned upside down: ``AmosWD06Reflex-v0``, ``AmosWD08Reflex-v0``."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
from gymnasium import utils

from amos_gym.envs.base import AmosEnv
from amos_gym.robots import get_robot


def reflex_posture(robot: str) -> np.ndarray:
    """Activations of the protective posture (paper note 7), in motor order; see
    :attr:`amos_gym.robots.RobotSpec.reflex_activation`."""
    return get_robot(robot).reflex_activation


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
      :func:`reflex_posture` (front TC +1, other TC -1, CTr +1, FTi +1);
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
        self._w_posture = float(posture_weight)
        self._w_forward = float(forward_weight)
        self._flip_range = (float(flip_time_range[0]), float(flip_time_range[1]))
        self._hold_range = (float(hold_time_range[0]), float(hold_time_range[1]))
        self._clearance = float(flip_clearance)
        AmosEnv.__init__(
            self,
            robot=robot,
            contact_cost_weight=contact_cost_weight,
            terminate_when_upside_down=terminate_when_upside_down,
            **kwargs,
        )
        utils.EzPickle.__init__(
            self,
            robot=robot,
            posture_weight=posture_weight,
            forward_weight=forward_weight,
            flip_time_range=flip_time_range,
            hold_time_range=hold_time_range,
            flip_clearance=flip_clearance,
            contact_cost_weight=contact_cost_weight,
            terminate_when_upside_down=terminate_when_upside_down,
            **kwargs,
        )
        self.posture = self.robot.reflex_activation
        m = self.model
        self._flip_geoms = np.flatnonzero(
            (m.body_rootid[m.geom_bodyid] == self.root_body)
            & ((m.geom_contype != 0) | (m.geom_conaffinity != 0))
        )

    def _task_reset(self, qpos: np.ndarray, qvel: np.ndarray) -> None:
        self._t = 0.0
        self._flipped = False
        self._t_flip = float(self.np_random.uniform(*self._flip_range))
        self._t_unflip = self._t_flip + float(self.np_random.uniform(*self._hold_range))

    def _lowest_point(self) -> float:
        """Lowest z of the robot's collision geoms (boxes, capsules, spheres exactly)."""
        m, d, g = self.model, self.data, self._flip_geoms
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

    def _flip(self) -> None:
        """Turn the robot over about its heading axis (see the class docstring)."""
        m, d, a = self.model, self.data, self._qadr
        yaw = self._yaw
        turn = np.array([0.0, math.cos(yaw), math.sin(yaw), 0.0])  # 180 deg about heading
        quat = np.zeros(4)
        mujoco.mju_mulQuat(quat, turn, d.qpos[a + 3 : a + 7].copy())
        d.qpos[a + 3 : a + 7] = quat
        d.qvel[:] = 0.0
        mujoco.mj_kinematics(m, d)
        d.qpos[a + 2] += self._clearance - self._lowest_point()
        mujoco.mj_forward(m, d)

    def _task_pre_step(self) -> None:
        t = self._t
        if not self._flipped and self._t_flip <= t < self._t_unflip:
            self._flip()
            self._flipped = True
        elif self._flipped and t >= self._t_unflip:
            self._flip()
            self._flipped = False
        self._t = t + self.dt

    def _task_info(self) -> dict[str, Any]:
        return {
            "flipped": self._flipped,
            "flip_time": self._t_flip,
            "unflip_time": self._t_unflip,
        }

    def _task_reward(self, a: np.ndarray, k: dict[str, Any]) -> tuple[float, bool]:
        ud = self.ud_true
        e = self.joint_norm - self.posture
        err = float(e @ e) / e.size
        r_post = self._w_posture * ud * (1.0 - err / 4.0)
        r_fwd = self._w_forward * (1.0 - ud) * k["forward_velocity"]
        k["reward_posture"] = r_post
        k["reward_forward"] = r_fwd
        k["posture_error"] = err
        return r_post + r_fwd, False
