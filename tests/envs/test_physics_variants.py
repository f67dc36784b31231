"""Physics variants of every env: ``floor_friction`` and ``trunk_mass_scale``."""

from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.control import LocomotionPolicy
from amos_gym.envs import env_ids
from amos_gym.envs.core import Rows, shared_model
from amos_gym.envs.obstacles import ObstaclesScenario
from amos_gym.envs.scene import build_model
from amos_gym.envs.walk import WalkScenario
from amos_gym.rollout import run_episode

ROBOTS = ("wd06", "wd08")
#: The trunk segments of each robot file: the bodies that are not legs, tail or sensors.
TRUNK = {"wd06": ("trunk", "front"), "wd08": ("trunk",)}
#: Total robot mass (kg) of the robot files.
MASS = {"wd06": 4.2, "wd08": 2.7}
#: Arrays of the compiled model that the variants may touch.
FIELDS = ("geom_friction", "geom_priority", "body_mass", "body_inertia", "body_subtreemass")


def _make(robot: str, **kw) -> gym.Env:
    return gym.make(f"Amos{robot.upper()}-v0", **kw)


def _model(robot: str, **kw) -> mujoco.MjModel:
    env = _make(robot, **kw)
    m = env.unwrapped.model
    env.close()
    return m


def _feet(m: mujoco.MjModel, robot: str) -> np.ndarray:
    legs = [leg.name for leg in WalkScenario(robot=robot).robot.legs]
    return np.array([m.geom(f"{leg}_foot").id for leg in legs])


def _walk(robot: str, steps: int = 150, **kw):
    env = _make(robot, **kw)
    tr = run_episode(env, LocomotionPolicy(robot, pattern="forward"), 0, steps=steps)
    return env, tr


# ---------------------------------------------------------------------------------- defaults
@pytest.mark.parametrize("robot", ROBOTS)
def test_defaults_keep_the_model_bit_for_bit(robot: str) -> None:
    raw = build_model(WalkScenario(robot=robot).xml_path)  # no scenario edit at all
    default = _model(robot)
    explicit = _model(robot, floor_friction=None, trunk_mass_scale=1.0)
    cached = shared_model(WalkScenario(robot=robot, floor_friction=None, trunk_mass_scale=1.0))
    for m in (default, explicit, cached):
        for f in FIELDS:
            np.testing.assert_array_equal(getattr(m, f), getattr(raw, f), err_msg=f)
    assert shared_model(WalkScenario(robot=robot)) is cached
    assert math.isclose(float(raw.body_subtreemass[1]), MASS[robot], rel_tol=1e-12)


# ---------------------------------------------------------------------------- floor friction
@pytest.mark.parametrize("robot", ROBOTS)
def test_floor_friction_sets_the_feet_and_the_floor(robot: str) -> None:
    base = _model(robot)
    m = _model(robot, floor_friction=0.6)
    feet, floor = _feet(m, robot), m.geom("floor").id
    assert base.geom_priority[feet].min() > base.geom_priority[floor]  # the feet decide
    np.testing.assert_array_equal(m.geom_friction[feet, 0], 0.6)
    assert m.geom_friction[floor, 0] == 0.6
    changed = np.zeros(m.ngeom, dtype=bool)
    changed[feet] = changed[floor] = True
    np.testing.assert_array_equal(m.geom_friction[changed, 1:], base.geom_friction[changed, 1:])
    np.testing.assert_array_equal(m.geom_friction[~changed], base.geom_friction[~changed])
    np.testing.assert_array_equal(m.body_mass, base.body_mass)


@pytest.mark.parametrize("robot", ROBOTS)
def test_foot_floor_contacts_have_the_friction_while_walking(robot: str) -> None:
    env, _ = _walk(robot, steps=40, floor_friction=0.6)
    u = env.unwrapped
    m, d = u.model, u.data
    feet, floor = set(_feet(m, robot).tolist()), m.geom("floor").id
    found = 0
    for c in d.contact[: d.ncon]:
        g = {int(c.geom1), int(c.geom2)}
        if floor in g and g & feet:
            assert c.friction[0] == 0.6
            found += 1
    env.close()
    assert found >= 2  # the robot stands on some of its feet


def test_floor_friction_reaches_every_task_and_the_shared_model() -> None:
    for env_id in env_ids():
        env = gym.make(env_id, floor_friction=0.6)
        m = env.unwrapped.model
        robot = env.unwrapped.robot.name
        assert m.geom_friction[m.geom("floor").id, 0] == 0.6, env_id
        np.testing.assert_array_equal(m.geom_friction[_feet(m, robot), 0], 0.6, err_msg=env_id)
        env.close()
    sc = ObstaclesScenario(floor_friction=0.6)  # a task with its own edit_spec (the pool)
    m = shared_model(sc)
    assert m.geom_friction[m.geom("floor").id, 0] == 0.6
    assert len(sc.obstacle_geoms(m)) > 0  # the task's own bodies are there too


