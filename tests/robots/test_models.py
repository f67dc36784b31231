"""The MuJoCo models of AMOS-WD06 and AMOS-WD08 against the paper (Sect. 2) and the contract.

Fast (the whole file runs in well under a minute): only kinematics and a few seconds of
simulated time per robot.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from amos_gym.contract import IR_NAMES
from amos_gym.robots import asset_path, get_robot, ud_signal

ROBOTS = ("wd06", "wd08")
SETTLE_S = 1.0
STAND_S = 10.0


# ----------------------------------------------------------------------------- helpers
def load(name: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    spec = get_robot(name)
    model = mujoco.MjModel.from_xml_path(str(asset_path(spec.scene_xml)))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    return model, data


def load_with_obstacles(name: str):
    """The scene plus two mocap obstacles: a ball (single-sensor probe) and a wide wall."""
    spec = get_robot(name)
    s = mujoco.MjSpec.from_file(str(asset_path(spec.scene_xml)))
    ball = s.worldbody.add_body(name="probe", mocap=True, pos=[10, 0, 0])
    ball.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.03, 0, 0], contype=0, conaffinity=0)
    wall = s.worldbody.add_body(name="wall", mocap=True, pos=[-10, 0, 0])
    wall.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.01, 0.5, 0.3], contype=0, conaffinity=0)
    model = s.compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    return model, data


def robot_bodies(model: mujoco.MjModel, exclude_prefix: str | None = None) -> set[int]:
    root = model.body("trunk").id
    out = set()
    for b in range(model.nbody):
        a = b
        while a not in (0, root):
            a = model.body_parentid[a]
        if a == root and not (exclude_prefix and model.body(b).name.startswith(exclude_prefix)):
            out.add(b)
    return out


def geom_extent(model: mujoco.MjModel, data: mujoco.MjData, g: int):
    """Exact world AABB of a sphere, capsule or box geom."""
    pos, R, size = data.geom_xpos[g], data.geom_xmat[g].reshape(3, 3), model.geom_size[g]
    t = model.geom_type[g]
    if t == mujoco.mjtGeom.mjGEOM_SPHERE:
        return pos - size[0], pos + size[0]
    if t == mujoco.mjtGeom.mjGEOM_CAPSULE:
        ends = np.array([pos + R[:, 2] * size[1], pos - R[:, 2] * size[1]])
        return ends.min(0) - size[0], ends.max(0) + size[0]
    if t == mujoco.mjtGeom.mjGEOM_BOX:
        signs = np.array(list(np.ndindex(2, 2, 2))) * 2 - 1
        corners = pos + (signs * size) @ R.T
        return corners.min(0), corners.max(0)
    raise AssertionError(f"unexpected geom type {t} of geom {model.geom(g).name!r}")


def robot_aabb(model, data, name):
    bodies = robot_bodies(model, exclude_prefix="tail" if name == "wd06" else None)
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for g in range(model.ngeom):
        if model.geom_bodyid[g] in bodies:
            a, b = geom_extent(model, data, g)
            lo, hi = np.minimum(lo, a), np.maximum(hi, b)
    return lo, hi


def foot_pos(model, data, leg):
    return data.site_xpos[model.site(f"{leg}_foot").id].copy()


def sensor(model, data, name):
    s = model.sensor(name)
    return data.sensordata[s.adr[0] : s.adr[0] + s.dim[0]].copy()


def ir_values(model, data, spec):
    return {n: float(spec.ir_reading(sensor(model, data, f"IR_{n}")[0])) for n in spec.ir_names}


# ----------------------------------------------------------------------------- robot API
def test_get_robot_names():
    assert get_robot("wd06").title == "AMOS-WD06"
    assert get_robot("AMOS-WD08").name == "wd08"
    assert get_robot("WD06") is get_robot("amos_wd06")
    with pytest.raises(ValueError, match="wd06"):
        get_robot("wd10")


def test_asset_path_missing():
    with pytest.raises(FileNotFoundError, match="no_such_file"):
        asset_path("no_such_file.xml")


@pytest.mark.parametrize("name", ROBOTS)
def test_spec_layout(name):
    spec = get_robot(name)
    n = 6 if name == "wd06" else 8
    assert spec.n_legs == n and spec.n_joints == 3 * n
    sides = [leg.side for leg in spec.legs]
    assert sides == ["R"] * (n // 2) + ["L"] * (n // 2)
    assert spec.joint_names[:3] == ("R1_TC", "R1_CTr", "R1_FTi")
    assert spec.motor_names[:3] == ("TR1", "CR1", "FR1")
    assert spec.motor_names[3 * (n // 2)] == "TL1"
    groups = {leg.name: leg.group for leg in spec.legs}
    assert groups["R1"] == groups["L2"] == groups["R3"] == 1
    assert groups["L1"] == groups["R2"] == groups["L3"] == -1
    assert {leg.name: leg.mirror for leg in spec.legs}["L1"] == 1
    assert spec.ir_names == IR_NAMES


@pytest.mark.parametrize("name", ROBOTS)
def test_activation_mapping_inside_limits(name):
    spec = get_robot(name)
    model, _ = load(name)
    limits = spec.joint_limits(model)
    assert np.allclose(spec.activation_to_target(-np.ones(spec.n_joints)), spec.act_low)
    assert np.allclose(spec.activation_to_target(np.ones(spec.n_joints)), spec.act_high)
    assert np.all(spec.act_low >= limits[:, 0]) and np.all(spec.act_high <= limits[:, 1])
    # signs per paper: +1 is forward (TC), elevation (CTr), extension (FTi)
    assert np.all(spec.act_high > spec.act_low)
    # reflex posture (paper note 7): front TC forward, other TC backward, CTr/FTi maximal
    reflex = np.tile([-1.0, 1.0, 1.0], spec.n_legs)
    for i, leg in enumerate(spec.legs):
        if leg.index == 1:
            reflex[3 * i] = 1.0
    q = spec.activation_to_target(reflex)
    assert np.all(q >= limits[:, 0]) and np.all(q <= limits[:, 1])
    # round trip and clipping
    m = np.linspace(-1, 1, spec.n_joints)
    assert np.allclose(spec.target_to_activation(spec.activation_to_target(m)), m)
    assert np.allclose(spec.activation_to_target(3 * np.ones(spec.n_joints)), spec.act_high)
    with pytest.raises(ValueError):
        spec.activation_to_target(np.zeros(spec.n_joints + 1))


def test_ir_reading_curve():
    spec = get_robot("wd06")
    d = np.array([-1.0, 0.0, 0.02, 0.04, 0.08, 0.15, 0.25, 0.299, 0.30, 0.5, 12.0])
    r = spec.ir_reading(d)
    assert r[0] == 0.0 and np.all(r[-3:] == 0.0)  # no hit / beyond range: exactly 0
    assert np.all(r[1:4] == 1.0)  # nearer than 4 cm saturates
    assert np.all(np.diff(r[3:8]) < 0) and np.all((r >= 0) & (r <= 1))
    lin = spec.ir_reading(d, model="linear")
    assert lin[5] == pytest.approx(0.5) and lin[0] == 0.0
    with pytest.raises(ValueError):
        spec.ir_reading(d, model="sonar")


def test_ud_signal():
    assert ud_signal(1.0) == 0.0 and ud_signal(-1.0) == 1.0
    assert np.allclose(ud_signal(np.array([1.0, 0.0, -1.0])), [0, 0.5, 1])


# ----------------------------------------------------------------------------- model structure
@pytest.mark.parametrize("name", ROBOTS)
def test_mass(name):
    spec = get_robot(name)
    model, _ = load(name)
    mass = model.body_subtreemass[model.body("trunk").id]
    assert mass == pytest.approx(spec.mass, rel=0.10)


@pytest.mark.parametrize("name", ROBOTS)
def test_bounding_box(name):
    """Width x length x height of the standing robot (home keyframe, WD06 without its tail),
    from the exact AABBs of all its geoms; the floor is at z = 0."""
    spec = get_robot(name)
    model, data = load(name)
    lo, hi = robot_aabb(model, data, name)
    width, length, height = hi[1] - lo[1], hi[0] - lo[0], hi[2]
    w0, l0, h0 = spec.size
    assert width == pytest.approx(w0, rel=0.10)
    assert length == pytest.approx(l0, rel=0.10)
    assert height == pytest.approx(h0, rel=0.10)
    assert lo[2] > -0.002  # nothing below the floor


@pytest.mark.parametrize("name", ROBOTS)
def test_joint_and_actuator_order(name):
    spec = get_robot(name)
    model, _ = load(name)
    joints = [model.joint(i).name for i in range(model.njnt)]
    hinges = [j for j in joints if j in spec.joint_names]
    assert sorted(hinges) == sorted(spec.joint_names)
    extra = [j for j in joints if j not in spec.joint_names and j != "root"]
    if name == "wd08":
        assert tuple(joints[1:]) == spec.joint_names  # qpos order is the motor order
        assert extra == []
    else:
        # WD06's tree (front part on BJ carries R1, L1) forces BJ and the tibia springs between
        # the leg joints; each leg is still TC, CTr, FTi. Use spec.joint_qpos_adr.
        assert set(extra) == {"BJ", "tail_yaw", "tail_pitch"} | {
            f"{leg.name}_spring" for leg in spec.legs
        }
        for leg in spec.legs:
            adr = [model.joint(j).qposadr[0] for j in leg.joint_names]
            assert adr == sorted(adr) and adr[2] - adr[0] == 2
    # actuators: the leg servos first, in motor order, named like their joints
    acts = tuple(model.actuator(i).name for i in range(model.nu))
    assert acts[: spec.n_joints] == spec.joint_names
    assert np.array_equal(spec.actuator_ids(model), np.arange(spec.n_joints))
    assert set(acts[spec.n_joints :]) == set(spec.extra_joints)
    for i in range(spec.n_joints):
        assert model.joint(model.actuator_trnid[i, 0]).name == acts[i]
    # jointpos sensors in motor order
    names = [model.sensor(i).name for i in range(model.nsensor)]
    qs = [n for n in names if n.startswith("q_")]
    assert tuple(qs) == spec.jointpos_sensor_names


@pytest.mark.parametrize("name", ROBOTS)
def test_home_keyframe(name):
    spec = get_robot(name)
    model, _ = load(name)
    key = model.key("home")
    qadr = spec.joint_qpos_adr(model)
    assert np.allclose(key.ctrl[: spec.n_joints], key.qpos[qadr])
    assert np.allclose(key.ctrl[: spec.n_joints], spec.home_targets)
    for j in spec.extra_joints:
        assert key.ctrl[model.actuator(j).id] == pytest.approx(key.qpos[model.joint(j).qposadr[0]])


@pytest.mark.parametrize("name", ROBOTS)
def test_joint_signs(name):
    """+TC swings the foot forward (+x) on both sides, +CTr raises it, +FTi moves it outward."""
    spec = get_robot(name)
    model, data = load(name)
    q0 = data.qpos.copy()
    for leg in spec.legs:
        p0 = foot_pos(model, data, leg.name)
        moved = {}
        for kind in ("TC", "CTr", "FTi"):
            data.qpos[:] = q0
            data.qpos[model.joint(f"{leg.name}_{kind}").qposadr[0]] += 0.2
            mujoco.mj_kinematics(model, data)
            moved[kind] = foot_pos(model, data, leg.name) - p0
        assert moved["TC"][0] > 0.005, leg.name
        assert moved["CTr"][2] > 0.005, leg.name
        outward = -1.0 if leg.side == "R" else 1.0
        assert moved["FTi"][1] * outward > 0.005, leg.name
        data.qpos[:] = q0
        mujoco.mj_kinematics(model, data)


# ----------------------------------------------------------------------------- simulation
@pytest.mark.parametrize("name", ROBOTS)
def test_stands_in_home(name):
    """Ctrl held at home for 10 s: steady height (5 mm after a 1 s settle), no interpenetration,
    every foot loaded, upright."""
    spec = get_robot(name)
    model, data = load(name)
    bodies = robot_bodies(model)
    floor = model.geom("floor").id
    n = int(STAND_S / model.opt.timestep)
    k0 = int(SETTLE_S / model.opt.timestep)
    z = np.empty(n)
    worst = 0.0
    for k in range(n):
        mujoco.mj_step(model, data)
        z[k] = data.qpos[2]
        for c in data.contact[: data.ncon]:
            g1, g2 = c.geom
            ours = model.geom_bodyid[g1] in bodies or model.geom_bodyid[g2] in bodies
            if ours and (floor in (g1, g2) or model.geom_bodyid[g1] in bodies):
                worst = min(worst, c.dist)
    assert np.all(np.isfinite(data.qpos))
    assert z[k0:].max() - z[k0:].min() < 0.005
    assert abs(z[-1] - model.key("home").qpos[2]) < 0.01
    assert worst > -0.002
    contacts = np.array([sensor(model, data, n_)[0] for n_ in spec.contact_sensor_names])
    assert np.all(contacts > 0.5), contacts
    total = contacts.sum()
    weight = model.body_subtreemass[model.body("trunk").id] * 9.81
    assert total == pytest.approx(weight, rel=0.1)
    assert ud_signal(sensor(model, data, "trunk_zaxis")[2]) < 0.01


@pytest.mark.parametrize("name", ROBOTS)
def test_foot_contact_lifted(name):
    """A lifted foot reads ~0 while the others keep reading > 0."""
    spec = get_robot(name)
    model, data = load(name)
    home = model.key("home").ctrl.copy()
    for leg in spec.legs:
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
        data.ctrl[:] = home
        i = spec.joint_names.index(f"{leg.name}_CTr")
        data.ctrl[i] = spec.act_high[i]  # full elevation
        for _ in range(int(1.0 / model.opt.timestep)):
            mujoco.mj_step(model, data)
        readings = {lg.name: sensor(model, data, f"contact_{lg.name}")[0] for lg in spec.legs}
        assert readings[leg.name] < 1e-6, readings
        others = [v for k, v in readings.items() if k != leg.name]
        assert sum(v > 0.5 for v in others) >= spec.n_legs - 2, readings


@pytest.mark.parametrize("name", ROBOTS)
def test_ir_sensors(name):
    """Each IR reads 0 with nothing in range and rises as an obstacle nears its ray; a wall ahead
    is seen by both front sensors and both front-leg sensors together (NP4's inputs)."""
    spec = get_robot(name)
    model, data = load_with_obstacles(name)
    assert all(v == 0.0 for v in ir_values(model, data, spec).values())
    probe = model.body("probe").mocapid[0]
    wall = model.body("wall").mocapid[0]
    for ir in spec.ir_names:
        site = model.site(f"IR_{ir}").id
        p, ray = data.site_xpos[site].copy(), data.site_xmat[site].reshape(3, 3)[:, 2].copy()
        readings = []
        for dist in (0.25, 0.15, 0.06):
            data.mocap_pos[probe] = p + ray * (dist + 0.03)
            mujoco.mj_forward(model, data)
            raw = sensor(model, data, f"IR_{ir}")[0]
            assert raw == pytest.approx(dist, abs=2e-3), (ir, dist, raw)
            readings.append(ir_values(model, data, spec)[ir])
        assert 0 < readings[0] < readings[1] < readings[2] <= 1, (ir, readings)
        data.mocap_pos[probe] = [10, 0, 0]
    # a wall 4 cm ahead of the nose (NP4 switches on near a side mean of 0.49)
    lo, hi = robot_aabb(model, data, name)
    data.mocap_pos[wall] = [hi[0] + 0.04 + 0.01, 0, 0.1]
    mujoco.mj_forward(model, data)
    v = ir_values(model, data, spec)
    assert min(v["FR"], v["FL"], v["R1"], v["L1"]) > 0.1, v
    assert (v["FL"] + v["L1"]) / 2 > 0.49 and (v["FR"] + v["R1"]) / 2 > 0.49, v  # NP4 on
    assert v["R2"] == v["L2"] == v["RP"] == 0.0, v
    # a wall beside the right middle leg, one behind the tail end of the trunk
    data.mocap_pos[wall] = [0, lo[1] - 0.05 - 0.01, 0.1]
    data.mocap_quat[wall] = [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]
    mujoco.mj_forward(model, data)
    v = ir_values(model, data, spec)
    assert v["R2"] > 0.1 and v["L2"] == 0.0 and v["FL"] == 0.0, v
    data.mocap_quat[wall] = [1, 0, 0, 0]
    rear = data.site_xpos[model.site("IR_RP").id][0]
    data.mocap_pos[wall] = [rear - 0.08 - 0.01, 0, 0.1]
    mujoco.mj_forward(model, data)
    v = ir_values(model, data, spec)
    assert v["RP"] > 0.1 and v["FR"] == v["FL"] == 0.0, v


@pytest.mark.parametrize("name", ROBOTS)
def test_upside_down(name):
    model, data = load(name)
    assert ud_signal(sensor(model, data, "trunk_zaxis")[2]) < 0.01
    data.qpos[2] = 0.3
    data.qpos[3:7] = [0, 1, 0, 0]  # 180 deg about x
    mujoco.mj_forward(model, data)
    assert ud_signal(sensor(model, data, "trunk_zaxis")[2]) > 0.99
