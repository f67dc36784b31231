"""The one step of every amos-gym env: R rows of one task on one compiled model.

A :class:`Scenario` is a task: its options (set once in ``__init__`` and never written after),
its bodies, and the hooks that reset, script, measure, reward and report its rows. What changes
during episodes lives apart, in the :class:`TaskState` that :meth:`Scenario.init_state` makes for
a :class:`Rows` (``rows.state``) and that the hooks take, so one scenario can serve any number of
``Rows``. :class:`Rows` runs R episodes side by side, each with its own ``MjData`` and its own
random generator. A single env is ``Rows`` with R = 1 (:class:`amos_gym.envs.base.AmosEnv`), the
vector env and the batched evaluator use larger R: the batch is a speed-up, never a second
implementation. :meth:`Rows.step` reads top to bottom:

1. actuation: check the action rows, map them onto servo targets, delay them by the latency;
2. the scenario's script (``pre_step``: pursuer, flips) on the rows' state;
3. physics: every row ``frame_skip`` x ``mj_step``: R = 1 (or ``datas=`` given) on the rows'
   live ``MjData``, else on a persistent ``mujoco.batch.Batch`` over native threads
   (:mod:`.physics`; the same bits either way). A task's hooks reach a row's MjData fields
   through ``rows.physics.field(row, name)`` and its whole ``MjData`` through
   ``rows.physics.open(row)`` / ``commit(row)``;
4. kinematics of the trunk and sensing with noise (:mod:`.sensing`): the step's info (pose,
   velocities, power, true UD, foot contacts);
5. the scenario measures the step (``measure``: advances its state, adds its measurements);
6. the reward: the scenario's named terms (``reward``), then the common ``reward_ctrl`` and
   ``reward_contact``; the reward is the task's sum of its terms plus these two, in that order;
7. termination (``terminated``: upside down unless the task turns it off), the task's info;
8. divergence: a diverged row keeps its last pose and observation, gets reward 0, is truncated
   and reports x, y as NaN.

Every value of a step is in what it returns (obs, reward, terminated, truncated, info); the
reset info adds the episode's constants (robot, dt, mass, gravity, action and leg names), so a
recorder of episodes (:mod:`amos_gym.rollout.recorder`) needs nothing else.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from functools import cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

import mujoco
import numpy as np

from amos_gym.envs.actuation import Actuation, ServoDelay
from amos_gym.envs.arguments import task_defaults
from amos_gym.envs.physics import Physics
from amos_gym.envs.randomize import Randomization, RowRandomizer
from amos_gym.envs.scene import (
    BACKBONE,
    SceneIndex,
    build_model,
    edit_physics,
    quat_yaw,
    resolve_xml,
    yaw_of,
)
from amos_gym.envs.sensing import Sensing
from amos_gym.robots import RobotSpec, get_robot

Info = dict[str, np.ndarray]

#: True UD above which the trunk counts as upside down (``terminate_when_upside_down``).
UPSIDE_DOWN = 0.75

#: The step's scalar info, a row per key of one table (adjacent: x, y, yaw, the pose; forward,
#: lateral velocity and yaw rate, :attr:`Rows.heading_rates`).
_COLUMNS = (
    "x_position",
    "y_position",
    "yaw",
    "z_position",
    "x_velocity",
    "y_velocity",
    "forward_velocity",
    "lateral_velocity",
    "yaw_rate",
    "ud",
    "step_distance",
    "power",
    "positive_power",
)
_X, _Y, _YAW, _Z, _VX, _VY, _FWD, _LAT, _WZ, _UD, _DIST, _POWER, _POSITIVE = range(len(_COLUMNS))


class TaskState:
    """The per-row state of a task on the R rows of one :class:`Rows` (``rows.state``). The base
    task has none; each task's state is a dataclass of arrays of length R (and the addresses of
    the compiled model that its hooks use)."""


class Scenario:
    """Options shared by every task, and the hooks a task overrides.

    The attributes are the task's options, set in ``__init__`` and never written after; the
    per-row state is the :class:`TaskState` of :meth:`init_state`, which every per-row hook takes
    with the :class:`Rows` and the indices of the rows concerned.

    ``floor_friction`` and ``trunk_mass_scale`` are physics variants of the compiled model
    (:func:`amos_gym.envs.scene.edit_physics`; the defaults keep the model bit for bit). Every
    compile of the scene (:func:`shared_model`, ``AmosEnv``) edits the spec through
    :meth:`scene_edit`: the task's :meth:`edit_spec`, then the variants.

    ``drive_tail`` and ``drive_backbone`` add actions after the legs' (:mod:`.actuation`): the
    backbone joint BJ (WD06 only; else ``ValueError``), then the tail; off, BJ and the tail are
    held at their start angles.

    ``ctr_reach`` = (below, above), degrees >= 0: the CTr map of activation -> target reaches
    that far beyond the walking range (-1 -> ``act_low - below``, +1 -> ``act_high + above``,
    linear), the range that AMOS II's motor mapping gives its leg reflexes
    (:mod:`.actuation`); (0, 0), the default, is the walking range, bit for bit.

    ``randomize`` (:mod:`.randomize`): the quantities each row draws at every reset, applied to
    the row's model values; it never compiles (None or ``{}``: the nominal model, untouched).
    """

    def __init__(
        self,
        robot: str = "wd06",
        xml_file: str | None = None,
        frame_skip: int = 8,
        ctrl_cost_weight: float = 0.005,
        contact_cost_weight: float = 0.05,
        reset_noise_scale: float = 0.01,
        sensor_noise: float = 0.0,
        servo_latency: int = 0,
        drive_tail: bool = False,
        drive_backbone: bool = False,
        ctr_reach: tuple[float, float] = (0.0, 0.0),
        include_joint_angles: bool = True,
        include_foot_contacts: bool = True,
        include_ir: bool = True,
        include_ud: bool = True,
        include_orientation: bool = True,
        include_velocities: bool = True,
        terminate_when_upside_down: bool = True,
        max_qvel: float = 1000.0,
        floor_friction: float | None = None,
        trunk_mass_scale: float = 1.0,
        randomize: Randomization | str | Mapping[str, Any] | None = None,
    ) -> None:
        if int(frame_skip) < 1:
            raise ValueError(f"frame_skip must be >= 1, got {frame_skip}")
        if int(servo_latency) < 0:
            raise ValueError(f"servo_latency must be >= 0 control steps, got {servo_latency}")
        if not sensor_noise >= 0:
            raise ValueError(f"sensor_noise must be >= 0, got {sensor_noise}")
        if floor_friction is not None:
            floor_friction = _positive("floor_friction", floor_friction, " (or None)")
        trunk_mass_scale = _positive("trunk_mass_scale", trunk_mass_scale)
        self.robot: RobotSpec = get_robot(robot)
        self.xml_path = scene_path(self.robot, xml_file)
        self.frame_skip = int(frame_skip)
        self.ctrl_cost_weight = float(ctrl_cost_weight)
        self.contact_cost_weight = float(contact_cost_weight)
        self.reset_noise_scale = float(reset_noise_scale)
        self.sensor_noise = float(sensor_noise)
        self.servo_latency = int(servo_latency)
        self.drive_tail = bool(drive_tail)
        if drive_backbone and BACKBONE not in self.robot.extra_joints:
            raise ValueError(
                f"drive_backbone=True needs the backbone joint {BACKBONE}; robot "
                f"{self.robot.name!r} has none"
            )
        self.drive_backbone = bool(drive_backbone)
        self.ctr_reach: tuple[float, float] = _reach(ctr_reach)
        self.include: Mapping[str, bool] = MappingProxyType(
            {
                "joint_angles": include_joint_angles,
                "foot_contacts": include_foot_contacts,
                "ir": include_ir,
                "ud": include_ud,
                "orientation": include_orientation,
                "velocities": include_velocities,
            }
        )
        self.terminate_when_upside_down = bool(terminate_when_upside_down)
        self.max_qvel = float(max_qvel)
        self.floor_friction: float | None = floor_friction
        self.trunk_mass_scale: float = trunk_mass_scale
        self.randomize = Randomization.parse(randomize)

    # -- the scene ----------------------------------------------------------------------------
    def scene_edit(self, spec: mujoco.MjSpec) -> None:
        """The whole edit of the spec before compiling: the task's bodies, then the physics
        variants."""
        self.edit_spec(spec)
        edit_physics(spec, self.robot, self.floor_friction, self.trunk_mass_scale)

    def edit_spec(self, spec: mujoco.MjSpec) -> None:
        """Add task bodies (mocap obstacles, a pursuer) before compiling."""

    def obstacle_geoms(self, model: mujoco.MjModel) -> list[int]:
        """Geom ids that count as obstacles (collisions)."""
        return []

    def obs_groups(self) -> dict[str, tuple[int, float, float]]:
        """Task observation groups: name -> (size, low, high)."""
        return {}

    # -- per-row hooks ------------------------------------------------------------------------
    def init_state(self, rows: Rows) -> TaskState:
        """The per-row state of the task on ``rows`` (``rows.n`` rows of ``rows.model``)."""
        return TaskState()

    def reset_row(
        self,
        state: TaskState,
        rows: Rows,
        row: int,
        qpos: np.ndarray,
        qvel: np.ndarray,
        options: Mapping[str, Any],
    ) -> None:
        """Restart ``row``'s state, adjust its start state (in place) and its mocap bodies;
        before ``mj_forward``. Draw randomness from ``rows.rngs[row]`` only."""

    def obs_values(self, state: TaskState, row: int) -> np.ndarray:
        """The row's task-group values (constant within an episode), concatenated."""
        return np.zeros(0)

    def pre_step(self, state: TaskState, rows: Rows, idx: np.ndarray) -> None:
        """Script applied before the physics of each control step (pursuer, flips)."""

    def measure(self, state: TaskState, rows: Rows, idx: np.ndarray, info: Info) -> Info:
        """Advance the rows' state by the step whose info is ``info`` (the kinematics and
        sensing of step 4); return the task's measurements of the step, added to its info."""
        return {}

    def reward(
        self, state: TaskState, rows: Rows, idx: np.ndarray, info: Info, action: np.ndarray
    ) -> tuple[np.ndarray, Info]:
        """(the task's reward, its named terms ``{"reward_<name>": ...}``) of the rows' step; the
        reward is the sum of the terms in their order. Reads the state, never writes it."""
        raise NotImplementedError

    def terminated(self, state: TaskState, rows: Rows, idx: np.ndarray, info: Info) -> np.ndarray:
        """Bool (len(idx),): the rows whose episode terminates after the step. Upside down (the
        true UD above :data:`UPSIDE_DOWN`) if ``terminate_when_upside_down``."""
        if self.terminate_when_upside_down:
            return info["ud"] > UPSIDE_DOWN
        return np.zeros(len(idx), dtype=bool)

    def info(self, state: TaskState, idx: np.ndarray) -> Info:
        """The task's info of the rows (from their state), added to reset and step info."""
        return {}