def test_low_foot_friction_slows_the_gait() -> None:
    """The feet's friction decides the contacts: a slippery floor slows the paper's gait."""
    _, normal = _walk("wd06", steps=150)
    _, slippery = _walk("wd06", steps=150, floor_friction=0.1)
    v0 = normal.info["forward_velocity"].mean()
    v1 = slippery.info["forward_velocity"].mean()
    assert v1 < 0.7 * v0, (v0, v1)


# -------------------------------------------------------------------------------- trunk mass
@pytest.mark.parametrize("robot", ROBOTS)
def test_trunk_mass_scale_scales_the_trunk_segments(robot: str) -> None:
    base = _model(robot)
    env = _make(robot, trunk_mass_scale=1.15)
    u = env.unwrapped
    m = u.model
    trunk = np.array([m.body(b).id for b in TRUNK[robot]])
    rest = np.setdiff1d(np.arange(m.nbody), trunk)
    seg = float(base.body_mass[trunk].sum())
    np.testing.assert_allclose(m.body_mass[trunk], 1.15 * base.body_mass[trunk], rtol=1e-15)
    np.testing.assert_allclose(m.body_inertia[trunk], 1.15 * base.body_inertia[trunk], rtol=1e-15)
    np.testing.assert_array_equal(m.body_mass[rest], base.body_mass[rest])
    np.testing.assert_array_equal(m.body_inertia[rest], base.body_inertia[rest])
    np.testing.assert_array_equal(m.body_ipos, base.body_ipos)
    np.testing.assert_array_equal(m.geom_friction, base.geom_friction)
    root = u.rows.index.root_body
    total0, total = float(base.body_subtreemass[root]), float(m.body_subtreemass[root])
    assert math.isclose(total - total0, 0.15 * seg, rel_tol=1e-9)
    assert math.isclose(total0, MASS[robot], rel_tol=1e-12)
    # The scene index (cost of transport, the contact normalisations) reads the scaled mass.
    assert u.mass == total
    assert u.rows.index.weight == total * float(np.linalg.norm(m.opt.gravity))
    env.close()


def test_the_variants_key_the_shared_model() -> None:
    a = shared_model(WalkScenario(trunk_mass_scale=1.15))
    b = shared_model(WalkScenario(trunk_mass_scale=1.3))
    c = shared_model(WalkScenario(floor_friction=0.6))
    d = shared_model(WalkScenario())
    assert len({id(a), id(b), id(c), id(d)}) == 4
    assert a is shared_model(WalkScenario(trunk_mass_scale=1.15))
    trunk = a.body("trunk").id
    assert a.body_mass[trunk] != b.body_mass[trunk] != d.body_mass[trunk]
    assert c.geom_friction[c.geom("floor").id, 0] == 0.6 != d.geom_friction[d.geom("floor").id, 0]
    rows = Rows(WalkScenario(trunk_mass_scale=1.15))  # the batched path (vector env, evaluate)
    assert rows.model is a and rows.index.mass == float(a.body_subtreemass[trunk])
    rows.close()
    e1, e2 = _make("wd06", trunk_mass_scale=1.15), _make("wd06", trunk_mass_scale=1.3)
    m1, m2 = e1.unwrapped.model, e2.unwrapped.model
    assert m1 is not m2 and m1.body_mass[trunk] != m2.body_mass[trunk]
    assert e1.unwrapped.mass < e2.unwrapped.mass
    e1.close()
    e2.close()


# -------------------------------------------------------------------------------- bad values
@pytest.mark.parametrize("name", ["floor_friction", "trunk_mass_scale"])
@pytest.mark.parametrize("value", [0.0, -0.5, math.nan, math.inf, -math.inf, "x"])
def test_bad_values_raise_naming_the_argument(name: str, value) -> None:
    with pytest.raises(ValueError, match=name):
        WalkScenario(**{name: value})


def test_bad_values_raise_through_gym_make() -> None:
    with pytest.raises(ValueError, match=r"floor_friction.*-1"):
        _make("wd06", floor_friction=-1)
    with pytest.raises(ValueError, match=r"trunk_mass_scale.*None"):
        gym.make("AmosWD08Obstacles-v0", trunk_mass_scale=None)


# ------------------------------------------------------------------------------ the paper's gait
@pytest.mark.parametrize("kw", [{"floor_friction": 0.6}, {"trunk_mass_scale": 1.15}])
def test_the_paper_controller_still_walks_forward(kw) -> None:
    env, tr = _walk("wd06", steps=150, **kw)
    env.close()
    v = tr.info["forward_velocity"]
    assert not tr.diverged and not tr.terminated
    assert v.mean() > 0.03, v.mean()  # half the nominal 0.06 m/s, or more
    assert tr.position[-1, 0] - tr.start_position[0] > 0.2
