"""Every Table 1 action on both robots moves in its named direction (paper Sect. 4)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import amos_gym  # noqa: F401
from amos_gym.control import LocomotionPolicy, SensorDrivenPolicy
from amos_gym.experiments.behaviour import (
    behaviour_table,
    check,
    curve_rows,
    measure,
    to_markdown,
)
from amos_gym.neural import ACTIONS, ParameterSet


@pytest.fixture(scope="module", params=["wd06", "wd08"])
def table(request):
    return request.param, behaviour_table(request.param)


def test_every_action_moves_in_its_named_direction(table):
    robot, rows = table
    fwd = next(r.vx for r in rows if r.action == "forward")
    fails = [f for r in rows for f in check(r, fwd)]
    assert not fails, f"{robot}:\n" + "\n".join(fails) + "\n" + to_markdown(rows)


def test_one_parameter_set_for_both_robots(table):
    _, rows = table
    assert [r.action for r in rows] == list(ACTIONS)
    assert rows[0].vx > 3.0  # forward with the same default ParameterSet on both robots


def test_curve_walking_fig15():
    """FL/FR curve forward to the left/right; BL/BR backward (the path bends to that side)."""
    for robot in ("wd06", "wd08"):
        rows = {r.action: r for r in curve_rows(robot, seconds=10.0)}
        straight = measure(robot, "forward", seconds=10.0)
        assert rows["curve_fl"].vx > 1.0 and rows["curve_fl"].yaw_rate > 2.0
        assert rows["curve_fr"].vx > 1.0 and rows["curve_fr"].yaw_rate < -2.0
        assert rows["curve_bl"].vx < -1.0 and rows["curve_bl"].yaw_rate < -2.0
        assert rows["curve_br"].vx < -1.0 and rows["curve_br"].yaw_rate > 2.0
        assert abs(straight.yaw_rate) < 1.0 < abs(rows["curve_fl"].yaw_rate)


def test_policy_works_with_sb3_evaluate_policy_and_vec_envs():
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.evaluation import evaluate_policy

    venv = make_vec_env("AmosWD06-v0", n_envs=2, seed=0, env_kwargs={"command": "forward"})
    pol = LocomotionPolicy("wd06", pattern="forward")
    mean, _ = evaluate_policy(pol, venv, n_eval_episodes=2, deterministic=True)
    assert np.isfinite(mean)
    assert pol.controller.batch == 2
    venv.close()


def test_sensor_policy_rows_reset_on_episode_start():
    pol = SensorDrivenPolicy("wd06")
    env = gym.make("AmosWD06Obstacles-v0", arena_seed=1)
    obs, _ = env.reset(seed=1)
    obs2 = np.stack([obs, obs])
    pol.predict(obs2, episode_start=np.array([True, True]))
    for _ in range(30):
        pol.predict(obs2)
    a1, _ = pol.predict(obs2, episode_start=np.array([True, False]))
    np.testing.assert_allclose(a1[0], SensorDrivenPolicy("wd06").predict(obs2)[0][0])
    assert not np.allclose(a1[0], a1[1])
    single, _ = pol.predict(obs)
    assert single.shape == env.action_space.shape
    env.close()


def test_policy_loads_json_parameters(tmp_path):
    ps = ParameterSet()
    ps["motor.ctr_bias"] = -0.8
    path = tmp_path / "params.json"
    ps.to_json(path)
    pol = LocomotionPolicy("wd08", pattern="forward", params=path)
    assert pol.params["motor.ctr_bias"] == -0.8
    with pytest.raises(ValueError, match="exactly one"):
        LocomotionPolicy("wd06", pattern="forward", inputs=[0, 1, 1, -1, -1])
    with pytest.raises(ValueError, match="unknown robot"):
        LocomotionPolicy("wd07")


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["wd06", "wd08"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_behaviour_table_holds_over_seeds_and_sensor_noise(robot, seed):
    rows = behaviour_table(robot, seed=seed, sensor_noise=0.02, reset_noise_scale=0.05)
    fwd = next(r.vx for r in rows if r.action == "forward")
    fails = [f for r in rows for f in check(r, fwd)]
    assert not fails, "\n".join(fails)