def _positive(name: str, value: Any, alternative: str = "") -> float:
    """``value`` as a float that is finite and > 0, else ``ValueError`` naming ``name``."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        x = math.nan
    if not (math.isfinite(x) and x > 0):
        raise ValueError(f"{name} must be a finite number > 0{alternative}, got {value!r}")
    return x


def _reach(value: Any) -> tuple[float, float]:
    """``ctr_reach`` as (below, above) finite degrees >= 0, else ``ValueError``."""
    try:
        below, above = (float(v) for v in value)
    except (TypeError, ValueError):
        below = above = math.nan
    if not (math.isfinite(below) and math.isfinite(above) and below >= 0 and above >= 0):
        raise ValueError(
            f"ctr_reach must be (below, above), two finite degrees >= 0, got {value!r}"
        )
    return below, above


def scene_path(robot: RobotSpec, xml_file: str | Path | None) -> Path:
    """The scene file of a task: ``xml_file`` (a path or a file in ``assets/``), else the
    robot's scene."""
    return resolve_xml(xml_file if xml_file is not None else robot.scene_xml)


@cache
def _timestep(xml_path: Path) -> float:
    return float(mujoco.MjSpec.from_file(str(xml_path)).option.timestep)


def control_dt(scenario_class: type[Scenario], kwargs: Mapping[str, Any]) -> float:
    """The control period (s) of ``scenario_class(**kwargs)`` without building it or compiling
    its scene: ``frame_skip`` (the argument, else the class's default) times the timestep of the
    scene file (parsed, not compiled; a task's bodies and variants never change it)."""
    options = {**task_defaults(scenario_class), **kwargs}
    xml_path = scene_path(get_robot(options["robot"]), options.get("xml_file"))
    return _timestep(xml_path) * int(options["frame_skip"])


