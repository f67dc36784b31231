"""Walking over seeded uneven ground: ``AmosWD06Rough-v0`` and ``AmosWD08Rough-v0``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from typing import Any

import mujoco
import numpy as np

from amos_gym.envs import terrain as tr
from amos_gym.envs.base import AmosEnv
from amos_gym.envs.core import UPSIDE_DOWN, Info, Rows, Scenario, TaskState
from amos_gym.envs.scene import resolve_xml
from amos_gym.envs.stuck import STUCK_RADIUS, STUCK_WINDOW, StuckTracker
from amos_gym.robots import RobotSpec, get_robot

#: Terrain ids of each split: a held-out (``"eval"``) terrain is reachable by no training seed.
SPLITS: dict[str, tuple[int, int]] = {"train": (0, 2**31), "eval": (2**31, 2**32)}
TERRAINS: tuple[str, ...] = (*tr.KINDS, "mixed")
#: Start pose noise: y uniform in +-START_Y (m), yaw in +-START_YAW (rad).
START_Y = 0.02
START_YAW = 0.02
#: Largest ``obstacle_height`` (fraction of the leg length).
MAX_OBSTACLE = 1.5
#: Half extents (m) of the robot's footprint at the start: a placed grid's highest cell under it
#: lifts the start pose (WD06's feet stand within x -0.13..0.16, |y| <= 0.14).
FOOTPRINT = (0.2, 0.16)
_KIND_WIDTH = max(len(k) for k in (*TERRAINS, "custom"))


@cache
def _leg_length(robot_name: str) -> float:
    robot = get_robot(robot_name)
    model = mujoco.MjModel.from_xml_path(str(resolve_xml(robot.scene_xml)))
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)  # at qpos0: CTr 0, FTi 0, the tibia spring at rest
    lengths = []
    for leg in robot.legs:
        ctr = data.xanchor[model.joint(f"{leg.name}_CTr").id]
        fti = data.xanchor[model.joint(f"{leg.name}_FTi").id]
        foot = model.geom(f"{leg.name}_foot").id
        tibia = np.linalg.norm(data.geom_xpos[foot] - fti) + model.geom_size[foot, 0]
        lengths.append(np.linalg.norm(fti - ctr) + tibia)
    return float(np.mean(lengths))


def leg_length(robot: str | RobotSpec) -> float:
    """The leg length (m) of a robot: femur (the CTr joint axis to the FTi joint axis) plus tibia
    (the FTi joint axis to the bottom of the foot sphere, along the tibia with its spring at
    rest), measured on the robot's model; the mean over the legs (they are equal). WD06:
    0.055 + 0.093 = 0.148 m; WD08: 0.045 + 0.076 = 0.121 m."""
    return _leg_length(robot if isinstance(robot, str) else robot.name)


@dataclass(eq=False)
class RoughState(TaskState):
    """Per-row state of the rough-terrain task."""

    mocap_ids: np.ndarray  # mocap ids of the terrain pool (pool order)
    terrains: list[tr.Terrain | None]  # the row's terrain
    first: np.ndarray  # (R,) int64: the first terrain box in the row's pool (its window)
    lo: np.ndarray  # (R,) m: the window stays while lo < trunk x <= hi
    hi: np.ndarray  # (R,)
    kind: np.ndarray  # (R,) str: the terrain's kind ("custom" for a placed grid)
    terrain_id: np.ndarray  # (R,) int64 (-1: a placed grid)
    height: np.ndarray  # (R,) m, the terrain's height (see terrain.Terrain)
    angle: np.ndarray  # (R,) deg, the slope's angle (0 otherwise)
    progress: np.ndarray  # (R,) m along +x since reset
    falls: np.ndarray  # (R,) times the true UD rose above core.UPSIDE_DOWN
    upside: np.ndarray  # (R,) bool: the last step ended upside down
    stuck: StuckTracker
    newly_stuck: np.ndarray  # (R,) s newly marked stuck by the last step


class RoughScenario(Scenario):
    """The rough-terrain task of :class:`AmosRoughEnv` (its docstring is the specification)."""

    def __init__(
        self,
        robot: str = "wd06",
        terrain: str = "blocks",
        terrain_height: float = 0.02,
        slope_angle: float = 10.0,
        obstacle_height: float = 0.5,
        terrain_split: str = "train",
        progress_weight: float = 10.0,
        stuck_weight: float = 1.0,
        stuck_radius: float = STUCK_RADIUS,
        stuck_window: float = STUCK_WINDOW,
        terminate_off_track: bool = True,
        **kwargs: Any,
    ) -> None:
        super().__init__(robot=robot, **kwargs)
        self.terminate_off_track = bool(terminate_off_track)
        if terrain not in TERRAINS:
            raise ValueError(f"terrain must be one of {', '.join(TERRAINS)}, got {terrain!r}")
        if terrain_split not in SPLITS:
            raise ValueError(f"terrain_split must be 'train' or 'eval', got {terrain_split!r}")
        top = tr.MAX_TOP / 3 if terrain in ("steps", "mixed") else tr.MAX_TOP
        self.terrain = terrain
        self.terrain_height = _within("terrain_height", terrain_height, 0.0, top, "m")
        self.slope_angle = _within("slope_angle", slope_angle, 0.0, 30.0, "degrees")
        self.obstacle_height = _within(
            "obstacle_height", obstacle_height, 0.0, MAX_OBSTACLE, "leg lengths"
        )
        self.terrain_split = terrain_split
        self.leg_length = leg_length(self.robot)
        self.w_progress = float(progress_weight)
        self.w_stuck = float(stuck_weight)
        self.stuck_radius = float(stuck_radius)
        self.stuck_window = float(stuck_window)

    def edit_spec(self, spec: mujoco.MjSpec) -> None:
        tr.add_terrain_pool(spec)

    def init_state(self, rows: Rows) -> RoughState:
        n = rows.n
        return RoughState(
            mocap_ids=tr.pool_mocap_ids(rows.model),
            terrains=[None] * n,
            first=np.zeros(n, dtype=np.int64),
            lo=np.full(n, -np.inf),
            hi=np.full(n, np.inf),
            kind=np.full(n, "", dtype=f"<U{_KIND_WIDTH}"),
            terrain_id=np.full(n, -1, dtype=np.int64),
            height=np.zeros(n),
            angle=np.zeros(n),
            progress=np.zeros(n),
            falls=np.zeros(n, dtype=np.int64),
            upside=np.zeros(n, dtype=bool),
            stuck=StuckTracker(n, rows.dt, self.stuck_window, self.stuck_radius),
            newly_stuck=np.zeros(n),
        )

    def make_terrain(self, terrain_id: int) -> tr.Terrain:
        """The terrain of ``terrain_id`` with this scenario's kind and parameters."""
        kind = self.terrain
        if kind == "mixed":  # the kind the id draws decides which height applies
            kind = tr.make_terrain("mixed", terrain_id, 0.0, self.slope_angle).kind
        height = self.obstacle_height * self.leg_length if kind == "obstacle" else 0.0
        height = self.terrain_height if kind in ("blocks", "steps") else height
        return tr.make_terrain(self.terrain, terrain_id, height, self.slope_angle)

    def reset_row(self, state: RoughState, rows: Rows, row: int, qpos, qvel, options) -> None:
        rng = rows.rngs[row]
        lift = 0.0
        if "heights" in options:
            terrain = tr.grid_terrain(options["heights"], options.get("heights_origin"))
            lift = terrain.top_under(*FOOTPRINT)  # above the highest cell under the robot
        else:
            lo, hi = SPLITS[self.terrain_split]
            tid = options.get("terrain_id")
            if tid is None:
                tid = int(rng.integers(lo, hi))
            elif not lo <= int(tid) < hi:
                raise ValueError(
                    f"terrain_id {tid} is not in the {self.terrain_split!r} split "
                    f"[{lo}, {hi}) (terrain_split={self.terrain_split!r})"
                )
            terrain = self.make_terrain(int(tid))
        state.terrains[row] = terrain
        state.kind[row] = terrain.kind
        state.terrain_id[row] = terrain.terrain_id
        state.height[row] = terrain.height
        state.angle[row] = terrain.angle
        self.place_window(state, rows, row, 0.0, force=True)
        y, yaw = rng.uniform(-START_Y, START_Y), rng.uniform(-START_YAW, START_YAW)
        rows.index.set_yaw_xy(qpos, 0.0, float(y), float(yaw))
        qpos[rows.index.qadr + 2] += lift
        state.progress[row] = 0.0
        state.falls[row] = 0
        state.upside[row] = False
        state.newly_stuck[row] = 0.0
        state.stuck.reset_rows(np.array([row]), np.array([[0.0, y]]))

    def place_window(
        self, state: RoughState, rows: Rows, row: int, x: float, force: bool = False
    ) -> None:
        """Move the row's pool to the window of a trunk at ``x`` (if it changed)."""
        terrain = state.terrains[row]
        assert terrain is not None
        first = terrain.first(x)
        state.lo[row], state.hi[row] = terrain.bounds(x)
        if force or first != state.first[row]:
            state.first[row] = first
            pos, quat = terrain.window(first)
            rows.physics.field(row, "mocap_pos")[state.mocap_ids] = pos
            rows.physics.field(row, "mocap_quat")[state.mocap_ids] = quat

    def pre_step(self, state: RoughState, rows: Rows, idx: np.ndarray) -> None:
        x = rows.pose[idx, 0]
        moved = (x <= state.lo[idx]) | (x > state.hi[idx])
        if moved.any():
            for row, xr in zip(idx[moved].tolist(), x[moved].tolist(), strict=True):
                self.place_window(state, rows, row, xr)

    def info(self, state: RoughState, idx: np.ndarray) -> Info:
        return {
            "progress": state.progress[idx].copy(),
            "falls": state.falls[idx].copy(),
            "stuck_time": state.stuck.stuck_time[idx].copy(),
            "terrain_kind": state.kind[idx].copy(),
            "terrain_height": state.height[idx].copy(),
            "terrain_angle": state.angle[idx].copy(),
            "terrain_id": state.terrain_id[idx].copy(),
            "terrain_split": np.full(len(idx), self.terrain_split),
        }

    def measure(self, state: RoughState, rows: Rows, idx: np.ndarray, info: Info) -> Info:
        state.progress[idx] = info["x_position"]  # the trunk starts at x = 0
        upside = info["ud"] > UPSIDE_DOWN
        state.falls[idx] += upside & ~state.upside[idx]
        state.upside[idx] = upside
        state.newly_stuck[idx] = state.stuck.update_rows(
            idx, info["x_position"], info["y_position"]
        )
        return {}

    def terminated(self, state: RoughState, rows: Rows, idx: np.ndarray, info: Info) -> np.ndarray:
        done = super().terminated(state, rows, idx, info)
        if self.terminate_off_track:
            done = done | (np.abs(info["y_position"]) > tr.LANE / 2)
        return done

    def reward(self, state: RoughState, rows: Rows, idx: np.ndarray, info: Info, action):
        r_prog = self.w_progress * info["x_velocity"]
        r_stuck = -self.w_stuck * state.newly_stuck[idx] / rows.dt
        return r_prog + r_stuck, {"reward_progress": r_prog, "reward_stuck": r_stuck}


