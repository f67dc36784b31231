"""StandPolicy holds the start posture: its action maps onto the ``home`` keyframe's servo
targets, and under it the trunk and the joints stay where they start."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import amos_gym  # noqa: F401
from amos_gym.control import StandPolicy
from amos_gym.rollout import Task, evaluate_policy


@pytest.mark.parametrize("env_id", ["AmosWD06-v1", "AmosWD08-v1"])
def test_holds_the_start_posture_for_10_s(env_id: str) -> None:
    env = gym.make(env_id)
    u = env.unwrapped
    policy = StandPolicy(env)
    obs, _ = env.reset(seed=0)
    start = u.data.qpos[:3].copy()
    home = u.rows.index.home_qpos[u.rows.index.jnt_qadr]
    for t in range(250):  # 10 s
        if t == 25:
            settled = u.data.qpos[u.rows.index.jnt_qadr].copy()
        a, state = policy.predict(obs)
        assert state is None and a.shape == env.action_space.shape
        obs, _, term, trunc, _ = env.step(a)
        assert not (term or trunc)
        assert np.linalg.norm(u.data.qpos[:3] - start) < 0.01
    q = u.data.qpos[u.rows.index.jnt_qadr]
    assert np.abs(q - home).max() < 0.1  # rad: the servos sag up to 3 deg under the weight
    assert np.abs(q - settled).max() < 0.01  # and hold that after 1 s
    env.close()


@pytest.mark.parametrize(
    "kwargs",
    [{}, {"ctr_reach": (35.0, 10.0)}, {"drive_tail": True, "drive_backbone": True}],
)
def test_action_maps_onto_the_home_targets(kwargs: dict) -> None:
    env = gym.make("AmosWD06-v1", **kwargs)
    rows = env.unwrapped.rows
    policy = StandPolicy(env)
    a, _ = policy.predict(np.zeros(env.observation_space.shape))
    assert env.action_space.contains(a)
    target = rows.actuation.targets(a[None].astype(np.float64))[0]
    np.testing.assert_allclose(target, rows.index.home_ctrl[rows.index.act_ids], atol=1e-6)
    # the same policy from the env, its unwrapped env, its rows; a batch of observations
    for other in (StandPolicy(env.unwrapped), StandPolicy(rows), StandPolicy.for_rows(rows)):
        np.testing.assert_array_equal(other.predict(np.zeros(4))[0], a)
    batch, _ = policy.predict(np.zeros((5, 4)), episode_start=np.ones(5, dtype=bool))
    assert batch.shape == (5, len(a)) and (batch == a).all()
    policy.reset()
    env.close()


def test_from_the_robot_name() -> None:
    env = gym.make("AmosWD08-v1")
    np.testing.assert_array_equal(
        StandPolicy(robot="wd08").predict(np.zeros(3))[0], StandPolicy(env).predict(np.zeros(3))[0]
    )
    assert StandPolicy(robot="wd06", n_actions=21).action.shape == (21,)
    with pytest.raises(ValueError, match="needs an env"):
        StandPolicy()
    with pytest.raises(TypeError, match="not an amos-gym env"):
        StandPolicy(object())


def test_in_the_batched_evaluator() -> None:
    task = Task("AmosWD06-v1", 10.0, "forward", "episode_return")
    ev = evaluate_policy(task, StandPolicy.for_rows, (0, 1, 2), keep_traces=True)
    for trace in ev.traces[0]:
        d = trace.position - trace.start_position
        assert np.linalg.norm(d, axis=1).max() < 0.01
