"""Shared MuJoCo base of the AMOS-WD06 / AMOS-WD08 environments.

:class:`AmosEnv` follows Gymnasium's MuJoCo v5 environments (``MujocoEnv``): it owns the model,
the action mapping (motor-neuron outputs -> joint targets), the observation (joint angles, foot
contacts, IR, UD, orientation, velocities), servo latency, sensor noise, divergence handling and
rendering. The tasks (``walk``, ``obstacles``, ``escape``, ``reflex``) are small subclasses that add
bodies to the scene (:meth:`AmosEnv._edit_spec`), a start state (:meth:`AmosEnv._task_reset`),
a per-step script (:meth:`AmosEnv._task_pre_step`) and a reward (:meth:`AmosEnv._task_reward`).

Conventions (``docs/contract.md``): actions in the motor order ``TR1, CR1, FR1, TR2, ...`` with the
paper's signs (TC + forward, CTr + elevation, FTi + extension); IR readings and UD in [0, 1].
"""

from __future__ import annotations

import math
from collections import deque
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from gymnasium import utils
from gymnasium.envs.mujoco import MujocoEnv
from gymnasium.spaces import Box

from amos_gym.robots import asset_path, get_robot

#: Control period of the paper's controllers: 25 Hz.
CONTROL_HZ = 25
#: Name of the tracking camera that the env adds when the model has none.
TRACK_CAMERA = "track"

_GEOM_OTHER, _GEOM_FOOT, _GEOM_BODY, _GEOM_OBSTACLE = 0, 1, 2, 3


def _quat_yaw(q: list[float]) -> float:
    """Heading (rad) of a w, x, y, z quaternion: the yaw of its x-axis."""
    w, x, y, z = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _resolve_xml(xml_file: str | Path) -> Path:
    p = Path(xml_file).expanduser()
    if p.exists():
        return p.resolve()
    p = asset_path(str(xml_file))
    if not Path(p).exists():
        raise OSError(f"model file {xml_file!r} not found (neither as a path nor in assets/)")
    return Path(p)


