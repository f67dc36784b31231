"""Tests of the Gymnasium environments (``amos_gym.envs``)."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.envs.mujoco.utils import check_mujoco_reset_state
from gymnasium.utils.env_checker import check_env as gym_check_env

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.envs import env_ids
from amos_gym.envs.arena import POOL, make_arena
from amos_gym.envs.walk import COMMANDS

IDS = env_ids()
N_JOINTS = {"WD06": 18, "WD08": 24}


def _robot(env_id: str) -> str:
    return "WD06" if "WD06" in env_id else "WD08"


def _rollout(env_id: str, seed: int, n: int = 200) -> tuple[np.ndarray, np.ndarray]:
    env = gym.make(env_id)
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    observations, rewards = [obs], []
    for _ in range(n):
        obs, r, term, trunc, _ = env.step(env.action_space.sample())
        observations.append(obs)
        rewards.append(r)
        if term or trunc:
            obs, _ = env.reset()
    env.close()
    return np.array(observations), np.array(rewards)


def test_ids_registered() -> None:
    assert len(IDS) == 10
    for env_id in IDS:
        assert env_id in gym.registry


@pytest.mark.parametrize("env_id", IDS)
def test_checkers(env_id: str) -> None:
    sb3_check_env = pytest.importorskip("stable_baselines3.common.env_checker").check_env
    env = gym.make(env_id)
    gym_check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(env.unwrapped)
    check_mujoco_reset_state(env.unwrapped)
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_spaces_and_contract(env_id: str) -> None:
    env = gym.make(env_id)
    u = env.unwrapped
    n = N_JOINTS[_robot(env_id)]
    assert env.action_space.shape == (n,)
    assert len(u.action_names) == n
    assert u.action_names[:3] == ("TR1", "CR1", "FR1")
    assert u.dt == pytest.approx(0.04)
    assert u.metadata["render_fps"] == 25
    obs, info = env.reset(seed=3)
    for key in ("x_position", "y_position", "yaw"):
        assert key in info
    sizes = {k: s.stop - s.start for k, s in u.observation_structure.items()}
    assert sum(sizes.values()) == obs.shape[0]
    assert sizes["ir"] == 7 and sizes["ud"] == 1
    assert sizes["joint_angles"] == n
    ir = obs[u.observation_structure["ir"]]
    assert np.all((ir >= 0) & (ir <= 1))
    _, _, _, _, info = env.step(env.action_space.sample())
    assert info["diverged"] is False
    assert any(k.startswith("reward_") for k in info)
    x, y, yaw = u.robot_pose()
    assert (x, y, yaw) == (info["x_position"], info["y_position"], info["yaw"])
    assert u.observe().shape == obs.shape
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_seeding(env_id: str) -> None:
    o1, r1 = _rollout(env_id, seed=7)
    o2, r2 = _rollout(env_id, seed=7)
    o3, _ = _rollout(env_id, seed=8)
    np.testing.assert_array_equal(o1, o2)
    np.testing.assert_array_equal(r1, r2)
    assert not np.array_equal(o1, o3)


@pytest.mark.parametrize("env_id", ["AmosWD06-v0", "AmosWD08Obstacles-v0"])
def test_render_rgb_array(env_id: str) -> None:
    env = gym.make(env_id, render_mode="rgb_array", width=160, height=120)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    frame = env.render()
    env.close()
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
    assert frame.std() > 1.0  # not a blank image


def test_bad_actions() -> None:
    env = gym.make("AmosWD06-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(17))
    a = np.zeros(18)
    a[3] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        env.step(a)
    a[3] = np.inf
    with pytest.raises(ValueError, match="inf"):
        env.step(a)
    env.close()


def test_unknown_kwarg() -> None:
    with pytest.raises(TypeError, match="not_an_argument"):
        gym.make("AmosWD06-v0", not_an_argument=1)


def test_unknown_command() -> None:
    with pytest.raises(ValueError, match="forward"):
        gym.make("AmosWD06-v0", command="moonwalk")


def test_commands() -> None:
    assert set(COMMANDS) == {
        "forward",
        "backward",
        "turn_right",
        "turn_left",
        "marching",
        "fdir",
        "bdir",
        "lar",
        "fdil",
        "bdil",
        "lal",
        "reflex",
    }
    env = gym.make("AmosWD08-v0", command=(0.1, 0.0, 0.2))
    obs, _ = env.reset(seed=0)
    np.testing.assert_allclose(obs[env.unwrapped.observation_structure["command"]], (0.1, 0, 0.2))
    env = gym.make("AmosWD06-v0", command="random")
    names = {env.reset(seed=s)[1]["command_name"] for s in range(12)}
    assert len(names) > 2


@pytest.mark.parametrize("env_id", ["AmosWD06-v0", "AmosWD08Escape-v0"])
def test_divergence_truncates(env_id: str) -> None:
    env = gym.make(env_id)
    env.reset(seed=0)
    env.unwrapped.data.qvel[:] = 1e10
    _, reward, _, truncated, info = env.step(env.action_space.sample())
    assert truncated and info["diverged"] is True and np.isfinite(reward)
    env.unwrapped.data.qvel[:] = 1e10  # again, without a reset in between
    _, _, _, truncated, info = env.step(env.action_space.sample())
    assert truncated and info["diverged"] is True
    env.reset(seed=0)
    env.unwrapped.data.qpos[0] = np.nan
    obs, _, _, truncated, info = env.step(env.action_space.sample())
    assert truncated and info["diverged"] is True and np.all(np.isfinite(obs))
    env.reset(seed=0)
    env.unwrapped.data.qvel[0] = 5e3  # huge but below MuJoCo's own 1e10 limit
    _, _, _, truncated, info = env.step(env.action_space.sample())
    assert truncated and info["diverged"] is True
    env.close()


def test_options_flags() -> None:
    env = gym.make(
        "AmosWD06-v0", drive_tail=True, include_velocities=False, servo_latency=2, sensor_noise=0.05
    )
    u = env.unwrapped
    assert env.action_space.shape == (20,)
    assert u.action_names[-2:] == ("tail_yaw", "tail_pitch")
    assert "velocities" not in u.observation_structure
    obs, _ = env.reset(seed=0)
    for _ in range(5):
        obs, *_ = env.step(env.action_space.sample())
        ir = obs[u.observation_structure["ir"]]
        assert np.all((ir >= 0) & (ir <= 1))
    env.close()


def test_servo_latency_delays_targets() -> None:
    env = gym.make("AmosWD06-v0", servo_latency=2, reset_noise_scale=0.0)
    u = env.unwrapped
    env.reset(seed=0)
    home = u.data.ctrl[:18].copy()
    a = np.ones(18, dtype=np.float32)
    env.step(a)
    np.testing.assert_allclose(u.data.ctrl[:18], home)
    env.step(a)
    np.testing.assert_allclose(u.data.ctrl[:18], home)
    env.step(a)
    np.testing.assert_allclose(u.data.ctrl[:18], u.robot.act_high)
    env.close()


def test_ctr_reach_widens_the_ctr_map_only() -> None:
    import math

    targets = {}
    for reach in ((0.0, 0.0), (35.0, 25.0)):
        env = gym.make("AmosWD06-v0", ctr_reach=reach, reset_noise_scale=0.0)
        env.reset(seed=0)
        act = env.unwrapped.activation_to_target  # the env's map
        targets[reach] = np.stack([act(np.full(18, v)) for v in (-1.0, 0.3, 1.0, 2.0)])
        env.close()
    flat, wide = targets[(0.0, 0.0)], targets[(35.0, 25.0)]
    ctr = np.arange(1, 18, 3)
    other = np.setdiff1d(np.arange(18), ctr)
    np.testing.assert_array_equal(wide[:, other], flat[:, other])  # TC, FTi: as before
    lo, hi = math.radians(-5.0 - 35.0), math.radians(20.0 + 25.0)
    np.testing.assert_allclose(wide[0, ctr], lo)  # -1 -> act_low - below
    np.testing.assert_allclose(wide[2, ctr], hi)  # +1 -> act_high + above
    np.testing.assert_allclose(wide[1, ctr], 0.5 * (hi + lo) + 0.3 * 0.5 * (hi - lo))
    np.testing.assert_array_equal(wide[3], wide[2])  # clipped at +1
    with pytest.raises(ValueError, match="ctr_reach"):
        gym.make("AmosWD06-v0", ctr_reach=(-1.0, 0.0))


def test_arena_is_pure_function_of_seed() -> None:
    a1, a2, b = make_arena(5), make_arena(5), make_arena(6)
    np.testing.assert_array_equal(a1.pos, a2.pos)
    np.testing.assert_array_equal(a1.quat, a2.quat)
    assert a1.start == a2.start
    assert not np.array_equal(a1.pos, b.pos)
    assert a1.pos.shape == (len(POOL), 3)
    assert a1.used.sum() >= 12 + 5 + 3  # outer wall, corner and dead end, boxes


def test_obstacle_env_arenas() -> None:
    env = gym.make("AmosWD06Obstacles-v0")
    u = env.unwrapped
    _, i1 = env.reset(seed=1)
    m1 = u.data.mocap_pos.copy()
    _, i2 = env.reset(seed=1)
    m2 = u.data.mocap_pos.copy()
    _, i3 = env.reset(seed=2)
    m3 = u.data.mocap_pos.copy()
    np.testing.assert_array_equal(m1, m2)
    assert i1["arena_seed"] == i2["arena_seed"] != i3["arena_seed"]
    assert not np.array_equal(m1, m3)
    _, i4 = env.reset(options={"arena_seed": 42})
    assert i4["arena_seed"] == 42
    for _ in range(5):
        _, _, _, _, info = env.step(env.action_space.sample())
    for key in ("collisions", "stuck_time", "reward_collision", "reward_progress"):
        assert key in info
    env.close()


def test_escape_rear_ir_rises_then_falls() -> None:
    env = gym.make(
        "AmosWD06Escape-v0",
        start_time_range=(1.0, 1.0),
        approach_time=5.0,
        retreat_time=5.0,
        reset_noise_scale=0.0,
    )
    u = env.unwrapped
    env.reset(seed=0)
    rp = u.observation_structure["ir"].start + 6
    hold = -np.ones(18)
    hold[0::3] = 0.0  # TC centred, CTr and FTi at stance (activation -1): stand still
    readings, phases = [], []
    for _ in range(int(11.5 / u.dt)):
        obs, _, _, _, info = env.step(hold)
        readings.append(obs[rp])
        phases.append(info["pursuer_phase"])
    readings, phases = np.array(readings), np.array(phases)
    before = readings[phases == "hidden"]
    approach = readings[phases == "approach"]
    retreat = readings[phases == "retreat"]
    assert before.max() < 0.05
    assert approach.max() > 0.5 and approach[-1] > approach[: len(approach) // 4].mean()
    assert retreat[-1] < retreat[0] - 0.3
    assert np.all(np.diff(retreat) <= 0.02)  # gradual fall
    env.close()


def test_reflex_ud_goes_to_one_and_back() -> None:
    env = gym.make("AmosWD06Reflex-v0", flip_time_range=(1.0, 1.0), hold_time_range=(3.0, 3.0))
    u = env.unwrapped
    env.reset(seed=0)
    posture = u.robot.reflex_activation
    ud, flipped = [], []
    for _ in range(int(7.0 / u.dt)):
        obs, _, _, _, info = env.step(posture)
        ud.append(obs[u.observation_structure["ud"]][0])
        flipped.append(info["flipped"])
    ud, flipped = np.array(ud), np.array(flipped)
    assert ud[: int(0.9 / u.dt)].max() < 0.1
    assert np.median(ud[flipped]) > 0.9
    assert ud[-10:].max() < 0.1
    assert posture[0] == 1 and posture[3] == -1  # TR1 forward, TR2 backward
    env.close()


def test_obstacle_collisions_and_stuck_are_counted() -> None:
    env = gym.make("AmosWD08Obstacles-v0", stuck_window=1.0, reset_noise_scale=0.0)
    u = env.unwrapped
    env.reset(seed=4)
    stand = -np.ones(24)
    stand[0::3] = 0.0
    info = {}
    for _ in range(int(1.5 / u.dt)):
        _, _, _, _, info = env.step(stand)
    assert info["stuck"] and info["stuck_time"] > 0 and info["reward_stuck"] < 0
    assert info["collisions"] == 0
    # Drop a scattered box onto the robot's trunk: a collision.
    box = [i for i, (_, kind) in enumerate(POOL) if kind == "BOX_S"][-1]
    mocap = u.model.body_mocapid[u.model.body(POOL[box][0]).id]
    x, y = info["x_position"], info["y_position"]
    u.data.mocap_pos[mocap] = (x, y, 0.1)
    _, _, _, _, info = env.step(stand)
    assert info["in_collision"] and info["collisions"] == 1 and info["reward_collision"] < 0
    env.close()


def test_pickle_roundtrip() -> None:
    import pickle

    env = gym.make("AmosWD06-v0", command="turn_left", sensor_noise=0.01).unwrapped
    clone = pickle.loads(pickle.dumps(env))
    assert clone.command == env.command and clone.action_names == env.action_names
    o1, _ = env.reset(seed=5)
    o2, _ = clone.reset(seed=5)
    np.testing.assert_array_equal(o1, o2)
    env.close()
    clone.close()


def test_one_model_runs_different_arenas_side_by_side() -> None:
    import mujoco

    from amos_gym.envs.arena import apply_arena

    env = gym.make("AmosWD06Obstacles-v0")
    model = env.unwrapped.model
    batch = [mujoco.MjData(model) for _ in range(3)]
    for seed, data in enumerate(batch):
        apply_arena(model, data, make_arena(seed))
        mujoco.mj_step(model, data, nstep=4)
    poses = [data.mocap_pos.copy() for data in batch]
    assert not np.array_equal(poses[0], poses[1]) and not np.array_equal(poses[1], poses[2])
    np.testing.assert_array_equal(poses[2], make_arena(2).pos)
    env.close()


def test_frame_skip_sets_dt_and_render_fps() -> None:
    env = gym.make("AmosWD08-v0", frame_skip=4)
    assert env.unwrapped.dt == pytest.approx(0.02)
    assert env.unwrapped.metadata["render_fps"] == 50
    env.reset(seed=0)
    env.step(env.action_space.sample())
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_full_episode_random_actions(env_id: str) -> None:
    env = gym.make(env_id)
    obs, _ = env.reset(seed=11)
    env.action_space.seed(11)
    steps, truncated, terminated = 0, False, False
    while not (truncated or terminated):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        steps += 1
        assert env.observation_space.contains(obs) and np.isfinite(reward)
        assert not info["diverged"]
    assert (truncated and steps == env.spec.max_episode_steps) or terminated
    env.close()


@pytest.mark.slow
def test_sb3_ppo_smoke() -> None:
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.monitor import Monitor

    env = gym.make("AmosWD06-v0")
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=64, n_epochs=2, seed=0, verbose=0)
    model.learn(total_timesteps=512)
    mean, _ = evaluate_policy(model, Monitor(gym.make("AmosWD06-v0", max_episode_steps=50)), 2)
    assert np.isfinite(mean)


def test_place_obstacle_in_robot_frame_is_seen_by_the_right_sensors() -> None:
    """A scripted scene (paper Figs. 23-25): a box at the front left is seen on the left only."""
    env = gym.make("AmosWD06Obstacles-v0", arena_seed=0)
    env.reset(seed=0)
    u = env.unwrapped
    ir = u.observation_structure["ir"]
    names = list(u.robot.ir_names)
    obs = u.clear_obstacles()
    assert np.all(obs[ir] == 0.0)
    obs = u.place_obstacle("BOX_S", 0.27, 0.19)
    reading = dict(zip(names, obs[ir], strict=True))
    assert max(reading["FL"], reading["L1"]) > 0.3
    assert reading["FR"] == reading["R1"] == reading["RP"] == 0.0
    with pytest.raises(ValueError, match="unknown obstacle kind"):
        u.place_obstacle("TREE", 0.0, 0.0)
    env.close()


def test_headless_by_default_and_human_mode_needs_a_display() -> None:
    import subprocess
    import sys

    code = (
        "import os, gymnasium as gym, amos_gym\n"
        "assert os.environ['MUJOCO_GL'] == 'egl'\n"
        "env = gym.make('AmosWD06-v0', render_mode='rgb_array', width=64, height=48)\n"
        "env.reset(seed=0); print(env.render().shape)\n"
        "try:\n    gym.make('AmosWD06-v0', render_mode='human')\n"
        "except RuntimeError as e:\n    print('human:', e)\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY",
                                                              "PYOPENGL_PLATFORM")}  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "(48, 64, 3)" in out.stdout and "needs a display" in out.stdout


def test_step_before_reset_raises_reset_needed() -> None:
    env = gym.make("AmosWD06-v0").unwrapped
    with pytest.raises(gym.error.ResetNeeded, match="reset"):
        env.step(np.zeros(18))
    env.close()


@pytest.mark.parametrize("env_id", ["AmosWD06-v0", "AmosWD08Obstacles-v0"])
def test_observation_bounds_are_finite_and_documented(env_id: str) -> None:
    from amos_gym.envs.sensing import ANGULAR_VELOCITY_BOUND, LINEAR_VELOCITY_BOUND

    env = gym.make(env_id)
    space = env.observation_space
    assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))
    vel = env.unwrapped.observation_structure["velocities"]
    np.testing.assert_array_equal(
        space.high[vel], [LINEAR_VELOCITY_BOUND] * 3 + [ANGULAR_VELOCITY_BOUND] * 3
    )
    assert np.all(np.abs(space.low) <= 10.0) and np.all(np.abs(space.high) <= 10.0)
    env.close()


@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_foot_contacts_read_well_inside_their_range_in_a_normal_gait(robot: str) -> None:
    """Each foot reads its share of the robot's weight: a tripod / tetrapod stance reads far
    from both ends of [0, 1], so a learner can normalise it."""
    from amos_gym.control import LocomotionPolicy
    from amos_gym.rollout import run_episode

    env = gym.make(f"Amos{robot.upper()}-v0")
    tr = run_episode(env, LocomotionPolicy(robot), 0, steps=250)
    env.close()
    fc = tr.foot_contacts[50:]
    assert fc.max() < 0.9 and 0.05 < fc.mean() < 0.5
    np.testing.assert_allclose(fc.sum(axis=1).mean(), 1.0, atol=0.25)  # the feet carry the robot


# ------------------------------------------------------------------ arguments
def test_unknown_argument_names_it_and_the_valid_ones() -> None:
    from amos_gym.envs.arguments import UnknownArgumentError, check_env_kwargs
    from amos_gym.rollout import Task

    valid = r"'foo'; valid: robot, progress_weight, .*sensor_noise"
    with pytest.raises(UnknownArgumentError, match="AmosObstaclesEnv has no argument " + valid):
        gym.make("AmosWD06Obstacles-v0", foo=1)
    with pytest.raises(UnknownArgumentError, match=valid + r".*threads, render_mode") as err:
        gym.make_vec("AmosWD06Obstacles-v0", num_envs=2, foo=1)
    assert isinstance(err.value, ValueError) and isinstance(err.value, TypeError)
    with pytest.raises(UnknownArgumentError, match=valid):
        gym.make_vec("AmosWD06Obstacles-v0", num_envs=2, vectorization_mode="sync", foo=1)
    with pytest.raises(ValueError, match="did you mean 'sensor_noise'"):
        gym.make("AmosWD06-v0", sensor_nosie=0.1)
    with pytest.raises(UnknownArgumentError, match="'camera'"):
        gym.make_vec("AmosWD08Escape-v0", num_envs=2, camera="track")  # the vector env has none
    with pytest.raises(UnknownArgumentError, match="AmosWD06-v0 has no argument 'foo'"):
        Task("AmosWD06-v0", seconds=1.0, env_kwargs={"foo": 1})
    check_env_kwargs("AmosWD06-v0", {"command": "forward", "render_mode": None})
    with pytest.raises(ValueError, match="'render_mode'"):
        check_env_kwargs("AmosWD06-v0", {"render_mode": None}, rendering=False)


def test_task_steps_compile_nothing(monkeypatch) -> None:
    import amos_gym.envs.core as core
    from amos_gym.rollout import Task

    def compile_(*args, **kwargs):
        raise AssertionError("Task.steps compiled a scene")

    monkeypatch.setattr(core, "build_model", compile_)
    monkeypatch.setattr(core, "shared_model", compile_)
    assert Task("AmosWD06-v0", seconds=2.5).steps == 62  # round(62.5): dt = 0.04 s
    assert Task("AmosWD08Reflex-v0", seconds=2.5, env_kwargs={"frame_skip": 4}).steps == 125
    monkeypatch.undo()
    env = gym.make("AmosWD08Reflex-v0", frame_skip=4)
    assert round(2.5 / env.unwrapped.dt) == 125
    env.close()


# ------------------------------------------------------------------ the step's parts
@pytest.mark.parametrize("env_id", IDS)
def test_reward_is_the_sum_of_its_named_terms(env_id: str) -> None:
    """The task's terms, then reward_ctrl and reward_contact, added in that order."""
    env = gym.make(env_id, contact_cost_weight=0.05)
    env.reset(seed=1)
    env.action_space.seed(1)
    for _ in range(20):
        _, reward, _, _, info = env.step(env.action_space.sample())
        names = [k for k in info if k.startswith("reward_")]
        assert len(names) >= 3 and names[-2:] == ["reward_ctrl", "reward_contact"]
        total = info[names[0]]
        for name in names[1:]:
            total += info[name]
        assert reward == total
    env.close()


