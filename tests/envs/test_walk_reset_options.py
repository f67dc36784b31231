"""The walking env's reset options ``heading`` (rad, about world z) and ``position`` (x, y)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence

import amos_gym  # noqa: F401
from amos_gym.control import LocomotionPolicy
from amos_gym.experiments.reward_window import returns


def test_defaults_are_unchanged() -> None:
    a, b = gym.make("AmosWD06-v1"), gym.make("AmosWD06-v1")
    oa, ia = a.reset(seed=5)
    ob, ib = b.reset(seed=5, options={})
    assert data_equivalence((oa, ia), (ob, ib), exact=True)
    oc, ic = b.reset(seed=5, options={"heading": 0.0, "position": (0.0, 0.0)})
    assert data_equivalence((oa, ia), (oc, ic), exact=True)


def test_pose_is_set() -> None:
    env = gym.make("AmosWD08-v1")
    _, info0 = env.reset(seed=1)
    z0 = env.unwrapped.data.qpos[2]
    _, info = env.reset(seed=1, options={"heading": 2.5, "position": (1.0, -2.0)})
    assert info["yaw"] == pytest.approx(info0["yaw"] + 2.5, abs=1e-9)
    assert (info["x_position"], info["y_position"]) == (1.0, -2.0)
    assert env.unwrapped.data.qpos[2] == z0
    assert np.linalg.norm(env.unwrapped.data.qpos[3:7]) == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("robot", ["wd06", "wd08"])
@pytest.mark.parametrize("heading", [0.7, -2.0, math.pi])
def test_forward_gait_walks_along_the_heading(robot: str, heading: float) -> None:
    env = gym.make(f"Amos{robot.upper()}-v1")
    policy = LocomotionPolicy(robot, pattern="forward")
    obs, info = env.reset(seed=0, options={"heading": heading, "position": (0.5, 0.25)})
    start = np.array([info["x_position"], info["y_position"]])
    for _ in range(250):
        obs, _, _, _, info = env.step(policy.predict(obs)[0])
    d = np.array([info["x_position"], info["y_position"]]) - start
    assert np.linalg.norm(d) > 0.3
    assert d @ [math.cos(heading), math.sin(heading)] > 0.8 * np.linalg.norm(d)


@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_v1_return_does_not_depend_on_the_start_pose(robot: str) -> None:
    seeds = (0, 1, 2)
    base = returns(seeds=seeds, version=1, robot=robot, behaviours=("forward",))["forward"]
    moved = [{"heading": 1.0 + k, "position": (k - 1.0, 2.0 * k)} for k in range(3)]
    r = returns(seeds=seeds, version=1, robot=robot, behaviours=("forward",), options=moved)
    assert r["forward"] == pytest.approx(base, rel=0.05)


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_vector_env_equals_sync_vector_env(mode: str) -> None:
    kw = {"max_episode_steps": 12, "command": "random", "sensor_noise": 0.05}
    ours = gym.make_vec("AmosWD06-v1", num_envs=3, autoreset_mode=mode, **kw)
    ref = gym.make_vec(
        "AmosWD06-v1",
        num_envs=3,
        vectorization_mode="sync",
        vector_kwargs={"autoreset_mode": mode},
        **kw,
    )
    options = {"heading": -1.2, "position": (0.3, -0.7)}
    a, b = ours.reset(seed=4, options=options), ref.reset(seed=4, options=options)
    assert data_equivalence(a, b, exact=True)
    rng = np.random.default_rng(1)
    for _ in range(30):
        act = rng.uniform(-1, 1, ours.action_space.shape).astype(np.float32)
        for x, y in zip(ours.step(act), ref.step(act), strict=True):
            assert data_equivalence(x, y, exact=True)
    ours.close()
    ref.close()


@pytest.mark.parametrize(
    ("options", "match"),
    [
        ({"headin": 1.0}, "unknown reset option 'headin'.*valid: heading, position"),
        ({"heading": math.nan}, "'heading' must be a finite number"),
        ({"heading": "east"}, "'heading' must be a finite number"),
        ({"position": (1.0,)}, "'position' must be 2 finite numbers"),
        ({"position": (1.0, math.inf)}, "'position' must be 2 finite numbers"),
        ({"position": "xy"}, "'position' must be 2 finite numbers"),
    ],
)
def test_options_are_validated(options: dict, match: str) -> None:
    env = gym.make("AmosWD06-v1")
    with pytest.raises(ValueError, match=match):
        env.reset(seed=0, options=options)
