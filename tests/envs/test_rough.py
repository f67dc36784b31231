"""The rough-terrain envs (``AmosWD0xRough-v0``): the terrain pool, seeds and splits, placed
scenes, the leg length, and a row's independence of its batch."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.envs import terrain as tr
from amos_gym.envs.core import Rows
from amos_gym.envs.rough import SPLITS, RoughScenario, leg_length
from amos_gym.envs.scene import resolve_xml
from amos_gym.robots import get_robot


def _ground(env: gym.Env, x: np.ndarray, y: float) -> np.ndarray:
    """Height (m) of the ground (floor and terrain, geom group 0) under the points (x, y), the
    pool moved to the window of a trunk at each x."""
    u = env.unwrapped
    model, data, state = u.model, u.data, u.rows.state
    terrain = state.terrains[0]
    group = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)
    geom = np.zeros(1, dtype=np.int32)
    out, first = [], None
    for xi in x.tolist():
        if terrain.first(xi) != first:
            first = terrain.first(xi)
            data.mocap_pos[state.mocap_ids], data.mocap_quat[state.mocap_ids] = terrain.window(
                first
            )
            mujoco.mj_forward(model, data)
        out.append(1.0 - mujoco.mj_ray(model, data, [xi, y, 1.0], [0, 0, -1.0], group, 1, -1, geom))
    return np.array(out)


def _scene(kind: str, terrain_id: int, **kw):
    env = gym.make("AmosWD06Rough-v0", terrain=kind, **kw)
    env.reset(seed=0, options={"terrain_id": terrain_id})
    return env


@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_leg_length_is_femur_plus_tibia_of_the_xml(robot: str) -> None:
    """Femur: the tibia body's offset in the femur body (the FTi joint; CTr sits at the femur's
    origin); tibia: the foot body's offset (WD06; WD08 has the foot on the tibia), the foot
    geom's offset and the sphere's radius. WD06: 0.148 m, WD08: 0.121 m."""
    spec = mujoco.MjSpec.from_file(str(resolve_xml(get_robot(robot).scene_xml)))
    for leg in get_robot(robot).legs:
        femur = spec.body(f"{leg.name}_femur")
        tibia, foot = spec.body(f"{leg.name}_tibia"), spec.body(f"{leg.name}_foot")
        geom = spec.geom(f"{leg.name}_foot")
        assert np.allclose(spec.joint(f"{leg.name}_CTr").pos, 0.0)
        assert np.allclose(spec.joint(f"{leg.name}_FTi").pos, 0.0)
        offset = 0.0 if foot is None else np.linalg.norm(foot.pos)  # WD06's spring body
        expected = np.linalg.norm(tibia.pos) + offset + abs(geom.pos[2]) + geom.size[0]
        assert femur is not None and leg_length(robot) == pytest.approx(expected, abs=1e-12)
    assert leg_length(robot) == pytest.approx({"wd06": 0.148, "wd08": 0.121}[robot])


def test_terrain_is_a_pure_function_of_its_id_and_ids_differ() -> None:
    for kind in (*tr.KINDS, "mixed"):
        a, b = tr.make_terrain(kind, 5, 0.03), tr.make_terrain(kind, 5, 0.03)
        tr.make_terrain.cache_clear()
        c = tr.make_terrain(kind, 5, 0.03)
        np.testing.assert_array_equal(a.pos, c.pos)
        np.testing.assert_array_equal(a.quat, c.quat)
        assert a is b and not a.pos.flags.writeable
        poses = {tr.make_terrain(kind, k, 0.03).pos.tobytes() for k in range(60)}
        assert len(poses) == 60  # distinct ids, distinct terrains
    kinds = {tr.make_terrain("mixed", k).kind for k in range(40)}
    assert kinds == set(tr.KINDS)


def test_train_and_eval_seeds_draw_disjoint_ids() -> None:
    ids = {}
    for split in SPLITS:
        rows = Rows(RoughScenario(terrain_split=split), 1)
        got = []
        for seed in range(300):
            _, info = rows.reset(np.zeros(1, dtype=np.intp), [np.random.default_rng(seed)])
            got.append(int(info["terrain_id"][0]))
            assert info["terrain_split"][0] == split
        lo, hi = SPLITS[split]
        assert all(lo <= k < hi for k in got) and len(set(got)) == 300
        ids[split] = set(got)
        rows.close()
    assert not ids["train"] & ids["eval"]
    env = gym.make("AmosWD06Rough-v0", terrain_split="eval")
    with pytest.raises(ValueError, match="not in the 'eval' split"):
        env.reset(seed=0, options={"terrain_id": 3})
    _, info = env.reset(seed=0, options={"terrain_id": 2**31 + 3})
    assert info["terrain_id"] == 2**31 + 3
    env.close()


def test_same_seed_same_terrain_and_trajectory() -> None:
    def run(seed: int) -> tuple[np.ndarray, np.ndarray]:
        env = gym.make("AmosWD06Rough-v0", terrain="mixed", sensor_noise=0.02)
        obs, _ = env.reset(seed=seed)
        mocap = env.unwrapped.data.mocap_pos.copy()
        out = [obs]
        rng = np.random.default_rng(1)
        for _ in range(30):
            out.append(env.step(rng.uniform(-1, 1, 18))[0])
        env.close()
        return mocap, np.array(out)

    (m1, o1), (m2, o2), (m3, _) = run(4), run(4), run(5)
    np.testing.assert_array_equal(m1, m2)
    np.testing.assert_array_equal(o1, o2)
    assert not np.array_equal(m1, m3)


def test_a_row_alone_equals_it_in_a_batch_of_8_on_1_or_2_threads() -> None:
    """Its terrain, its moving pool window and every number of its steps."""
    sc = RoughScenario("wd06", terrain="mixed", sensor_noise=0.02)
    act = np.random.default_rng(2).uniform(-1, 1, (40, 8, 18))

    def run(n: int, threads: int) -> list:
        rows = Rows(sc, n, threads=threads)
        seeds = [7, *range(20, 20 + n - 1)]
        out = [rows.reset(np.arange(n), [np.random.default_rng(s) for s in seeds])]
        for t in range(len(act)):
            for row in range(n):  # slide every trunk forward: the pools' windows move on
                rows.physics.field(row, "qpos")[rows.index.qadr] += 0.03
            out.append(rows.step(np.arange(n), act[t, :n]))
        assert rows.state.first[0] > 0 or rows.state.terrains[0].n <= tr.POOL_SIZE
        rows.close()
        return [tuple(v[0] if not isinstance(v, dict) else {k: x[0] for k, x in v.items()}
                      for v in step) for step in out]  # fmt: skip

    alone = run(1, 1)
    for threads in (1, 2):
        batch = run(8, threads)
        for a, b in zip(alone, batch, strict=True):
            for u, v in zip(a, b, strict=True):
                if isinstance(u, dict):
                    for k in u:
                        np.testing.assert_array_equal(u[k], v[k], err_msg=k)
                else:
                    np.testing.assert_array_equal(u, v)


def test_pool_boxes_touch_only_the_robot_and_build_each_kind() -> None:
    """Welded to the world, the boxes never collide with the floor or each other; blocks lie in
    [0, h], steps are multiples of h, the slope's surface has no step, the obstacle is
    obstacle_height leg lengths high."""
    h, angle = 0.03, 15.0
    x = np.arange(0.3, 3.3, 0.005)
    for kind in tr.KINDS:
        env = _scene(kind, 11, terrain_height=h, slope_angle=angle, obstacle_height=0.4)
        u = env.unwrapped
        d = u.data
        d.qpos[u.rows.index.qadr + 2] += 1.0  # the robot out of the way
        mujoco.mj_forward(u.model, d)
        assert d.ncon == 0
        ground = _ground(env, x, 0.05)
        assert ground.min() > -1e-9
        if kind == "blocks":
            assert 0.6 * h < ground.max() <= h + 1e-9
        elif kind == "steps":
            levels = ground / h
            assert np.allclose(levels, np.round(levels), atol=1e-6) and ground.max() >= 2 * h
        elif kind == "slope":
            rise = np.abs(np.diff(ground)).max()
            assert rise <= 0.005 * np.tan(np.radians(angle)) + 1e-6  # continuous, at the angle
            assert ground.max() > 0.05
        else:
            assert ground.max() == pytest.approx(0.4 * leg_length("wd06"))
        env.close()


def test_the_pool_window_holds_every_box_near_the_trunk() -> None:
    """Wherever the trunk is, the pool holds every box from 0.3 m behind it to 0.55 m ahead (the
    rear feet, the front feet, the front IRs' reach), whatever the kind."""
    for kind in tr.KINDS:
        for tid in (1, 2):
            t = tr.make_terrain(kind, tid, 0.03, 30.0)
            for x in np.arange(-0.5, 3.5, 0.013):
                first = t.first(x)
                near = np.flatnonzero((t.x >= x - 0.3) & (t.x <= x + 0.55))
                assert np.all((near >= first) & (near < first + tr.POOL_SIZE)), (kind, x)
                lo, hi = t.bounds(x)
                assert lo < x <= hi
                assert t.first(np.nextafter(lo, np.inf)) == t.first(hi) == first
            pos, _ = t.window(t.first(1.0))
            assert pos.shape == (tr.POOL_SIZE, 3)


def test_placed_grid_hole_under_a_foot_and_start_lift() -> None:
    """A platform of 4 cm cells with the cell under R1's foot at 0: the robot starts on the
    platform, R1's foot sinks into the hole and carries nothing, the others stand."""
    h = np.full((8, 6), 0.04)
    h[5, 1] = 0.0  # x 0.1..0.2, y -0.2..-0.1 with the grid centred on the origin: R1's foot
    env = gym.make("AmosWD06Rough-v0")
    u = env.unwrapped
    _, info = env.reset(seed=0, options={"heights": h})
    assert info["terrain_kind"] == "custom" and info["terrain_id"] == -1
    for _ in range(50):
        *_, info = env.step(np.zeros(18))
    fc = dict(zip(u.leg_names, info["foot_contacts"], strict=True))
    z = {leg: u.data.geom_xpos[u.model.geom(f"{leg}_foot").id][2] for leg in u.leg_names}
    assert fc["R1"] < 0.02 and min(v for k, v in fc.items() if k != "R1") > 0.05
    assert z["R1"] < 0.04 < min(v for k, v in z.items() if k != "R1")
    env.close()


def test_front_ir_sees_an_obstacle_ahead_above_its_height() -> None:
    """A wall 0.15 m ahead of the front IRs is seen if it is higher than they are (9.5 cm);
    walking at the obstacle kind (one leg length high), FR / FL read it before it is reached."""
    env = gym.make("AmosWD06Rough-v0")
    u = env.unwrapped
    env.reset(seed=0)
    fr_fl = slice(0, 2)
    assert np.all(u.place_terrain(np.full((1, 6), 0.15), (0.35, -0.3))[
        u.observation_structure["ir"]][fr_fl] > 0.1)  # fmt: skip
    assert np.all(u.place_terrain(np.full((1, 6), 0.05), (0.35, -0.3))[
        u.observation_structure["ir"]][fr_fl] == 0.0)  # fmt: skip
    env.close()
    from amos_gym.control import LocomotionPolicy
    from amos_gym.rollout import run_episode

    env = gym.make("AmosWD06Rough-v0", terrain="obstacle", obstacle_height=1.0)
    trace = run_episode(env, LocomotionPolicy("wd06", pattern="forward"), 1, steps=250)
    ir = trace.observations["ir"] if isinstance(trace.observations, dict) else None
    assert ir is not None and ir[:, fr_fl].max() > 0.1
    env.close()


def test_info_progress_falls_and_off_track() -> None:
    env = gym.make("AmosWD06Rough-v0", terrain="blocks", terrain_height=0.01)
    u = env.unwrapped
    _, info = env.reset(seed=2)
    assert info["progress"] == 0.0 and info["falls"] == 0 and info["terrain_kind"] == "blocks"
    assert info["terrain_height"] == 0.01
    *_, info = env.step(np.zeros(18))
    assert info["progress"] == info["x_position"]
    assert info["reward_progress"] == pytest.approx(10.0 * info["x_velocity"])
    u.data.qpos[u.rows.index.qadr + 1] = 0.35  # the trunk beside the lane
    _, _, terminated, _, info = env.step(np.zeros(18))
    assert terminated and info["falls"] == 0
    env.close()


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"terrain": "moon"}, "terrain"),
        ({"terrain": "steps", "terrain_height": 0.1}, "terrain_height"),
        ({"terrain_height": -0.01}, "terrain_height"),
        ({"slope_angle": 45.0}, "slope_angle"),
        ({"obstacle_height": 2.0}, "obstacle_height"),
        ({"terrain_split": "test"}, "terrain_split"),
    ],
)
def test_bad_terrain_arguments_name_themselves(kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        gym.make("AmosWD06Rough-v0", **kwargs)