def _within(name: str, value: Any, low: float, high: float, unit: str) -> float:
    """``value`` as a float in [low, high], else ``ValueError`` naming ``name``."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        x = math.nan
    if not (math.isfinite(x) and low <= x <= high):
        raise ValueError(f"{name} must be a number in [{low}, {high:.4g}] {unit}, got {value!r}")
    return x


class AmosRoughEnv(AmosEnv):
    r"""AMOS-WD06 / AMOS-WD08 walking forward over seeded uneven ground.

    ## Description
    The robot walks along +x over a track of ``terrain.LENGTH`` (3 m) by ``terrain.LANE``
    (0.6 m) of uneven ground, after a flat start zone of 0.25 to 0.35 m: random blocks, steps
    up and down, slopes, or one obstacle to climb (``amos_gym.envs.terrain`` describes each).
    The paper's forward gait (``LocomotionPolicy(robot, pattern="forward")``) walks 2.93 m
    (WD06) and 2.06 m (WD08) in the 40 s of an episode on flat ground, so the track covers an
    episode. The terrain is made of boxes of 0.1 x 0.1 x 0.3 m, each sunk to its cell's
    height (or tilted for a slope), shown by a fixed pool of ``terrain.POOL_SIZE`` (72) mocap
    bodies in a window from 0.35 m behind the trunk to 0.7 m or more ahead that follows it; so
    one compiled model serves every terrain and every row of a batch holds its own (height
    fields would be model data, shared by the batch).

    Each episode's terrain is a pure function of its terrain id (``terrain.make_terrain``). At
    reset the id is drawn from the reset RNG inside the split's range (``SPLITS``): ids
    [0, 2^31) for ``terrain_split="train"``, [2^31, 2^32) for ``"eval"``, so a held-out terrain
    is reachable only from the eval split, whatever the seed. ``options={"terrain_id": k}``
    picks one (in the env's split, else ``ValueError``). ``options={"heights": grid}`` places
    a custom grid of cell heights instead (m, ``terrain.grid_terrain``: cell (i, j) of 0.1 m,
    the grid centred on the origin, or with its corner at ``options["heights_origin"]``;
    0 is the floor), and the robot starts lifted by its highest cell under the robot (within
    x, y = +-0.2, +-0.16 m): scripted scenes such as a hole under one foot or a step in front
    of a leg; ``env.unwrapped.place_terrain(grid)`` places one after reset.

    The leg length, the unit of ``obstacle_height``, is the femur (CTr joint to FTi joint) plus
    the tibia (FTi joint to the bottom of the foot sphere): 0.148 m (WD06), 0.121 m (WD08)
    (``leg_length``). The paper's forward gait of WD06 lifts its feet 1.1 to 2.1 cm and climbs
    an obstacle of 0.12 leg lengths (1.8 cm; seeds 0-2), not one of 0.14
    (``benchmarks/bench_terrain.py`` surveys every kind); the default 0.5 is for learners.

    ## Action Space
    As in ``AmosWalkEnv``: one motor-neuron output in [-1, 1] per leg joint in the motor order
    ``TR1, CR1, FR1, ...`` (``env.unwrapped.action_names``); 18 (WD06) or 24 (WD08), plus ``BJ``
    with ``drive_backbone=True`` and ``tail_yaw, tail_pitch`` with ``drive_tail=True`` (WD06).

    ## Observation Space
    As in ``AmosWalkEnv`` without the command: ``joint_angles``, ``foot_contacts``, ``ir`` (the
    rays see the terrain boxes: a box ahead above the front IRs' height, 9.5 cm (WD06) or
    7.9 cm (WD08) on flat ground, reads on ``FR`` / ``FL``), ``ud``, ``orientation``,
    ``velocities``; the terrain itself is not observed.

    ## Rewards
    ``reward = reward_progress + reward_stuck + reward_ctrl + reward_contact``:

    - ``reward_progress = progress_weight * v_x``: the trunk's world-x displacement over the
      step / dt (m/s): progress along the track;
    - ``reward_stuck = -stuck_weight * (seconds newly found stuck) / dt``, the project's one
      definition of stuck (``amos_gym.envs.stuck``; as in ``AmosObstaclesEnv``);
    - ``reward_ctrl``, ``reward_contact`` as in ``AmosWalkEnv`` (a belly on a block costs).

    ``info`` adds ``progress`` (m along +x since reset), ``falls`` (times the true UD rose above
    0.75: 0 or 1 while a fall terminates), ``stuck_time`` (s), ``terrain_kind`` (a kind, or
    ``"custom"``), ``terrain_height`` (m: the blocks' bound, each step's rise, the slope's
    highest plateau, the obstacle's height), ``terrain_angle`` (deg, the slope's; else 0),
    ``terrain_id`` (-1 for a custom grid) and ``terrain_split``.

    ## Starting State
    The home posture at the origin facing +x, with y uniform in +-0.02 m and yaw in +-0.02 rad
    from the reset RNG, and the joint noise of ``AmosWalkEnv``.

    ## Episode End
    - Termination: upside down (UD > 0.75) if ``terminate_when_upside_down``; off the track
      (the trunk's |y| > 0.3 m, half the lane) if ``terminate_off_track``: uneven ground turns
      the paper's gait (on 2 cm blocks it drifted 1.4 m sideways in 40 s, on flat ground
      < 0.1 m), and beside the lane is flat floor, where progress would be cheaper.
    - Truncation: 1000 steps (40 s) through ``TimeLimit``; divergence as in ``AmosWalkEnv``.

    ## Arguments
    | argument              | default    | meaning                                              |
    |-----------------------|------------|------------------------------------------------------|
    | `terrain`             | `"blocks"` | `blocks`, `steps`, `slope`, `obstacle` or `mixed`    |
    | `terrain_height`      | 0.02       | m: blocks' bound, or each step's rise; [0, 0.25]     |
    |                       |            | (steps, mixed: [0, 0.0833])                          |
    | `slope_angle`         | 10.0       | degrees, the slopes' angle; [0, 30]                  |
    | `obstacle_height`     | 0.5        | leg lengths, the obstacle's height; [0, 1.5]         |
    | `terrain_split`       | `"train"`  | `train` (ids [0, 2^31)) or `eval` (ids [2^31, 2^32)) |
    | `progress_weight`     | 10.0       | weight of `reward_progress`                          |
    | `stuck_weight`        | 1.0        | weight of `reward_stuck`                             |
    | `stuck_radius`        | 0.1        | m, radius of the stuck definition                    |
    | `stuck_window`        | 20.0       | s, window of the stuck definition                    |
    | `terminate_off_track` | True       | terminate when the trunk leaves the lane             |

    and every argument of ``AmosWalkEnv`` except the command ones (``drive_backbone``,
    ``drive_tail``, ``randomize`` included). A value out of its range raises ``ValueError``
    naming the argument. ``terrain="mixed"`` draws the kind from the terrain id.

    ## Version History
    * v0: initial version.
    """

    scenario_class = RoughScenario

    @property
    def terrain(self) -> tr.Terrain | None:
        """The terrain of the current episode."""
        return self.rows.state.terrains[0]

    @property
    def leg_length(self) -> float:
        """The robot's leg length (m), the unit of ``obstacle_height``."""
        return self.scenario.leg_length

    def place_terrain(
        self, heights: np.ndarray, origin: tuple[float, float] | None = None
    ) -> np.ndarray:
        """Replace the terrain by a custom grid of cell heights (``terrain.grid_terrain``) now,
        without moving the robot; returns the observation of the new scene."""
        terrain = tr.grid_terrain(heights, origin)
        state = self.rows.state
        state.terrains[0] = terrain
        state.kind[0], state.terrain_id[0] = terrain.kind, -1
        state.height[0], state.angle[0] = terrain.height, 0.0
        self.scenario.place_window(state, self.rows, 0, self.robot_pose()[0], force=True)
        mujoco.mj_forward(self.model, self.data)
        return self.observe()
