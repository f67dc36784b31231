"""Obstacle avoidance in seeded arenas: ``AmosWD06Obstacles-v0`` and ``AmosWD08Obstacles-v0``."""

from __future__ import annotations

import math
from dataclasses import dataclass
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
    add_obstacle_sensors,
    make_arena,
    obstacle_sensor_adr,
    pool_mocap_ids,
)
from amos_gym.envs.base import AmosEnv
from amos_gym.envs.core import Info, Rows, Scenario, TaskState
from amos_gym.envs.stuck import STUCK_RADIUS, STUCK_WINDOW, StuckTracker


@dataclass(eq=False)
class ObstaclesState(TaskState):
    """Per-row state of the obstacle task."""

    mocap_ids: np.ndarray  # mocap ids of the pool bodies (arena.POOL order)
    contact_adr: np.ndarray  # sensordata addresses of their contact sensors
    arenas: list[Arena | None]  # the row's arena
    collisions: np.ndarray  # (R,) steps that ended in contact with an obstacle
    events: np.ndarray  # (R,) contacts that started
    in_collision: np.ndarray  # (R,) the last step ended in contact
    path_length: np.ndarray  # (R,) m, sum of the per-step distances
    stuck: StuckTracker
    newly_stuck: np.ndarray  # (R,) s newly marked stuck by the last step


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
        add_obstacle_sensors(spec)

    def obstacle_geoms(self, model: mujoco.MjModel) -> list[int]:
        return [model.geom(f"{name}_geom").id for name, _ in POOL]

    def init_state(self, rows: Rows) -> ObstaclesState:
        n = rows.n
        return ObstaclesState(
            mocap_ids=pool_mocap_ids(rows.model),
            contact_adr=obstacle_sensor_adr(rows.model),
            arenas=[None] * n,
            collisions=np.zeros(n, dtype=np.int64),
            events=np.zeros(n, dtype=np.int64),
            in_collision=np.zeros(n, dtype=bool),
            path_length=np.zeros(n),
            stuck=StuckTracker(n, rows.dt, self.stuck_window, self.stuck_radius),
            newly_stuck=np.zeros(n),
        )

    def reset_row(self, state: ObstaclesState, rows: Rows, row: int, qpos, qvel, options) -> None:
        seed = options.get("arena_seed", self.arena_seed)
        if seed is None:
            seed = int(rows.rngs[row].integers(2**31 - 1))
        arena = make_arena(int(seed), size=self.arena_size)
        state.arenas[row] = arena
        field = rows.physics.field
        field(row, "mocap_pos")[state.mocap_ids] = arena.pos
        field(row, "mocap_quat")[state.mocap_ids] = arena.quat
        x, y, yaw = arena.start
        rows.index.set_yaw_xy(qpos, x, y, yaw)
        state.collisions[row] = state.events[row] = 0
        state.in_collision[row] = False
        state.path_length[row] = 0.0
        state.newly_stuck[row] = 0.0
        state.stuck.reset_rows(np.array([row]), np.array([[x, y]]))

    def info(self, state: ObstaclesState, idx: np.ndarray) -> Info:
        arenas = (state.arenas[row] for row in idx.tolist())
        return {
            "arena_seed": np.array([a.seed if a is not None else -1 for a in arenas]),
            "collisions": state.collisions[idx].copy(),
            "collision_events": state.events[idx].copy(),
            "stuck_time": state.stuck.stuck_time[idx].copy(),
            "path_length": state.path_length[idx].copy(),
        }

    def measure(self, state: ObstaclesState, rows: Rows, idx: np.ndarray, info: Info) -> Info:
        state.path_length[idx] += info["step_distance"]
        sd = rows.physics.sensordata
        found = (sd if len(idx) == rows.n else sd[idx]).take(state.contact_adr, axis=1)
        hit = found.any(axis=1)  # a contact between the robot and an obstacle
        state.collisions[idx] += hit
        state.events[idx] += hit & ~state.in_collision[idx]
        state.in_collision[idx] = hit
        newly = state.stuck.update_rows(idx, info["x_position"], info["y_position"])
        state.newly_stuck[idx] = newly
        return {"in_collision": hit, "stuck": newly > 0}

    def reward(self, state: ObstaclesState, rows: Rows, idx: np.ndarray, info: Info, action):
        r_prog = self.w_progress * info["forward_velocity"]
        r_col = np.where(state.in_collision[idx], -self.w_collision, 0.0)
        r_stuck = -self.w_stuck * state.newly_stuck[idx] / rows.dt
        terms = {"reward_progress": r_prog, "reward_collision": r_col, "reward_stuck": r_stuck}
        return r_prog + r_col + r_stuck, terms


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
    (``contact_cost_weight`` defaults to 0.05; ``randomize``, domain randomization per episode,
    included: ``docs/randomization.md``).

    ## Version History
    * v0: initial version.
    """

    scenario_class = ObstaclesScenario

    @property
    def arena(self) -> Arena | None:
        """The arena of the current episode."""
        return self.rows.state.arenas[0]

    # ------------------------------------------------------- scripted scenes
    def clear_obstacles(self) -> np.ndarray:
        """Park every pool body (an empty arena); returns the observation of the new scene."""
        d = self.data
        for i, mid in enumerate(self.rows.state.mocap_ids):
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
        mid = self.rows.state.mocap_ids[i]
        d.mocap_pos[mid] = (x, y, HALF_SIZES[kind][2] + 1e-3)
        d.mocap_quat[mid] = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
        mujoco.mj_forward(self.model, d)
        return self.observe()

    def reset_model(self) -> np.ndarray:
        self._placed = []
        return super().reset_model()
