"""Obstacle avoidance in seeded arenas: ``AmosWD06Obstacles-v0`` and ``AmosWD08Obstacles-v0``."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
from gymnasium import utils

from amos_gym.envs.arena import (
    HALF_SIZES,
    PARK_XY,
    PARK_Z,
    POOL,
    Arena,
    add_obstacle_pool,
    make_arena,
    pool_mocap_ids,
)
from amos_gym.envs.base import AmosEnv


class AmosObstaclesEnv(AmosEnv):
    r"""AMOS-WD06 / AMOS-WD08 walking among walls, corners, a dead end and boxes.

    ## Description
    The paper's obstacle avoidance test (Sects. 6.2 and 7.3: NP3 and NP4 drive lateral walking,
    turning and backing away). Each episode puts the robot into an arena of
    ``arena.make_arena(seed)``: a 3 x 3 m walled square with an inner corner, a U-shaped dead
    end and 3 to 8 scattered boxes.
    The obstacles are mocap bodies of a fixed pool (``arena.POOL``), so one compiled model serves
    every arena; unused ones are parked far away. The arena seed is drawn from the reset RNG, or
    fixed by ``arena_seed`` (constructor) or ``options={"arena_seed": k}`` (reset).

    ## Action Space
    As in ``AmosWalkEnv``: one motor-neuron output in [-1, 1] per leg joint in the motor order
    ``TR1, CR1, FR1, ...`` (``env.unwrapped.action_names``); 18 (WD06) or 24 (WD08).

    ## Observation Space
    As in ``AmosWalkEnv`` without the command: ``joint_angles``, ``foot_contacts``, ``ir`` (the
    IR readings carry the obstacle information), ``ud``, ``orientation``, ``velocities``; see
    ``env.unwrapped.observation_structure``.

    ## Rewards
    ``reward = reward_progress + reward_collision + reward_stuck - ctrl_cost - contact_cost``:

    - ``reward_progress = progress_weight * v_forward``: the trunk's displacement over the step
      along its heading / dt (m/s), so walking forward pays and walking on the spot does not;
    - ``reward_collision = -collision_weight`` on each step on which a robot geom touches an
      obstacle;
    - ``reward_stuck = -stuck_weight`` on each step on which the robot is stuck: it has stayed
      within ``stuck_radius`` (0.1 m) of one point for ``stuck_time`` (10 s) or longer;
    - ``ctrl_cost``, ``contact_cost`` as in ``AmosWalkEnv`` (the normal force on the trunk parts,
      from the floor or from obstacles, over the robot's weight).

    ``info`` counts ``collisions`` (steps in contact with an obstacle, this episode),
    ``collision_events`` (new contacts), ``stuck_time`` (s), ``path_length`` (m) and the
    ``arena_seed``.

    ## Starting State
    The home posture at the arena's start pose (x, y, yaw), at least 0.45 m from any obstacle,
    with the same noise as ``AmosWalkEnv``.

    ## Episode End
    - Termination: upside down (UD > 0.75) if ``terminate_when_upside_down``.
    - Truncation: 1500 steps (60 s) through ``TimeLimit``; divergence as in ``AmosWalkEnv``.

    ## Arguments
    ``progress_weight`` (10.0), ``collision_weight`` (1.0), ``stuck_weight`` (1.0),
    ``stuck_radius`` (0.1 m), ``stuck_time`` (10.0 s), ``arena_seed`` (None: from the reset RNG),
    ``arena_size`` (3.0 m), and every argument of ``AmosWalkEnv`` except the command ones
    (``contact_cost_weight`` defaults to 0.05).

    ## Version History
    * v0: initial version.
    """

    def __init__(
        self,
        robot: str = "wd06",
        progress_weight: float = 10.0,
        collision_weight: float = 1.0,
        stuck_weight: float = 1.0,
        stuck_radius: float = 0.1,
        stuck_time: float = 10.0,
        arena_seed: int | None = None,
        arena_size: float = 3.0,
        **kwargs: Any,
    ) -> None:
        self._w_progress = float(progress_weight)
        self._w_collision = float(collision_weight)
        self._w_stuck = float(stuck_weight)
        self._stuck_radius = float(stuck_radius)
        self._stuck_time = float(stuck_time)
        self._arena_seed = arena_seed
        self._arena_size = float(arena_size)
        self.arena: Arena | None = None
        AmosEnv.__init__(self, robot=robot, **kwargs)
        utils.EzPickle.__init__(
            self,
            robot=robot,
            progress_weight=progress_weight,
            collision_weight=collision_weight,
            stuck_weight=stuck_weight,
            stuck_radius=stuck_radius,
            stuck_time=stuck_time,
            arena_seed=arena_seed,
            arena_size=arena_size,
            **kwargs,
        )
        self._mocap_ids = pool_mocap_ids(self.model)

    def _edit_spec(self, spec: mujoco.MjSpec) -> None:
        add_obstacle_pool(spec)

    # ------------------------------------------------------- scripted scenes
    def clear_obstacles(self) -> np.ndarray:
        """Park every pool body (an empty arena); returns the observation of the new scene."""
        d = self.data
        for i, mid in enumerate(self._mocap_ids):
            d.mocap_pos[mid] = (PARK_XY[0] + 2.0 * i, PARK_XY[1], PARK_Z)
            d.mocap_quat[mid] = (1.0, 0.0, 0.0, 0.0)
        self._placed: list[int] = []
        mujoco.mj_forward(self.model, d)
        return self.observe()

    def place_obstacle(
        self, kind: str, x: float, y: float, yaw: float = 0.0, frame: str = "robot"
    ) -> np.ndarray:
        """Put a free pool body of ``kind`` (``arena.POOL_COUNTS``) on the floor at (x, y, yaw).

        ``frame="robot"``: in the trunk's heading frame now (x forward, y left, yaw relative to
        the heading); ``"world"``: world coordinates. Returns the observation of the new scene,
        so scripted situations such as the paper's Figs. 23-25 need no private access.
        """
        if kind not in HALF_SIZES:
            raise ValueError(f"unknown obstacle kind {kind!r}; valid: {tuple(HALF_SIZES)}")
        if frame not in ("robot", "world"):
            raise ValueError(f"frame must be 'robot' or 'world', got {frame!r}")
        placed = getattr(self, "_placed", [])
        free = [i for i, (_, k) in enumerate(POOL) if k == kind and i not in placed]
        if not free:
            raise ValueError(f"no free {kind} body left in the pool")
        i = free[0]
        self._placed = [*placed, i]
        if frame == "robot":
            x0, y0, h = self.robot_pose()
            c, s = math.cos(h), math.sin(h)
            x, y, yaw = x0 + c * x - s * y, y0 + s * x + c * y, h + yaw
        d = self.data
        mid = self._mocap_ids[i]
        d.mocap_pos[mid] = (x, y, HALF_SIZES[kind][2] + 1e-3)
        d.mocap_quat[mid] = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
        mujoco.mj_forward(self.model, d)
        return self.observe()

    def _obstacle_geoms(self) -> list[int]:
        return [self.model.geom(f"{name}_geom").id for name, _ in POOL]

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        self._reset_options = options or {}
        return super().reset(seed=seed, options=options)

    def _task_reset(self, qpos: np.ndarray, qvel: np.ndarray) -> None:
        opts = getattr(self, "_reset_options", {})
        seed = opts.get("arena_seed", self._arena_seed)
        if seed is None:
            seed = int(self.np_random.integers(2**31 - 1))
        self.arena = make_arena(int(seed), size=self._arena_size)
        self._placed = []
        self.data.mocap_pos[self._mocap_ids] = self.arena.pos
        self.data.mocap_quat[self._mocap_ids] = self.arena.quat
        x, y, yaw = self.arena.start
        self._set_yaw_xy(qpos, x, y, yaw)
        self._anchor = (x, y)
        self._anchor_time = 0.0
        self._stuck_total = 0.0
        self._collisions = 0
        self._collision_events = 0
        self._in_collision = False
        self._path_length = 0.0

    def _task_info(self) -> dict[str, Any]:
        return {
            "arena_seed": self.arena.seed if self.arena is not None else None,
            "collisions": self._collisions,
            "collision_events": self._collision_events,
            "stuck_time": self._stuck_total,
            "path_length": self._path_length,
        }

    def _task_reward(self, a: np.ndarray, k: dict[str, Any]) -> tuple[float, bool]:
        dt = self.dt
        q = self.data.qpos
        x, y = float(q[self._qadr]), float(q[self._qadr + 1])
        self._path_length += k["step_distance"]
        hit = self._robot_contacts() > 0
        if hit:
            self._collisions += 1
            if not self._in_collision:
                self._collision_events += 1
        self._in_collision = hit
        if math.hypot(x - self._anchor[0], y - self._anchor[1]) > self._stuck_radius:
            self._anchor = (x, y)
            self._anchor_time = 0.0
        else:
            self._anchor_time += dt
        stuck = self._anchor_time >= self._stuck_time
        if stuck:
            self._stuck_total += dt
        r_prog = self._w_progress * k["forward_velocity"]
        r_col = -self._w_collision if hit else 0.0
        r_stuck = -self._w_stuck if stuck else 0.0
        k["reward_progress"] = r_prog
        k["reward_collision"] = r_col
        k["reward_stuck"] = r_stuck
        k["in_collision"] = hit
        k["stuck"] = stuck
        return r_prog + r_col + r_stuck, False
