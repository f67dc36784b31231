"""Scene building: the compiled MuJoCo model of a task and the indices every step needs.

:func:`build_model` compiles a robot scene through ``MjSpec`` and adds what the envs read: a
tracking camera, a frame site with axis, velocimeter and gyro sensors, and a touch sensor on a
box site around each trunk part (the contact cost's force); a task adds its own bodies through
its ``edit_spec``. :func:`edit_physics` applies the physics variants of a scenario (floor
friction, trunk mass) to the spec before it compiles. :class:`SceneIndex` holds the addresses of
the compiled model (root joint, leg joints and servos, the ``home`` start state, the robot /
obstacle geom table). Both are shared by the single env and the batched rows
(:mod:`amos_gym.envs.core`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from amos_gym.robots import RobotSpec, asset_path

#: Name of the tracking camera that the scene adds when the model has none.
TRACK_CAMERA = "track"
#: The tail's actuators (WD06), driven after the legs with ``drive_tail``.
TAIL = ("tail_yaw", "tail_pitch")
#: The backbone actuator (WD06), driven after the legs (before the tail) with ``drive_backbone``.
BACKBONE = "BJ"

_GEOM_OTHER, _GEOM_FOOT, _GEOM_BODY, _GEOM_OBSTACLE = 0, 1, 2, 3


def quat_yaw(q: np.ndarray) -> np.ndarray:
    """Heading (rad) of w, x, y, z quaternions (..., 4): the yaw of their x-axis, (...)."""
    return yaw_of(q[..., 0], q[..., 1], q[..., 2], q[..., 3])


def yaw_of(w: Any, x: Any, y: Any, z: Any) -> Any:
    """Heading (rad) of the quaternion w, x, y, z (scalars or arrays):
    ``atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))``."""
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def resolve_xml(xml_file: str | Path) -> Path:
    """A model file as a path, or a file name in ``assets/``."""
    p = Path(xml_file).expanduser()
    if p.exists():
        return p.resolve()
    try:
        return Path(asset_path(str(xml_file)))
    except FileNotFoundError:
        raise OSError(
            f"model file {xml_file!r} not found (neither as a path nor in assets/)"
        ) from None


def find_root(spec: mujoco.MjSpec) -> Any:
    """The body that holds the free joint (the robot's trunk)."""
    for body in spec.bodies:
        for j in body.joints:
            if j.type == mujoco.mjtJoint.mjJNT_FREE:
                return body
    raise ValueError("the model has no free-joint body (the robot's root)")


def add_env_sensors(spec: mujoco.MjSpec, root: Any) -> None:
    """Sensors the envs read in their one gather (names ``env_*``; the robot files are unchanged).

    - a site ``env_frame`` at the root body's frame with ``framexaxis`` / ``frameyaxis`` /
      ``framezaxis`` (gravity in the trunk frame = -(their world z components)),
      ``velocimeter`` and ``gyro`` (trunk-frame linear and angular velocity);
    - on every robot body with box collision geoms (trunk, WD06's front part), a box site
      around them with a ``touch`` sensor ``env_touch_<body>``: the contact cost's force.
    """
    sensor = mujoco.mjtSensor
    site = root.add_site(name="env_frame", pos=[0, 0, 0], size=[0.005, 0.005, 0.005], group=5)
    obj = mujoco.mjtObj.mjOBJ_SITE
    for kind, name in (
        (sensor.mjSENS_FRAMEXAXIS, "env_xaxis"),
        (sensor.mjSENS_FRAMEYAXIS, "env_yaxis"),
        (sensor.mjSENS_FRAMEZAXIS, "env_zaxis"),
        (sensor.mjSENS_VELOCIMETER, "env_vel"),
        (sensor.mjSENS_GYRO, "env_gyro"),
    ):
        spec.add_sensor(name=name, type=kind, objtype=obj, objname=site.name)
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
        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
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
            name=f"env_touch_{body.name}",
            type=sensor.mjSENS_TOUCH,
            objtype=obj,
            objname=tsite.name,
        )


def foot_geoms(spec: mujoco.MjSpec, robot: RobotSpec) -> list[Any]:
    """The foot collision geoms ``<leg>_foot`` of the robot files, in leg order."""
    names = [f"{leg.name}_foot" for leg in robot.legs]
    out = [spec.geom(n) for n in names]
    missing = [n for n, g in zip(names, out, strict=True) if g is None]
    if missing:
        raise ValueError(f"the model has no foot geom(s) {', '.join(missing)}")
    return out


