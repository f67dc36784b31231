"""Obstacle avoidance in seeded arenas: ``AmosWD06Obstacles-v0`` and ``AmosWD08Obstacles-v0``."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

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
from amos_gym.envs.core import Info, Rows, Scenario
from amos_gym.envs.stuck import STUCK_RADIUS, STUCK_WINDOW, StuckTracker


class ObstaclesScenario(Scenario):
    """The obstacle task of :class:`AmosObstaclesEnv` (its docstring is the specification)."""

    def __init__(
        self,
        robot: str = "wd06",
        progress_weight: float = 10.0,
        collision_weight: float = 1.0,
        stuck_weight: float = 1.0,
        stuck_radius: float = STUCK_RADIUS,
        stuck_window: float = STUCK_WINDOW,
        arena_seed: int | None = None,
        arena_size: float = 3.0,
        **kwargs: Any,
    ) -> None:
        super().__init__(robot=robot, **kwargs)
        self.w_progress = float(progress_weight)
        self.w_collision = float(collision_weight)
        self.w_stuck = float(stuck_weight)
        self.stuck_radius = float(stuck_radius)
        self.stuck_window = float(stuck_window)
        self.arena_seed = arena_seed
        self.arena_size = float(arena_size)

    def edit_spec(self, spec: mujoco.MjSpec) -> None:
        add_obstacle_pool(spec)

    def obstacle_geoms(self, model: mujoco.MjModel) -> list[int]:
        return [model.geom(f"{name}_geom").id for name, _ in POOL]

    def bind(self, rows: Rows) -> None:
        n = rows.n
        self.mocap_ids = pool_mocap_ids(rows.model)
        self.arenas: list[Arena | None] = [None] * n
        self.collisions = np.zeros(n, dtype=np.int64)
        self.events = np.zeros(n, dtype=np.int64)
        self.in_collision = np.zeros(n, dtype=bool)
        self.path_length = np.zeros(n)
        self.stuck = StuckTracker(n, rows.dt, self.stuck_window, self.stuck_radius)

    def reset_row(self, rows: Rows, r: int, qpos, qvel, options) -> None:
        seed = options.get("arena_seed", self.arena_seed)
        if seed is None:
            seed = int(rows.rngs[r].integers(2**31 - 1))
        arena = make_arena(int(seed), size=self.arena_size)
        self.arenas[r] = arena
        d = rows.datas[r]
        d.mocap_pos[self.mocap_ids] = arena.pos
        d.mocap_quat[self.mocap_ids] = arena.quat
        x, y, yaw = arena.start
        rows.index.set_yaw_xy(qpos, x, y, yaw)
        self.collisions[r] = self.events[r] = 0
        self.in_collision[r] = False
        self.path_length[r] = 0.0
        self.stuck.reset_rows(np.array([r]), np.array([[x, y]]))

    def info(self, rows: Rows, idx: np.ndarray) -> Info:
        return {
            "arena_seed": np.array(
                [a.seed if a is not None else -1 for a in (self.arenas[r] for r in idx.tolist())]
            ),
            "collisions": self.collisions[idx].copy(),
            "collision_events": self.events[idx].copy(),
            "stuck_time": self.stuck.stuck_time[idx].copy(),
            "path_length": self.path_length[idx].copy(),
        }

    def reward(self, rows: Rows, idx: np.ndarray, k: Info, a: np.ndarray):
        self.path_length[idx] += k["step_distance"]
        hit = np.array(
            [rows.index.obstacle_contacts(rows.model, rows.datas[r]) > 0 for r in idx.tolist()]
        )
        self.collisions[idx] += hit
        self.events[idx] += hit & ~self.in_collision[idx]
        self.in_collision[idx] = hit
        xy = np.stack([k["x_position"], k["y_position"]], axis=1)
        active = np.zeros(rows.n, dtype=bool)
        active[idx] = True
        full = np.zeros((rows.n, 2))
        full[idx] = xy
        new = self.stuck.update(full, active)[idx]
        r_prog = self.w_progress * k["forward_velocity"]
        r_col = np.where(hit, -self.w_collision, 0.0)
        r_stuck = -self.w_stuck * new / rows.dt
        k["reward_progress"] = r_prog
        k["reward_collision"] = r_col
        k["reward_stuck"] = r_stuck
        k["in_collision"] = hit
        k["stuck"] = new > 0
        return r_prog + r_col + r_stuck, np.zeros(len(idx), dtype=bool)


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
    - ``reward_stuck = -stuck_weight * (seconds newly found stuck) / dt``: the robot is stuck
      during any ``stuck_window`` (20 s) window in which every trunk position lies within
      ``stuck_radius`` (0.1 m) of the window's mean position (:mod:`amos_gym.envs.stuck`, the
      project's one definition). A window is judged when it ends, so the steps of a window
      that qualifies are charged on the step that completes it, and each stuck step is charged
      once: over an episode the term sums to ``-stuck_weight * stuck steps``;
    - ``ctrl_cost``, ``contact_cost`` as in ``AmosWalkEnv`` (the normal force on the trunk parts,
      from the floor or from obstacles, over the robot's weight).

    ``info`` counts ``collisions`` (steps in contact with an obstacle, this episode),
    ``collision_events`` (new contacts), ``in_collision``, ``stuck`` (this step completed a stuck
    window), ``stuck_time`` (s, the definition above), ``path_length`` (m, summed per step) and
    the ``arena_seed``.

    ## Starting State
    The home posture at the arena's start pose (x, y, yaw), at least 0.45 m from any obstacle,
    with the same noise as ``AmosWalkEnv``.

    ## Episode End
    - Termination: upside down (UD > 0.75) if ``terminate_when_upside_down``.
    - Truncation: 1500 steps (60 s) through ``TimeLimit``; divergence as in ``AmosWalkEnv``.

    ## Arguments
    ``progress_weight`` (10.0), ``collision_weight`` (1.0), ``stuck_weight`` (1.0),
    ``stuck_radius`` (0.1 m), ``stuck_window`` (20.0 s), ``arena_seed`` (None: from the reset RNG),
    ``arena_size`` (3.0 m), and every argument of ``AmosWalkEnv`` except the command ones
    (``contact_cost_weight`` defaults to 0.05).

    ## Version History
    * v0: initial version.
    """

    scenario_class = ObstaclesScenario

    @property
    def arena(self) -> Arena | None:
        """The arena of the current episode."""
        return self.scenario.arenas[0]

    # ------------------------------------------------------- scripted scenes
    def clear_obstacles(self) -> np.ndarray:
        """Park every pool body (an empty arena); returns the observation of the new scene."""
        d = self.data
        for i, mid in enumerate(self.scenario.mocap_ids):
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
        mid = self.scenario.mocap_ids[i]
        d.mocap_pos[mid] = (x, y, HALF_SIZES[kind][2] + 1e-3)
        d.mocap_quat[mid] = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
        mujoco.mj_forward(self.model, d)
        return self.observe()

    def reset_model(self) -> np.ndarray:
        self._placed = []
        return super().reset_model()