def test_scenario_holds_options_only_and_serves_several_rows() -> None:
    """Per-episode state lives in each Rows' state; the scenario is never written."""
    from amos_gym.envs.core import Rows
    from amos_gym.envs.obstacles import ObstaclesScenario

    scenario = ObstaclesScenario(sensor_noise=0.05)
    options = dict(vars(scenario))
    a, b = Rows(scenario, 2), Rows(scenario, 3)
    assert a.state is not b.state and a.state.stuck is not b.state.stuck
    a.reset(np.arange(2), [np.random.default_rng(s) for s in (4, 5)])
    b.reset(np.arange(3), [np.random.default_rng(s) for s in (4, 7, 8)])
    act = np.zeros((3, 18))
    for _ in range(30):
        oa, ra, *_, ia = a.step(np.arange(2), act[:2])
        ob, rb, *_, ib = b.step(np.arange(3), act)
        np.testing.assert_array_equal(oa[0], ob[0])
        assert ra[0] == rb[0] and ia["path_length"][0] == ib["path_length"][0]
    assert a.state.arenas[0].seed == b.state.arenas[0].seed != b.state.arenas[1].seed
    assert vars(scenario).keys() == options.keys()
    assert all(vars(scenario)[k] is v for k, v in options.items())
    a.close()
    b.close()