_MODELS: dict[tuple, mujoco.MjModel] = {}


def shared_model(scenario: Scenario, width: int = 640, height: int = 480) -> mujoco.MjModel:
    """The compiled scene of a scenario, compiled once per process: a task's bodies depend on its
    class only, the physics variants are in the key, and stepping never writes to the model."""
    key = (
        type(scenario),
        str(scenario.xml_path),
        scenario.robot.name,
        scenario.floor_friction,
        scenario.trunk_mass_scale,
        width,
        height,
    )
    if key not in _MODELS:
        _MODELS[key] = build_model(scenario.xml_path, scenario.scene_edit, width, height)
    return _MODELS[key]


class Rows:
    """R episodes of one scenario on one compiled model (see the module docstring)."""

    def __init__(
        self,
        scenario: Scenario,
        n: int = 1,
        threads: int = 1,
        model: mujoco.MjModel | None = None,
        datas: list[mujoco.MjData] | None = None,
        width: int = 640,
        height: int = 480,
        own_model: bool = False,
    ) -> None:
        """``own_model``: ``model`` belongs to these rows alone (the single env's), so domain
        randomization writes into it instead of into a copy per row."""
        if int(n) < 1:
            raise ValueError(f"the number of rows must be >= 1, got {n}")
        self.scenario = scenario
        self.n = int(n)
        self.robot = robot = scenario.robot
        if model is None:
            model = shared_model(scenario, width, height)
        self.model = model
        if datas is not None and len(datas) != self.n:
            raise ValueError(f"got {len(datas)} MjData for {self.n} rows")
        self.index = index = SceneIndex.build(
            model,
            robot,
            scenario.drive_tail,
            scenario.obstacle_geoms(model),
            drive_backbone=scenario.drive_backbone,
        )
        self.dt = float(model.opt.timestep) * scenario.frame_skip
        self.sensing = Sensing(
            model, index, scenario.include, scenario.obs_groups(), scenario.sensor_noise
        )
        self.actuation = Actuation(
            model, index, scenario.drive_tail, scenario.drive_backbone, scenario.ctr_reach
        )
        self.delay = ServoDelay(
            self.n, scenario.servo_latency, len(index.act_ids), scenario.randomize.max_latency()
        )
        args = (index.qadr, index.act_ids, scenario.frame_skip, threads)
        if datas is None and self.n > 1:  # the batch backend; else every row a live MjData
            self.physics = Physics.batched(model, self.n, *args)
        else:
            if datas is None:
                datas = [mujoco.MjData(model)]
            self.physics = Physics(model, datas, *args)
        self.physics.max_qvel2 = scenario.max_qvel**2  # a larger squared qvel norm diverges
        self.rngs: list[np.random.Generator] = [np.random.default_rng(0)] * self.n
        task_width = sum(size for size, _, _ in scenario.obs_groups().values())
        self.task_values = np.zeros((self.n, task_width))  # the task groups' values per row
        self.readings = np.zeros((self.n, self.sensing.n))  # every group of the last reading
        self.obs = np.zeros((self.n, len(self.sensing.obs_low)))
        self.pose = np.zeros((self.n, 3))  # x, y, yaw of the trunk after the last step
        self.xy = self.pose[:, :2]
        self.yaw = self.pose[:, 2]
        self.ud_true = np.zeros(self.n)
        self.steps = np.zeros(self.n, dtype=np.int64)  # control steps since the row's reset
        #: (len(idx), 3) forward velocity, lateral velocity (m/s) and yaw rate (rad/s) of the
        #: rows of the last step (its info's ``forward_velocity``, ``lateral_velocity``,
        #: ``yaw_rate``), for the task's hooks
        self.heading_rates = np.zeros((0, 3))
        self.sigma = np.full(self.n, scenario.sensor_noise)  # each row's sensor noise std
        self.mass = np.full(self.n, index.mass)  # each row's robot mass (kg)
        self.weight = np.full(self.n, index.weight)  # and weight (N)
        self._constants: Info = {  # the episode constants of the reset info, per row
            "robot": np.full(self.n, robot.name),
            "dt": np.full(self.n, self.dt),
            "mass": self.mass,
            "gravity": np.full(self.n, index.gravity),
            "action_names": np.tile(np.array(self.actuation.names), (self.n, 1)),
            "leg_names": np.tile(np.array([leg.name for leg in robot.legs]), (self.n, 1)),
        }
        self.state = scenario.init_state(self)
        self.randomizer = (
            RowRandomizer(scenario.randomize, self, own_model) if scenario.randomize else None
        )

    def close(self) -> None:
        self.physics.close()

    @property
    def datas(self) -> list[mujoco.MjData]:
        """Every row's ``MjData``: the live ones with the live-data backend (one row, or
        ``datas=`` given), else copies (see :mod:`.physics`; write through
        ``physics.field`` / ``physics.open``)."""
        physics = self.physics
        if physics.datas is not None:
            return physics.datas
        return [physics.snapshot(row) for row in range(self.n)]

    @property
    def observation_structure(self) -> dict[str, slice]:
        return self.sensing.structure

    def set_mass(self, row: int, mass: float) -> None:
        """The row's robot mass (kg) after a randomized mass: its reset info ``mass``, weight."""
        self.mass[row] = mass
        self.weight[row] = mass * self.index.gravity

    def sensing_rows(self, sel: Any) -> dict[str, np.ndarray]:
        """The per-row arguments of ``Sensing.read`` for rows ``sel`` (none without
        ``randomize``)."""
        if self.randomizer is None:
            return {}
        return {"sigma": self.sigma[sel], "contact_scale": self.index.weight / self.weight[sel]}

    # -------------------------------------------------------------------------------- reset
    def reset(
        self,
        idx: np.ndarray,
        rngs: Sequence[np.random.Generator],
        options: Sequence[Mapping[str, Any] | None] | None = None,
    ) -> tuple[np.ndarray, Info]:
        """Start new episodes in rows ``idx`` with the generators ``rngs`` (one per row)."""
        idx = np.asarray(idx, dtype=np.intp)
        model, index, scenario, state = self.model, self.index, self.scenario, self.state
        noise, physics = scenario.reset_noise_scale, self.physics
        drawn = {} if self.randomizer is None else self.randomizer.reset(idx, rngs)
        physics.reset_rows(idx)
        for i, row in enumerate(idx.tolist()):
            rng = rngs[i]
            self.rngs[row] = rng
            qpos = index.home_qpos.copy()
            qvel = np.zeros(model.nv)
            if noise > 0:
                qpos[index.jnt_qadr] += rng.uniform(-noise, noise, size=index.jnt_qadr.size)
                qvel[index.jnt_dofadr] += noise * rng.standard_normal(index.jnt_dofadr.size)
            row_options = (options[i] if options else None) or {}
            scenario.reset_row(state, self, row, qpos, qvel, row_options)
            self.task_values[row] = scenario.obs_values(state, row)
            physics.set_state(row, qpos, qvel)
        physics.forward(idx)
        physics.set_ctrl(idx, index.home_ctrl)
        self.delay.reset(idx, index.home_ctrl[index.act_ids])
        self.physics.capture(idx)
        root = self.physics.root[idx]
        self.xy[idx] = root[:, :2]
        self.yaw[idx] = quat_yaw(root[:, 3:7])
        self.steps[idx] = 0
        per_row = self.sensing_rows(idx)
        readings = self.sensing.read_clean(
            self.physics.sensordata[idx], self.task_values[idx], per_row.get("contact_scale")
        )
        self.ud_true[idx] = readings[:, self.sensing.ud_column]
        rngs = [self.rngs[row] for row in idx.tolist()]
        self.sensing.add_noise(readings, rngs, per_row.get("sigma"))
        self.readings[idx] = readings
        self.obs[idx] = self.sensing.observation(readings)
        info: Info = {
            "x_position": root[:, 0].copy(),
            "y_position": root[:, 1].copy(),
            "z_position": root[:, 2].copy(),
            "yaw": self.yaw[idx].copy(),
            "ud": self.ud_true[idx].copy(),
            "diverged": np.zeros(len(idx), dtype=bool),
            **{key: value[idx] for key, value in self._constants.items()},
            **scenario.info(state, idx),
            **{f"dr_{key}": value for key, value in drawn.items()},
        }
        return self.obs[idx].copy(), info

    # --------------------------------------------------------------------------------- step
    def step(
        self, idx: np.ndarray, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Info]:
        """One control step of rows ``idx``: (obs, reward, terminated, truncated, info).

        Every value is computed once per step for all the rows (whole-array operations), and
        the kinematics on the columns of the rows (:func:`columns`): a step of one row (the
        single env) runs the same lines on floats, about ten times cheaper than one-element
        arrays and with the same bits (``benchmarks/bench_env.py`` measures the rest)."""
        idx = np.asarray(idx, dtype=np.intp)
        r = len(idx)
        sel = slice(None) if r == self.n else idx  # every row: views, not gathers
        scenario, state, physics, sensing = self.scenario, self.state, self.physics, self.sensing
        # 1-3. actuation, the task's script, physics
        action = self.actuation.check(actions)
        target = self.delay.push(idx, self.actuation.targets(action))
        x0, y0, yaw0 = columns(self.pose[sel])  # before the step (used before the pose
        # is written below: with every row they are views of it)
        scenario.pre_step(state, self, idx)
        physics.step(idx, target)
        if r == self.n:
            self.steps += 1
        else:
            self.steps[idx] += 1

        # 4. kinematics and sensing
        x, y, z, qw, qx, qy, qz = columns(physics.root[sel])
        yaw = yaw_of(qw, qx, qy, qz)
        dt = self.dt
        dx, dy = x - x0, y - y0
        dyaw = (yaw - yaw0 + math.pi) % (2.0 * math.pi) - math.pi
        ym = yaw0 + 0.5 * dyaw  # the heading at mid-step
        c, s = np.cos(ym), np.sin(ym)
        fv = first_row(physics.force[sel]) * first_row(physics.velocity[sel])
        sensordata = physics.sensordata[sel]
        per_row = self.sensing_rows(sel)  # domain randomization's sensing values, if any
        readings = sensing.read_clean(
            sensordata, self.task_values[sel], per_row.get("contact_scale")
        )
        # the step's scalar info, a row per key, in one call (floats or (r,) columns)
        t = np.array(
            [
                x,
                y,
                yaw,
                z,
                dx / dt,
                dy / dt,
                (c * dx + s * dy) / dt,
                (c * dy - s * dx) / dt,
                dyaw / dt,
                first_row(readings)[..., sensing.ud_column],  # the true UD, before the noise
                np.hypot(dx, dy),
                np.add.reduce(np.abs(fv), axis=-1),  # ndarray.sum without its wrapper
                np.add.reduce(np.maximum(fv, 0.0), axis=-1),
            ]
        ).reshape(len(_COLUMNS), r)
        sigma = per_row.get("sigma")
        if sigma is not None or sensing.sigma > 0.0:
            sensing.add_noise(readings, [self.rngs[row] for row in idx.tolist()], sigma)
        diverged = physics.unstable[sel].copy()  # MuJoCo's warnings, an error, max_qvel
        any_diverged = np.count_nonzero(diverged) > 0
        info: Info = dict(zip(_COLUMNS, t, strict=True))
        info["foot_contacts"] = sensing.foot_contacts(readings)
        if any_diverged:  # a diverged row keeps its last pose
            ok = ~diverged
            self.pose[idx[ok]] = t[_X : _YAW + 1, ok].T
        else:
            self.pose[sel] = t[_X : _YAW + 1].T
        self.ud_true[sel] = t[_UD]
        self.readings[sel] = readings
        self.heading_rates = t[_FWD : _WZ + 1].T

        # 5-7. the task's measurements, the reward terms, termination, the task's info
        info.update(scenario.measure(state, self, idx, info))
        reward, terms = scenario.reward(state, self, idx, info, action)
        info.update(terms)
        ctrl = np.einsum("ij,ij->i", action, action) * -scenario.ctrl_cost_weight
        w = scenario.contact_cost_weight
        if w:
            weight = self.weight[sel]
            contact = np.add.reduce(sensordata.take(sensing.touch, axis=1), axis=1) * w / -weight
        else:
            contact = np.zeros(r)
        info["reward_ctrl"] = ctrl
        info["reward_contact"] = contact
        reward = reward + ctrl + contact
        terminated = scenario.terminated(state, self, idx, info)
        info["diverged"] = diverged
        info.update(scenario.info(state, idx))

        # 8. divergence: keep the last finite observation; reward 0; truncate
        obs = sensing.observation(readings)
        if any_diverged:
            obs = np.where(diverged[:, None], self.obs[idx], obs)
            reward = np.where(diverged, 0.0, reward)
            terminated = terminated & ~diverged
            for key in ("x_position", "y_position"):
                info[key] = np.where(diverged, np.nan, info[key])
        self.obs[sel] = obs
        return obs.copy(), reward, terminated, diverged.copy(), info


def columns(a: np.ndarray) -> Any:
    """The columns of rows ``a`` (r, k): k floats if r = 1, else k (r,) views.

    Arithmetic on floats is the same IEEE arithmetic as NumPy's on arrays, and NumPy's
    functions (``np.cos``, ``np.arctan2``, ...) run the same loops on a float as on an array:
    the same bits, at a tenth of the cost of one-element arrays. So the kinematics of
    :meth:`Rows.step` is written once, on columns, and the single env's one row pays for
    float operations (``tests/envs/test_vector.py`` checks every task's rows against the
    single env bit for bit)."""
    return a[0].tolist() if a.shape[0] == 1 else a.T


def first_row(a: np.ndarray) -> np.ndarray:
    """Rows ``a`` (r, ...) as row 0 if r = 1: the reductions of :meth:`Rows.step` over its
    last axis then give scalars that :func:`columns`' floats stack with (the same loops, the
    same bits)."""
    return a[0] if a.shape[0] == 1 else a