class AmosEnv(MujocoEnv, utils.EzPickle):
    """Base class; see the task classes (``AmosWalkEnv`` first) for the full specification.

    Observation groups (each optional through an ``include_*`` flag), in this order:

    ==================  ==========  ==================================================
    group               size        content
    ==================  ==========  ==================================================
    ``joint_angles``    n_joints    joint angles normalised to [-1, 1] by the action
                                    mapping (-1 = angle at activation -1), clipped
    ``foot_contacts``   n_legs      touch force / (weight / half the legs), in [0, 1]
    ``ir``              7           IR readings FR, FL, R1, L1, R2, L2, RP in [0, 1]
    ``ud``              1           UD = (1 - z_world . z_trunk) / 2, 0 upright
    ``orientation``     3           gravity direction in the trunk frame (unit vector)
    ``velocities``      6           trunk linear (m/s) and angular (rad/s) velocity,
                                    trunk frame
    task groups         ...         e.g. ``command`` (walking)
    ==================  ==========  ==================================================

    Hot path: one fancy-index gather of ``sensordata``, one affine map, the IR reciprocal
    and one clip build every group (:meth:`_read_sensors`); no Python loop per sensor.
    """

    # render_fps is set per instance to 1 / dt (25 Hz at the default frame_skip).
    metadata = {  # noqa: RUF012 (Gymnasium's convention)
        "render_modes": ["human", "rgb_array", "depth_array", "rgbd_tuple"],
    }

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
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
        camera: str | int | None = None,
    ) -> None:
        utils.EzPickle.__init__(
            self,
            robot=robot,
            xml_file=xml_file,
            frame_skip=frame_skip,
            ctrl_cost_weight=ctrl_cost_weight,
            contact_cost_weight=contact_cost_weight,
            reset_noise_scale=reset_noise_scale,
            sensor_noise=sensor_noise,
            servo_latency=servo_latency,
            drive_tail=drive_tail,
            include_joint_angles=include_joint_angles,
            include_foot_contacts=include_foot_contacts,
            include_ir=include_ir,
            include_ud=include_ud,
            include_orientation=include_orientation,
            include_velocities=include_velocities,
            terminate_when_upside_down=terminate_when_upside_down,
            max_qvel=max_qvel,
            render_mode=render_mode,
            width=width,
            height=height,
            camera=camera,
        )
        if int(frame_skip) < 1:
            raise ValueError(f"frame_skip must be >= 1, got {frame_skip}")
        if int(servo_latency) < 0:
            raise ValueError(f"servo_latency must be >= 0 control steps, got {servo_latency}")
        if sensor_noise < 0:
            raise ValueError(f"sensor_noise must be >= 0, got {sensor_noise}")
        self.robot = get_robot(robot)
        self._ctrl_cost_weight = float(ctrl_cost_weight)
        self._contact_cost_weight = float(contact_cost_weight)
        self._reset_noise_scale = float(reset_noise_scale)
        self._sensor_noise = float(sensor_noise)
        self._servo_latency = int(servo_latency)
        self._drive_tail = bool(drive_tail)
        self._terminate_when_upside_down = bool(terminate_when_upside_down)
        self._max_qvel = float(max_qvel)
        self._include = {
            "joint_angles": include_joint_angles,
            "foot_contacts": include_foot_contacts,
            "ir": include_ir,
            "ud": include_ud,
            "orientation": include_orientation,
            "velocities": include_velocities,
        }
        if xml_file is None:
            xml_file = str(self.robot.scene_xml)
        path = _resolve_xml(xml_file)
        camera_name = camera if isinstance(camera, str) else None
        camera_id = camera if isinstance(camera, int) else None
        if camera is None:
            camera_name = TRACK_CAMERA
        MujocoEnv.__init__(
            self,
            str(path),
            int(frame_skip),
            observation_space=None,
            render_mode=render_mode,
            width=width,
            height=height,
            camera_id=camera_id,
            camera_name=camera_name,
            visual_options={int(mujoco.mjtVisFlag.mjVIS_RANGEFINDER): False},
        )
        self.metadata = {
            "render_modes": ["human", "rgb_array", "depth_array", "rgbd_tuple"],
            "render_fps": round(1.0 / self.dt),
        }
        self._setup_indices()
        self._setup_observation()
        self._action_shape = self.action_space.shape

    # ------------------------------------------------------------------ model
    def _edit_spec(self, spec: mujoco.MjSpec) -> None:
        """Add task bodies (mocap obstacles, a pursuer) to the scene before compiling."""

    def _initialize_simulation(self) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """Compile the scene through ``MjSpec``, adding the env's camera, site and sensors."""
        spec = mujoco.MjSpec.from_file(self.fullpath)
        root = self._find_root(spec)
        if not any(c.name == TRACK_CAMERA for c in spec.cameras):
            root.add_camera(
                name=TRACK_CAMERA,
                mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM,
                pos=[-0.6, -0.6, 0.45],
                xyaxes=[0.7071, -0.7071, 0.0, 0.38, 0.38, 0.843],
            )
        self._add_env_sensors(spec, root)
        self._edit_spec(spec)
        model = spec.compile()
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, self.width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, self.height)
        data = mujoco.MjData(model)
        return model, data

    @staticmethod
    def _find_root(spec: mujoco.MjSpec) -> Any:
        """The body that holds the free joint (the robot's trunk)."""
        for body in spec.bodies:
            for j in body.joints:
                if j.type == mujoco.mjtJoint.mjJNT_FREE:
                    return body
        raise ValueError("the model has no free-joint body (the robot's root)")

    @staticmethod
    def _add_env_sensors(spec: mujoco.MjSpec, root: Any) -> None:
        """Sensors the env reads in its one gather (names ``env_*``; the robot files are unchanged).

        - a site ``env_frame`` at the root body's frame with ``framexaxis``/``frameyaxis``/
          ``framezaxis`` (gravity in the trunk frame = -(their world z components)),
          ``velocimeter`` and ``gyro`` (trunk-frame linear and angular velocity);
        - on every robot body with box collision geoms (trunk, WD06's front part), a box site
          around them with a ``touch`` sensor ``env_touch_<body>``: the contact cost's force.
        """
        S = mujoco.mjtSensor
        site = root.add_site(name="env_frame", pos=[0, 0, 0], size=[0.005, 0.005, 0.005], group=5)
        obj = mujoco.mjtObj.mjOBJ_SITE
        for kind, name in (
            (S.mjSENS_FRAMEXAXIS, "env_xaxis"),
            (S.mjSENS_FRAMEYAXIS, "env_yaxis"),
            (S.mjSENS_FRAMEZAXIS, "env_zaxis"),
        ):
            spec.add_sensor(name=name, type=kind, objtype=obj, objname=site.name)
        spec.add_sensor(name="env_vel", type=S.mjSENS_VELOCIMETER, objtype=obj, objname=site.name)
        spec.add_sensor(name="env_gyro", type=S.mjSENS_GYRO, objtype=obj, objname=site.name)
        pad = 0.004
        stack = [root]
        while stack:
            body = stack.pop()
            stack.extend(body.bodies)
            boxes = [
                g
                for g in body.geoms
                if g.type == mujoco.mjtGeom.mjGEOM_BOX and (g.contype or g.conaffinity)
            ]
            if not boxes:
                continue
            lo = np.full(3, np.inf)
            hi = np.full(3, -np.inf)
            for g in boxes:
                rot = np.zeros(9)
                mujoco.mju_quat2Mat(rot, np.asarray(g.quat, dtype=np.float64))
                ext = np.abs(rot.reshape(3, 3)) @ np.asarray(g.size, dtype=np.float64)
                lo = np.minimum(lo, np.asarray(g.pos) - ext)
                hi = np.maximum(hi, np.asarray(g.pos) + ext)
            tsite = body.add_site(
                name=f"env_touch_{body.name}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                pos=list(0.5 * (lo + hi)),
                size=list(0.5 * (hi - lo) + pad),
                group=5,
                rgba=[0, 0, 0, 0],
            )
            spec.add_sensor(
                name=f"env_touch_{body.name}", type=S.mjSENS_TOUCH, objtype=obj, objname=tsite.name
            )

    def _set_action_space(self) -> Box:
        n = len(self.robot.joint_names) + (2 if self._drive_tail else 0)
        self.action_space = Box(low=-1.0, high=1.0, shape=(n,), dtype=np.float32)
        return self.action_space

    def _setup_indices(self) -> None:
        m, r = self.model, self.robot
        free = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
        self._root_jnt = free[0]
        self.root_body = int(m.jnt_bodyid[self._root_jnt])
        self.root_body_name = m.body(self.root_body).name
        self._qadr = int(m.jnt_qposadr[self._root_jnt])
        self._vadr = int(m.jnt_dofadr[self._root_jnt])
        self._dt = float(m.opt.timestep) * self.frame_skip
        self.action_names: tuple[str, ...] = tuple(r.motor_names) + (
            ("tail_yaw", "tail_pitch") if self._drive_tail else ()
        )
        self.joint_names: tuple[str, ...] = tuple(r.joint_names)
        self.leg_names: tuple[str, ...] = tuple(leg.name for leg in r.legs)
        n = len(r.joint_names)

        # Action mapping: use a fused multiply-add when activation_to_target is linear.
        self._act_low = np.asarray(r.act_low, dtype=np.float64).reshape(n)
        self._act_high = np.asarray(r.act_high, dtype=np.float64).reshape(n)
        probe = np.linspace(-1.0, 1.0, 5)[:, None] * np.ones((1, n))
        lin = self._act_low + (probe + 1.0) * 0.5 * (self._act_high - self._act_low)
        self._linear_map = bool(np.allclose(r.activation_to_target(probe), lin, atol=1e-12))
        self._map_mid = 0.5 * (self._act_high + self._act_low)
        self._map_half = 0.5 * (self._act_high - self._act_low)
        act_ids = [m.actuator(name).id for name in r.joint_names]
        if self._drive_tail:
            tail_lo, tail_hi = [], []
            for name in ("tail_yaw", "tail_pitch"):
                aid = m.actuator(name).id
                act_ids.append(aid)
                if m.actuator_ctrllimited[aid]:
                    lo, hi = m.actuator_ctrlrange[aid]
                else:
                    lo, hi = m.jnt_range[m.actuator_trnid[aid, 0]]
                tail_lo.append(lo)
                tail_hi.append(hi)
            self._tail_mid = 0.5 * (np.array(tail_hi) + np.array(tail_lo))
            self._tail_half = 0.5 * (np.array(tail_hi) - np.array(tail_lo))
        ids = np.array(act_ids, dtype=np.intp)
        contiguous = np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids)))
        self._act_index: slice | np.ndarray = (
            slice(int(ids[0]), int(ids[0]) + len(ids)) if contiguous else ids
        )
        self._act_ids = ids
        self._jnt_qadr = np.array([m.jnt_qposadr[m.joint(j).id] for j in r.joint_names], np.intp)
        self._jnt_dofadr = np.array([m.jnt_dofadr[m.joint(j).id] for j in r.joint_names], np.intp)

        # Geom classes: feet (bodies of the touch sites), the rest of the robot, obstacles.
        self.mass = float(m.body_subtreemass[self.root_body])
        self._g = float(np.linalg.norm(m.opt.gravity))
        self._weight = self.mass * self._g
        contact_sites = [
            int(m.sensor_objid[m.sensor(f"contact_{leg}").id]) for leg in self.leg_names
        ]
        foot_bodies = {int(m.site_bodyid[s]) for s in contact_sites}
        robot_geom = m.body_rootid[m.geom_bodyid] == self.root_body
        cls = np.full(m.ngeom, _GEOM_OTHER, dtype=np.int8)
        cls[robot_geom] = _GEOM_BODY
        for g in np.flatnonzero(robot_geom):
            if int(m.geom_bodyid[g]) in foot_bodies:
                cls[g] = _GEOM_FOOT
        for g in self._obstacle_geoms():
            cls[g] = _GEOM_OBSTACLE
        self._geom_class = cls
        robot = (cls == _GEOM_FOOT) | (cls == _GEOM_BODY)
        obst = cls == _GEOM_OBSTACLE
        pair = (robot[:, None] & obst[None, :]) | (obst[:, None] & robot[None, :])
        self._pair_obstacle = pair.astype(np.int8).ravel()  # flat (ngeom * ngeom) table
        self._ngeom_stride = np.array([m.ngeom, 1])
        # Fast pre-check: when the obstacle geoms are the last ids, a contact can involve one
        # only if its largest geom id reaches the first of them.
        ob = np.flatnonzero(obst)
        tail = ob.size > 0 and bool(np.all(obst[ob.min() :]))
        self._obstacle_first = int(ob.min()) if tail else (m.ngeom if ob.size == 0 else 0)

        # Start state: the "home" keyframe if there is one; servos hold its targets.
        has_home = m.nkey > 0 and "home" in [m.key(k).name for k in range(m.nkey)]
        self._home_qpos = m.key("home").qpos.copy() if has_home else m.qpos0.copy()
        if has_home:
            self._home_ctrl = m.key("home").ctrl.copy()
        else:
            self._home_ctrl = np.zeros(m.nu)
            for aid in range(m.nu):
                if m.actuator_trntype[aid] == mujoco.mjtTrn.mjTRN_JOINT:
                    j = int(m.actuator_trnid[aid, 0])
                    self._home_ctrl[aid] = self._home_qpos[m.jnt_qposadr[j]]
        self.init_qpos = self._home_qpos.copy()
        self._queue: deque[np.ndarray] = deque()
        self._max_qvel2 = self._max_qvel**2
        w = [
            int(mujoco.mjtWarning.mjWARN_BADQPOS),
            int(mujoco.mjtWarning.mjWARN_BADQVEL),
            int(mujoco.mjtWarning.mjWARN_BADQACC),
        ]
        self._warn_ids = tuple(w)
        self._rp_site = int(m.sensor_objid[m.sensor("IR_RP").id])
        self._last_obs: np.ndarray | None = None

    def _obstacle_geoms(self) -> list[int]:
        """Geom ids that count as obstacles (collisions), none in the base."""
        return []

    # ------------------------------------------------------------ observation
    def _task_obs_groups(self) -> dict[str, tuple[int, float, float]]:
        """Task observation groups: name -> (size, low, high)."""
        return {}

    def _task_obs_values(self) -> np.ndarray:
        """Current values of the task groups, concatenated (constant within an episode)."""
        return np.zeros(0)

    def _setup_observation(self) -> None:
        """Build the one-gather sensor pipeline and the observation space.

        Every step, ``v = sensordata[idx] * scale + offset`` turns the raw sensors into paper units
        (joint angles by the action mapping; contacts by the leg load; IR distance + d0 for the
        IR model's reciprocal; UD = 0.5 - 0.5 z; gravity = -axis z components), the IR entries get
        their nonlinearity, then ``v`` is clipped to the group bounds. Task groups (the command)
        have scale 0 and their value as offset. ``v`` holds every group; the observation is ``v``
        or its included part.
        """
        m, r = self.model, self.robot
        nl = len(self.leg_names)

        def adr(name: str) -> int:
            return int(m.sensor_adr[m.sensor(name).id])

        mq = self._max_qvel * 2.0
        inv_load = 1.0 / max(self._weight * 2.0 / nl, 1e-9)
        ir_fast = self._fast_ir_map()
        self._ir_fast = ir_fast
        d0 = ir_fast[1] if ir_fast is not None and ir_fast[0] == "inverse" else 0.0
        safe = self._joint_scale_safe()
        zx, zy, zz = adr("env_xaxis"), adr("env_yaxis"), adr("env_zaxis")
        vel, gyro = adr("env_vel"), adr("env_gyro")
        # name -> (sensor indices, scale, offset, low, high)
        groups: dict[str, tuple[list[int], Any, Any, float, float]] = {
            "joint_angles": (
                [adr(f"q_{j}") for j in r.joint_names],
                safe,
                -self._map_mid * safe,
                -1.0,
                1.0,
            ),
            "foot_contacts": (
                [adr(f"contact_{leg}") for leg in self.leg_names],
                inv_load,
                0.0,
                0.0,
                1.0,
            ),
            "ir": ([adr(f"IR_{x}") for x in r.ir_names], 1.0, d0, 0.0, 1.0),
            "ud": ([adr("trunk_zaxis") + 2], -0.5, 0.5, 0.0, 1.0),
            "orientation": ([zx + 2, zy + 2, zz + 2], -1.0, 0.0, -1.0, 1.0),
            "velocities": ([vel, vel + 1, vel + 2, gyro, gyro + 1, gyro + 2], 1.0, 0.0, -mq, mq),
        }
        for name, (size, lo, hi) in self._task_obs_groups().items():
            groups[name] = ([0] * size, 0.0, 0.0, lo, hi)
        idx, scale, offset, low, high = [], [], [], [], []
        self._slices: dict[str, slice] = {}
        for name, (ix, sc, of, lo, hi) in groups.items():
            k = len(ix)
            self._slices[name] = slice(len(idx), len(idx) + k)
            idx += ix
            scale.append(np.broadcast_to(np.asarray(sc, dtype=np.float64), (k,)))
            offset.append(np.broadcast_to(np.asarray(of, dtype=np.float64), (k,)))
            low.append(np.full(k, lo))
            high.append(np.full(k, hi))
        touch = [
            adr(m.sensor(i).name)
            for i in range(m.nsensor)
            if m.sensor(i).name.startswith("env_touch_")
        ]
        self._touch_idx = np.array(touch, dtype=np.intp)
        self._sens_idx = np.array(idx, dtype=np.intp)
        self._scale = np.concatenate(scale)
        self._offset = np.concatenate(offset)
        self._low = np.concatenate(low)
        self._high = np.concatenate(high)
        self._s_ir = self._slices["ir"]
        self._s_joint = self._slices["joint_angles"]
        self._ud_index = self._slices["ud"].start
        self._zaxis_z = adr("trunk_zaxis") + 2
        self._noise_idx = np.r_[np.arange(self._s_ir.start, self._s_ir.stop), self._ud_index]
        self._ir_raw_idx = self._sens_idx[self._s_ir]

        structure, sel, start = {}, [], 0
        for name, sl in self._slices.items():
            if name in self._include and not self._include[name]:
                continue
            structure[name] = slice(start, start + sl.stop - sl.start)
            start += sl.stop - sl.start
            sel.extend(range(sl.start, sl.stop))
        self.observation_structure: dict[str, slice] = structure
        self._obs_sel = np.array(sel, dtype=np.intp)
        self._obs_all = len(sel) == len(idx)
        self.observation_space = Box(
            low=self._low[self._obs_sel], high=self._high[self._obs_sel], dtype=np.float64
        )
        self._v = np.zeros(len(idx))

    def _joint_scale_safe(self) -> np.ndarray:
        return 1.0 / np.where(self._map_half == 0, 1.0, self._map_half)

    def _set_task_obs(self) -> None:
        """Write the task groups' values into the offsets (call when they change)."""
        vals = self._task_obs_values()
        k = 0
        for name in self._task_obs_groups():
            sl = self._slices[name]
            n = sl.stop - sl.start
            self._offset[sl] = vals[k : k + n]
            k += n

    def _fast_ir_map(self) -> tuple | None:
        """A closed form of ``robot.ir_reading`` checked against it, or None (call it)."""
        from amos_gym.robots import spec as rspec

        r = self.robot
        rng = float(r.ir_range)
        probe = np.concatenate([[-1.0, 0.0], np.linspace(0.0, 1.5 * rng, 301)])
        want = np.asarray(r.ir_reading(probe), dtype=np.float64)
        model = getattr(r, "ir_model", None)
        if model == "gp2d120" and hasattr(rspec, "IR_OFFSET") and hasattr(rspec, "IR_MIN_RANGE"):
            d0 = float(rspec.IR_OFFSET)
            v_far = 1.0 / (rng + d0)
            k = 1.0 / (1.0 / (float(rspec.IR_MIN_RANGE) + d0) - v_far)
            # d = -1 (no hit) and d >= range both give a value <= 0, clipped to 0.
            got = np.clip((1.0 / (probe + d0) - v_far) * k, 0.0, 1.0)
            if np.allclose(got, want, rtol=0.0, atol=1e-12):
                return ("inverse", d0, v_far, k)
        elif model == "linear":
            got = np.where(probe >= 0, np.clip(1.0 - probe / rng, 0.0, 1.0), 0.0)
            if np.allclose(got, want, rtol=0.0, atol=1e-12):
                return ("linear", rng)
        return None

    def _read_sensors(self) -> np.ndarray:
        """All groups in paper units from one gather of ``sensordata`` (no loops per sensor)."""
        sd = self.data.sensordata
        v = sd[self._sens_idx]
        v *= self._scale
        v += self._offset
        f = self._ir_fast
        ir = v[self._s_ir]
        if f is None:
            ir[:] = self.robot.ir_reading(sd[self._ir_raw_idx])
        elif f[0] == "inverse":
            np.reciprocal(ir, out=ir)
            ir -= f[2]
            ir *= f[3]
        else:
            raw = sd[self._ir_raw_idx]
            ir[:] = np.where(raw >= 0.0, 1.0 - raw / f[1], 0.0)
        z = float(sd[self._zaxis_z])
        self.ud_true = 0.5 * (1.0 - (1.0 if z > 1.0 else (-1.0 if z < -1.0 else z)))
        if self._sensor_noise > 0.0:
            v[self._noise_idx] += self.np_random.normal(
                0.0, self._sensor_noise, size=self._noise_idx.size
            )
        np.maximum(v, self._low, out=v)
        np.minimum(v, self._high, out=v)
        self._v = v
        return v if self._obs_all else v[self._obs_sel]

    @property
    def ir(self) -> np.ndarray:
        """The 7 IR readings in [0, 1] of the last step (FR, FL, R1, L1, R2, L2, RP)."""
        return self._v[self._s_ir]

    @property
    def ud(self) -> float:
        """UD of the last step as observed (with sensor noise)."""
        return float(self._v[self._ud_index])

    @property
    def joint_norm(self) -> np.ndarray:
        """Joint angles normalised by the action mapping, clipped to [-1, 1]."""
        return self._v[self._s_joint]

    # ----------------------------------------------------------------- action
    def _check_action(self, action: Any) -> tuple[np.ndarray, float]:
        """The action as float64 and its squared norm; ValueError on a bad shape or value."""
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self._action_shape:
            raise ValueError(
                f"action has shape {a.shape}, expected {self._action_shape} "
                f"(one motor output per joint: {', '.join(self.action_names)})"
            )
        sq = float(a @ a)
        if not math.isfinite(sq) and not np.isfinite(a).all():
            bad = "NaN" if np.isnan(a).any() else "inf"
            where = [self.action_names[i] for i in np.flatnonzero(~np.isfinite(a))]
            raise ValueError(f"action contains {bad} at {', '.join(where)}")
        return a, sq

    def activation_to_target(self, action: np.ndarray) -> np.ndarray:
        """Actuator targets (rad) of the driven joints from motor outputs (clipped to [-1, 1])."""
        a = np.minimum(np.maximum(action, -1.0), 1.0)
        nj = len(self.joint_names)
        if self._linear_map:
            legs = a[:nj] if a.shape[0] == nj else a[:nj].copy()
            legs *= self._map_half
            legs += self._map_mid
        else:
            legs = np.asarray(self.robot.activation_to_target(a[:nj]), dtype=np.float64)
        if self._drive_tail:
            return np.concatenate([legs, self._tail_mid + a[nj:] * self._tail_half])
        return legs

    # -------------------------------------------------------------- episode
    def _task_reset(self, qpos: np.ndarray, qvel: np.ndarray) -> None:
        """Adjust the start state (in place) and set mocap poses; before ``mj_forward``."""

    def _task_pre_step(self) -> None:
        """Script applied before the physics of each control step (pursuer, flips)."""

    def _task_reward(self, a: np.ndarray, info: dict[str, Any]) -> tuple[float, bool]:
        """(task reward, terminated) of a step; adds its reward terms to ``info``.

        ``info`` already holds the step's kinematics (``forward_velocity``, ``yaw_rate``, ...).
        """
        raise NotImplementedError

    def _task_info(self) -> dict[str, Any]:
        """Task info added to reset and step info."""
        return {}

    def _set_yaw_xy(self, qpos: np.ndarray, x: float, y: float, yaw: float) -> None:
        """Place the root at (x, y) and turn it by ``yaw`` about the world z-axis."""
        a = self._qadr
        qpos[a] = x
        qpos[a + 1] = y
        qz = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
        out = np.zeros(4)
        mujoco.mju_mulQuat(out, qz, qpos[a + 3 : a + 7].copy())
        qpos[a + 3 : a + 7] = out

    def reset_model(self) -> np.ndarray:
        m, s = self.model, self._reset_noise_scale
        self._action_shape = self.action_space.shape
        qpos = self._home_qpos.copy()
        qvel = np.zeros(m.nv)
        if s > 0:
            qpos[self._jnt_qadr] += self.np_random.uniform(-s, s, size=self._jnt_qadr.size)
            qvel[self._jnt_dofadr] += s * self.np_random.standard_normal(self._jnt_dofadr.size)
        self._task_reset(qpos, qvel)
        self._set_task_obs()
        self.set_state(qpos, qvel)
        self.data.ctrl[:] = self._home_ctrl
        held = self._home_ctrl[self._act_ids].copy()
        self._queue = deque(held.copy() for _ in range(self._servo_latency))
        q = self.data.qpos[self._qadr : self._qadr + 7].tolist()
        self._yaw = _quat_yaw(q[3:7])
        self._xy = (q[0], q[1])
        obs = self._read_sensors()
        self._last_obs = obs
        return obs

    def _get_obs(self) -> np.ndarray:
        """The observation of the current state (recomputes the sensors)."""
        return self._read_sensors()

    def observe(self) -> np.ndarray:
        """The observation of the current state, e.g. after moving mocap bodies and mj_forward.

        With ``sensor_noise`` each call draws new noise from the env's RNG.
        """
        return self._read_sensors()

    def robot_pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the trunk (m, m, rad) from the free joint."""
        q = self.data.qpos[self._qadr : self._qadr + 7].tolist()
        return q[0], q[1], _quat_yaw(q[3:7])

    def _get_reset_info(self) -> dict[str, Any]:
        q = self.data.qpos
        return {
            "x_position": float(q[self._qadr]),
            "y_position": float(q[self._qadr + 1]),
            "z_position": float(q[self._qadr + 2]),
            "yaw": self._yaw,
            "ud": self.ud_true,
            "diverged": False,
            **self._task_info(),
        }

    def _diverged(self) -> bool:
        """Whether the last step diverged.

        MuJoCo meets a NaN, inf or huge (> 1e10) qpos, qvel or qacc with an automatic
        ``mj_resetData`` and an instability warning (``mjWARN_BADQPOS/QVEL/QACC``); those
        counters are cleared once reported. A Euclidean norm of qvel above ``max_qvel`` (or NaN)
        counts too.
        """
        d = self.data
        n = d.warning.number
        i, j, k = self._warn_ids
        if n[i] or n[j] or n[k]:
            for w in self._warn_ids:
                d.warning[w].number = 0
            return True
        qv = d.qvel
        return not float(qv @ qv) <= self._max_qvel2

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a, a_sq = self._check_action(action)
        target = self.activation_to_target(a)
        if self._servo_latency:
            self._queue.append(target)
            target = self._queue.popleft()
        d = self.data
        x0, y0 = self._xy
        yaw0 = self._yaw
        self._task_pre_step()
        d.ctrl[self._act_index] = target
        mujoco.mj_step(self.model, d, nstep=self.frame_skip)

        if self._diverged():
            obs = self._last_obs.copy() if self._last_obs is not None else self._zero_obs()
            info = {"diverged": True, "x_position": math.nan, "y_position": math.nan}
            return obs, 0.0, False, True, info

        qa = self._qadr
        x, y, z, qw, qx, qy, qz = d.qpos[qa : qa + 7].tolist()
        yaw = math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
        self._yaw = yaw
        self._xy = (x, y)
        dt = self._dt
        dx, dy = x - x0, y - y0
        dyaw = (yaw - yaw0 + math.pi) % (2.0 * math.pi) - math.pi
        ym = yaw0 + 0.5 * dyaw
        c, s = math.cos(ym), math.sin(ym)
        step_distance = math.hypot(dx, dy)
        obs = self._read_sensors()
        self._last_obs = obs
        ctrl_cost = self._ctrl_cost_weight * a_sq
        if self._contact_cost_weight:
            force = sum(d.sensordata[self._touch_idx].tolist())
            contact_cost = self._contact_cost_weight * force / self._weight
        else:
            contact_cost = 0.0
        power = sum(map(abs, (d.actuator_force * d.actuator_velocity).tolist()))
        info = {
            "x_position": x,
            "y_position": y,
            "z_position": z,
            "yaw": yaw,
            "ud": self.ud_true,
            "x_velocity": dx / dt,
            "y_velocity": dy / dt,
            "forward_velocity": (c * dx + s * dy) / dt,
            "lateral_velocity": (c * dy - s * dx) / dt,
            "yaw_rate": dyaw / dt,
            "step_distance": step_distance,
            "power": power,
            "cost_of_transport": power / (self._weight * max(step_distance / dt, 1e-3)),
            "reward_ctrl": -ctrl_cost,
            "reward_contact": -contact_cost,
            "diverged": False,
        }
        reward, terminated = self._task_reward(a, info)
        reward -= ctrl_cost + contact_cost
        if self._terminate_when_upside_down and self.ud_true > 0.75:
            terminated = True
        info.update(self._task_info())
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, False, info

    def _zero_obs(self) -> np.ndarray:
        return np.clip(
            np.zeros(self.observation_space.shape),
            self.observation_space.low,
            self.observation_space.high,
        )

    def _robot_contacts(self) -> int:
        """Number of active contacts between a robot geom and an obstacle geom."""
        d = self.data
        if d.ncon == 0:
            return 0
        g = d.contact.geom
        if int(g.max()) < self._obstacle_first:
            return 0
        return int(np.count_nonzero(self._pair_obstacle[g @ self._ngeom_stride]))