def test_step_and_reset_info_carry_what_a_trace_needs() -> None:
    env = gym.make("AmosWD06-v0", include_foot_contacts=False)
    u = env.unwrapped
    _, info = env.reset(seed=0)
    assert info["robot"] == "wd06" and info["dt"] == u.dt and info["mass"] == u.mass
    assert info["gravity"] == pytest.approx(9.81)
    assert info["action_names"] == u.action_names and info["leg_names"] == u.leg_names
    assert "foot_contacts" not in u.observation_structure
    for _ in range(10):
        _, _, _, _, info = env.step(env.action_space.sample())
        assert info["foot_contacts"] == tuple(u.reading("foot_contacts"))
    assert max(info["foot_contacts"]) > 0
    env.close()


def test_the_env_maps_actions_by_the_robot() -> None:
    """One activation map: the env's servo targets are ``RobotSpec.activation_to_target``."""
    env = gym.make("AmosWD08-v0")
    u = env.unwrapped
    a = np.random.default_rng(0).uniform(-1.5, 1.5, 24)
    np.testing.assert_array_equal(u.activation_to_target(a), u.robot.activation_to_target(a))
    np.testing.assert_array_equal(u.robot.activation_to_target(np.zeros(24)), u.robot.act_mid)
    env.close()


def test_drive_backbone_adds_bj_after_the_legs_and_bends_the_front_up() -> None:
    """``drive_backbone=True``: BJ is the action after the legs (before the tail); 0 drives it to
    the middle of its range, +1 lifts the front segment, -1 lowers it. WD08 has no BJ."""
    env = gym.make("AmosWD06-v0", drive_backbone=True, drive_tail=True)
    u = env.unwrapped
    assert env.action_space.shape == (21,)
    assert u.action_names[17:] == ("FL3", "BJ", "tail_yaw", "tail_pitch")
    env.reset(seed=0)
    lo, hi = u.model.jnt_range[u.model.joint("BJ").id]
    bj = u.model.joint("BJ").qposadr[0]
    front, trunk = u.model.body("front").id, u.model.body("trunk").id
    pitch_up = {}
    for value in (0.0, 1.0, -1.0):
        a = np.zeros(21)
        a[18] = value
        for _ in range(25):
            env.step(a)
        r, t = (u.data.xmat[b].reshape(3, 3) for b in (front, trunk))
        pitch_up[value] = (t.T @ r[:, 0])[2]  # the front's x-axis, up in the trunk frame
        target = 0.5 * (lo + hi) + value * 0.5 * (hi - lo)
        assert abs(u.data.qpos[bj] - target) < 0.05 * (hi - lo)
    assert pitch_up[1.0] > 0.2 > abs(pitch_up[0.0]) and pitch_up[-1.0] < -0.2
    env.close()
    default = gym.make("AmosWD06-v0").unwrapped
    assert "BJ" not in default.action_names and default.action_space.shape == (18,)
    default.close()
    with pytest.raises(ValueError, match="drive_backbone"):
        gym.make("AmosWD08-v0", drive_backbone=True)