def floor_geoms(spec: mujoco.MjSpec) -> list[Any]:
    """The floor: plane and height-field geoms of the world body itself."""
    kinds = (mujoco.mjtGeom.mjGEOM_PLANE, mujoco.mjtGeom.mjGEOM_HFIELD)
    out = [g for g in spec.worldbody.geoms if g.type in kinds]
    if not out:
        raise ValueError("the model has no floor (a plane or height field of the world body)")
    return out


def trunk_segments(spec: mujoco.MjSpec, robot: RobotSpec) -> list[Any]:
    """The trunk segment bodies: the root and the bodies jointed to it other than through a leg
    or tail joint (WD06: ``trunk`` and ``front``, over the backbone joint BJ; WD08: ``trunk``).
    Legs (``<leg>_TC`` onwards) and the tail (``tail_*`` joints) are not trunk segments."""
    legs = set(robot.joint_names)

    def segment(body: Any) -> bool:
        names = [j.name for j in body.joints]
        return bool(names) and not any(n in legs or n.startswith("tail") for n in names)

    root = find_root(spec)
    out, stack = [], [root]
    while stack:
        body = stack.pop()
        out.append(body)
        stack.extend(reversed([b for b in body.bodies if segment(b)]))
    return out


def edit_physics(
    spec: mujoco.MjSpec,
    robot: RobotSpec,
    floor_friction: float | None = None,
    trunk_mass_scale: float = 1.0,
) -> None:
    """Apply a scenario's physics variants to the spec (in place); the defaults change nothing.

    - ``floor_friction``: the sliding (first) friction component of every foot geom and of the
      floor geom(s). The feet have ``priority="1"``, so their friction decides a foot-floor
      contact; both sides get the value, so a foot-floor contact has exactly that coefficient
      (the feet's contacts with obstacles too: the foot decides those as well).
    - ``trunk_mass_scale``: the mass and the inertia of every trunk segment
      (:func:`trunk_segments`) times the factor; the inertial frame stays.
    """
    if floor_friction is not None:
        mu = float(floor_friction)
        for g in (*foot_geoms(spec, robot), *floor_geoms(spec)):
            f = np.asarray(g.friction, dtype=np.float64).copy()
            f[0] = mu
            g.friction = f
    if trunk_mass_scale != 1.0:
        k = float(trunk_mass_scale)
        for body in trunk_segments(spec, robot):
            if not body.explicitinertial:
                raise ValueError(
                    f"trunk_mass_scale needs an explicit <inertial> on body {body.name!r}"
                )
            body.mass = body.mass * k
            body.inertia = np.asarray(body.inertia, dtype=np.float64) * k
            full = np.asarray(body.fullinertia, dtype=np.float64)
            if not np.isnan(full[0]):
                body.fullinertia = full * k


def build_model(
    xml_path: str | Path,
    edit_spec: Callable[[mujoco.MjSpec], None] | None = None,
    width: int = 640,
    height: int = 480,
) -> mujoco.MjModel:
    """Compile a scene with the env's camera and sensors and the task's bodies."""
    spec = mujoco.MjSpec.from_file(str(xml_path))
    root = find_root(spec)
    if not any(c.name == TRACK_CAMERA for c in spec.cameras):
        root.add_camera(
            name=TRACK_CAMERA,
            mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM,
            pos=[-0.6, -0.6, 0.45],
            xyaxes=[0.7071, -0.7071, 0.0, 0.38, 0.38, 0.843],
        )
    add_env_sensors(spec, root)
    if edit_spec is not None:
        edit_spec(spec)
    model = spec.compile()
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    return model


