"""The one step of every amos-gym env: R rows of one task on one compiled model.

A :class:`Scenario` is a task's own part (its bodies, start state, per-step script, reward,
options); :class:`Rows` runs R episodes of it side by side, each with its own ``MjData`` and its
own random generator. A single env is ``Rows`` with R = 1 (:class:`amos_gym.envs.base.AmosEnv`),
the vector env and the batched evaluator use larger R: the batch is a speed-up, never a second
implementation. :meth:`Rows.step` reads top to bottom:

1. actuation: check the action rows, map them onto servo targets, delay them by the latency;
2. the scenario's script (pursuer, flips) on the rows that have one;
3. physics: every row ``frame_skip`` x ``mj_step``, threads over rows (:mod:`.physics`);
4. kinematics of the trunk, sensing with noise (:mod:`.sensing`), the common reward terms;
5. the scenario's reward and termination; upside-down termination; divergence.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import mujoco
import numpy as np

from amos_gym.envs.actuation import Actuation, ServoDelay
from amos_gym.envs.physics import Physics
from amos_gym.envs.scene import SceneIndex, build_model, edit_physics, quat_yaw, resolve_xml
from amos_gym.envs.sensing import Sensing
from amos_gym.robots import RobotSpec, get_robot

Info = dict[str, np.ndarray]


class Scenario:
    """Options shared by every task, and the hooks a task overrides.

    Per-row state lives in arrays of length R allocated by :meth:`bind`; the hooks take the
    :class:`Rows` and the indices of the rows concerned.

    ``floor_friction`` and ``trunk_mass_scale`` are physics variants of the compiled model
    (:func:`amos_gym.envs.scene.edit_physics`; the defaults keep the model bit for bit). Every
    compile of the scene (:func:`shared_model`, ``AmosEnv``) edits the spec through
    :meth:`scene_edit`: the task's :meth:`edit_spec`, then the variants.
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
        self.xml_path = resolve_xml(xml_file if xml_file is not None else self.robot.scene_xml)
        self.frame_skip = int(frame_skip)
        self.ctrl_cost_weight = float(ctrl_cost_weight)
        self.contact_cost_weight = float(contact_cost_weight)
        self.reset_noise_scale = float(reset_noise_scale)
        self.sensor_noise = float(sensor_noise)
        self.servo_latency = int(servo_latency)
        self.drive_tail = bool(drive_tail)
        self.include = {
            "joint_angles": include_joint_angles,
            "foot_contacts": include_foot_contacts,
            "ir": include_ir,
            "ud": include_ud,
            "orientation": include_orientation,
            "velocities": include_velocities,
        }
        self.terminate_when_upside_down = bool(terminate_when_upside_down)
        self.max_qvel = float(max_qvel)
        self.floor_friction: float | None = floor_friction
        self.trunk_mass_scale: float = trunk_mass_scale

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
    def bind(self, rows: Rows) -> None:
        """Allocate the per-row state for ``rows.n`` rows."""

    def reset_row(
        self, rows: Rows, r: int, qpos: np.ndarray, qvel: np.ndarray, options: Mapping[str, Any]
    ) -> None:
        """Adjust row r's start state (in place) and its mocap bodies; before ``mj_forward``.
        Draw randomness from ``rows.rngs[r]`` only."""

    def obs_values(self, r: int) -> np.ndarray:
        """Row r's task-group values (constant within an episode), concatenated."""
        return np.zeros(0)

    def pre_step(self, rows: Rows, idx: np.ndarray) -> None:
        """Script applied before the physics of each control step (pursuer, flips)."""

    def reward(
        self, rows: Rows, idx: np.ndarray, k: Info, a: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """(task reward, terminated) of the rows' step; adds its terms to the info ``k``."""
        raise NotImplementedError

    def info(self, rows: Rows, idx: np.ndarray) -> Info:
        """Task info of the rows, added to reset and step info."""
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


_MODELS: dict[tuple, mujoco.MjModel] = {}


def shared_model(sc: Scenario, width: int = 640, height: int = 480) -> mujoco.MjModel:
    """The compiled scene of a scenario, compiled once per process: a task's bodies depend on its
    class only, the physics variants are in the key, and stepping never writes to the model."""
    key = (
        type(sc),
        str(sc.xml_path),
        sc.robot.name,
        sc.floor_friction,
        sc.trunk_mass_scale,
        width,
        height,
    )
    if key not in _MODELS:
        _MODELS[key] = build_model(sc.xml_path, sc.scene_edit, width, height)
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
    ) -> None:
        if int(n) < 1:
            raise ValueError(f"the number of rows must be >= 1, got {n}")
        self.scenario = sc = scenario
        self.n = int(n)
        self.robot = sc.robot
        if model is None:
            model = shared_model(sc, width, height)
        self.model = model
        self.datas = datas if datas is not None else [mujoco.MjData(model) for _ in range(self.n)]
        self.index = SceneIndex.build(model, sc.robot, sc.drive_tail, sc.obstacle_geoms(model))
        self.dt = float(model.opt.timestep) * sc.frame_skip
        self.sensing = Sensing(model, self.index, sc.include, sc.obs_groups(), sc.sensor_noise)
        self.actuation = Actuation(model, self.index, sc.drive_tail)
        self.delay = ServoDelay(self.n, sc.servo_latency, len(self.index.act_ids))
        self.physics = Physics(
            model, self.datas, self.index.qadr, self.index.act_ids, sc.frame_skip, threads
        )
        self.rngs: list[np.random.Generator] = [np.random.default_rng(0)] * self.n
        k = sum(size for size, _, _ in sc.obs_groups().values())
        self.task_values = np.zeros((self.n, k))
        self.v = np.zeros((self.n, self.sensing.n))  # every group of the last reading
        self.obs = np.zeros((self.n, len(self.sensing.obs_low)))
        self.xy = np.zeros((self.n, 2))
        self.yaw = np.zeros(self.n)
        self.ud_true = np.zeros(self.n)
        self.steps = np.zeros(self.n, dtype=np.int64)  # control steps since the row's reset
        self._max_qvel2 = sc.max_qvel**2
        sc.bind(self)

    def close(self) -> None:
        self.physics.close()

    @property
    def observation_structure(self) -> dict[str, slice]:
        return self.sensing.structure

    # -------------------------------------------------------------------------------- reset
    def reset(
        self,
        idx: np.ndarray,
        rngs: Sequence[np.random.Generator],
        options: Sequence[Mapping[str, Any] | None] | None = None,
    ) -> tuple[np.ndarray, Info]:
        """Start new episodes in rows ``idx`` with the generators ``rngs`` (one per row)."""
        idx = np.asarray(idx, dtype=np.intp)
        m, ix, sc = self.model, self.index, self.scenario
        s = sc.reset_noise_scale
        for i, r in enumerate(idx.tolist()):
            rng = rngs[i]
            self.rngs[r] = rng
            d = self.datas[r]
            mujoco.mj_resetData(m, d)
            qpos = ix.home_qpos.copy()
            qvel = np.zeros(m.nv)
            if s > 0:
                qpos[ix.jnt_qadr] += rng.uniform(-s, s, size=ix.jnt_qadr.size)
                qvel[ix.jnt_dofadr] += s * rng.standard_normal(ix.jnt_dofadr.size)
            sc.reset_row(self, r, qpos, qvel, (options[i] if options else None) or {})
            self.task_values[r] = sc.obs_values(r)
            d.qpos[:] = qpos
            d.qvel[:] = qvel
            mujoco.mj_forward(m, d)
            d.ctrl[:] = ix.home_ctrl
        self.delay.reset(idx, ix.home_ctrl[ix.act_ids])
        self.physics.capture(idx)
        root = self.physics.root[idx]
        self.xy[idx] = root[:, :2]
        self.yaw[idx] = quat_yaw(root[:, 3:7])
        self.steps[idx] = 0
        sd = self.physics.sensordata[idx]
        self.ud_true[idx] = self.sensing.ud_true(sd)
        self.v[idx] = self.sensing.read(
            sd, [self.rngs[r] for r in idx.tolist()], self.task_values[idx]
        )
        self.obs[idx] = self.sensing.observation(self.v[idx])
        info: Info = {
            "x_position": root[:, 0].copy(),
            "y_position": root[:, 1].copy(),
            "z_position": root[:, 2].copy(),
            "yaw": self.yaw[idx].copy(),
            "ud": self.ud_true[idx].copy(),
            "diverged": np.zeros(len(idx), dtype=bool),
            **sc.info(self, idx),
        }
        return self.obs[idx].copy(), info

    # --------------------------------------------------------------------------------- step
    def step(
        self, idx: np.ndarray, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Info]:
        """One control step of rows ``idx``: (obs, reward, terminated, truncated, info)."""
        idx = np.asarray(idx, dtype=np.intp)
        sel = slice(None) if len(idx) == self.n else idx  # every row: views, not gathers
        sc, ix, ph = self.scenario, self.index, self.physics
        a = self.actuation.check(actions)
        target = self.delay.push(idx, self.actuation.targets(a))
        x0, y0, yaw0 = self.xy[sel, 0].copy(), self.xy[sel, 1].copy(), self.yaw[sel].copy()
        sc.pre_step(self, idx)
        ph.step(idx, target)
        self.steps[sel] += 1

        root = ph.root[idx]
        diverged = ph.unstable[sel] | ~(ph.qvel2[sel] <= self._max_qvel2)
        x, y, z = root[:, 0], root[:, 1], root[:, 2]
        yaw = quat_yaw(root[:, 3:7])
        dt = self.dt
        dx, dy = x - x0, y - y0
        dyaw = (yaw - yaw0 + math.pi) % (2.0 * math.pi) - math.pi
        ym = yaw0 + 0.5 * dyaw
        c, s = np.cos(ym), np.sin(ym)
        sd = ph.sensordata[sel]
        ud = self.sensing.ud_true(sd)
        v = self.sensing.read(sd, [self.rngs[r] for r in idx.tolist()], self.task_values[sel])
        obs = self.sensing.observation(v)
        ctrl_cost = sc.ctrl_cost_weight * np.einsum("ij,ij->i", a, a)
        contact_cost = (
            sc.contact_cost_weight * sd[:, self.sensing.touch].sum(axis=1) / ix.weight
            if sc.contact_cost_weight
            else np.zeros(len(idx))
        )
        fv = ph.force[sel] * ph.velocity[sel]
        k: Info = {
            "x_position": x,
            "y_position": y,
            "z_position": z,
            "yaw": yaw,
            "ud": ud,
            "x_velocity": dx / dt,
            "y_velocity": dy / dt,
            "forward_velocity": (c * dx + s * dy) / dt,
            "lateral_velocity": (c * dy - s * dx) / dt,
            "yaw_rate": dyaw / dt,
            "step_distance": np.hypot(dx, dy),
            "power": np.abs(fv).sum(axis=1),
            "positive_power": np.maximum(fv, 0.0).sum(axis=1),
            "reward_ctrl": -ctrl_cost,
            "reward_contact": -contact_cost,
            "diverged": diverged,
        }
        any_diverged = bool(diverged.any())
        if any_diverged:  # a diverged row keeps its last pose
            ok = ~diverged
            self.xy[idx[ok]] = root[ok, :2]
            self.yaw[idx[ok]] = yaw[ok]
        else:
            self.xy[sel] = root[:, :2]
            self.yaw[sel] = yaw
        self.ud_true[sel] = ud
        self.v[sel] = v
        reward, terminated = sc.reward(self, idx, k, a)
        reward = reward - ctrl_cost - contact_cost
        if sc.terminate_when_upside_down:
            terminated = terminated | (ud > 0.75)
        k.update(sc.info(self, idx))
        if any_diverged:  # keep the last finite observation; reward 0; truncate
            obs = np.where(diverged[:, None], self.obs[idx], obs)
            reward = np.where(diverged, 0.0, reward)
            terminated = terminated & ~diverged
            for key in ("x_position", "y_position"):
                k[key] = np.where(diverged, np.nan, k[key])
        self.obs[sel] = obs
        return obs.copy(), reward, terminated, diverged.copy(), k