@dataclass(eq=False)
class SceneIndex:
    """Addresses of a compiled scene that the steps use (built once per model)."""

    robot: RobotSpec
    root_body: int
    qadr: int  # qpos address of the free joint (x, y, z, qw, qx, qy, qz)
    vadr: int
    jnt_qadr: np.ndarray  # leg joints, motor order
    jnt_dofadr: np.ndarray
    act_ids: np.ndarray  # driven actuators: leg servos in motor order (then the tail)
    home_qpos: np.ndarray
    home_ctrl: np.ndarray
    mass: float
    gravity: float
    pair_obstacle: np.ndarray  # flat (ngeom * ngeom) int8: 1 where robot geom x obstacle geom
    obstacle_first: int  # a contact can involve an obstacle only if a geom id reaches this
    rp_site: int  # site of the rear IR sensor

    @property
    def weight(self) -> float:
        return self.mass * self.gravity

    @classmethod
    def build(
        cls,
        model: mujoco.MjModel,
        robot: RobotSpec,
        drive_tail: bool = False,
        obstacle_geoms: Sequence[int] = (),
        drive_backbone: bool = False,
    ) -> SceneIndex:
        m = model
        free = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
        root_jnt = free[0]
        root_body = int(m.jnt_bodyid[root_jnt])
        act = robot.actuator_ids(m)
        extra = ((BACKBONE,) if drive_backbone else ()) + (TAIL if drive_tail else ())
        if extra:
            act = np.r_[act, [m.actuator(name).id for name in extra]].astype(np.intp)
        # Geom classes: feet (bodies of the touch sites), the rest of the robot, obstacles.
        feet = {int(m.site_bodyid[m.sensor(f"contact_{leg.name}").objid[0]]) for leg in robot.legs}
        robot_geom = m.body_rootid[m.geom_bodyid] == root_body
        geom_class = np.full(m.ngeom, _GEOM_OTHER, dtype=np.int8)
        geom_class[robot_geom] = _GEOM_BODY
        for g in np.flatnonzero(robot_geom):
            if int(m.geom_bodyid[g]) in feet:
                geom_class[g] = _GEOM_FOOT
        geom_class[list(obstacle_geoms)] = _GEOM_OBSTACLE
        rob = (geom_class == _GEOM_FOOT) | (geom_class == _GEOM_BODY)
        obst = geom_class == _GEOM_OBSTACLE
        pair = (rob[:, None] & obst[None, :]) | (obst[:, None] & rob[None, :])
        ob = np.flatnonzero(obst)
        tail = ob.size > 0 and bool(np.all(obst[ob.min() :]))
        first = int(ob.min()) if tail else (m.ngeom if ob.size == 0 else 0)
        # Start state: the "home" keyframe if there is one; servos hold its targets.
        has_home = m.nkey > 0 and "home" in [m.key(k).name for k in range(m.nkey)]
        home_qpos = m.key("home").qpos.copy() if has_home else m.qpos0.copy()
        if has_home:
            home_ctrl = m.key("home").ctrl.copy()
        else:
            home_ctrl = np.zeros(m.nu)
            for aid in range(m.nu):
                if m.actuator_trntype[aid] == mujoco.mjtTrn.mjTRN_JOINT:
                    home_ctrl[aid] = home_qpos[m.jnt_qposadr[int(m.actuator_trnid[aid, 0])]]
        return cls(
            robot=robot,
            root_body=root_body,
            qadr=int(m.jnt_qposadr[root_jnt]),
            vadr=int(m.jnt_dofadr[root_jnt]),
            jnt_qadr=robot.joint_qpos_adr(m),
            jnt_dofadr=robot.joint_dof_adr(m),
            act_ids=act,
            home_qpos=home_qpos,
            home_ctrl=home_ctrl,
            mass=float(m.body_subtreemass[root_body]),
            gravity=float(np.linalg.norm(m.opt.gravity)),
            pair_obstacle=pair.astype(np.int8).ravel(),
            obstacle_first=first,
            rp_site=int(m.sensor("IR_RP").objid[0]),
        )

    def obstacle_contacts(self, model: mujoco.MjModel, data: mujoco.MjData) -> int:
        """Number of active contacts between a robot geom and an obstacle geom."""
        if data.ncon == 0:
            return 0
        g = data.contact.geom
        if int(g.max()) < self.obstacle_first:
            return 0
        return int(np.count_nonzero(self.pair_obstacle[g[:, 0] * model.ngeom + g[:, 1]]))

    def set_yaw_xy(self, qpos: np.ndarray, x: float, y: float, yaw: float) -> None:
        """Place the root at (x, y) and turn it by ``yaw`` about the world z-axis (in place)."""
        a = self.qadr
        qpos[a] = x
        qpos[a + 1] = y
        qz = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
        out = np.zeros(4)
        mujoco.mju_mulQuat(out, qz, qpos[a + 3 : a + 7].copy())
        qpos[a + 3 : a + 7] = out
