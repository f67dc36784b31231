"""The reflexes' motor stage: the paper gait unchanged under the env's extended CTr map."""

from __future__ import annotations

import math

import numpy as np
import pytest

from amos_gym.neural import LocomotionController
from amos_gym.neural.motor_stage import REFLEX_REACH, WALKING_RANGES
from amos_gym.robots import get_robot


@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_walking_ranges_are_the_robots(robot):
    spec = get_robot(robot)
    for k, j in enumerate("TCF"):
        lo, hi = WALKING_RANGES[j]
        np.testing.assert_allclose(spec.act_low[k::3], math.radians(lo))
        np.testing.assert_allclose(spec.act_high[k::3], math.radians(hi))


def _targets(out: np.ndarray, reach: tuple[float, float]) -> np.ndarray:
    """Joint targets (deg) of actions for an env of CTr reach ``reach`` (the env's map)."""
    lo = np.tile([WALKING_RANGES[j][0] for j in "TCF"], 6)
    hi = np.tile([WALKING_RANGES[j][1] for j in "TCF"], 6)
    lo[1::3] -= reach[0]
    hi[1::3] += reach[1]
    return 0.5 * (hi + lo) + 0.5 * (hi - lo) * np.clip(out, -1, 1)


@pytest.mark.parametrize("reflexes", [False, "legs"])
def test_the_gait_targets_are_the_same_under_the_extended_map(reflexes):
    paper = LocomotionController(6)
    wide = LocomotionController(6, reflexes=reflexes, ctr_reach=REFLEX_REACH)
    assert wide.ctr_reach == REFLEX_REACH
    worst, a = 0.0, paper.step()[0]
    for _ in range(150):  # feet down while their CTr neurons are: neither reflex fires
        down = np.where(a[1::3] < 0.0, 1 / 6, 0.0)
        b = wide.step(**({"contacts": down} if reflexes else {}))[0]
        worst = max(worst, np.abs(_targets(a, (0, 0)) - _targets(b, REFLEX_REACH)).max())
        a = paper.step()[0]
    # (with the reflexes, A picks up a little at a touchdown: the foot signal's lag)
    assert worst < (0.5 if reflexes else 1e-6)  # degrees


def test_default_reach_follows_the_leg_reflexes():
    assert LocomotionController(6).motor_stage is None  # the paper's outputs, bit for bit
    assert LocomotionController(6, reflexes="legs").ctr_reach == REFLEX_REACH
    assert LocomotionController(6, reflexes="backbone").ctr_reach == (0.0, 0.0)
    with pytest.raises(ValueError, match="ctr_reach"):
        LocomotionController(6, reflexes="legs", ctr_reach=(-3, 0))


def test_task_gives_the_env_and_the_policy_one_reach():
    from amos_gym.rollout import Task

    legs = Task("AmosWD06-v0", 1.0, "forward", reflexes="legs")
    assert legs.ctr_reach == REFLEX_REACH and legs.scenario().ctr_reach == REFLEX_REACH
    assert Task("AmosWD06-v0", 1.0, "forward").ctr_reach == (0.0, 0.0)
    kw = {"ctr_reach": (10.0, 5.0)}
    own = Task("AmosWD06-v0", 1.0, "forward", env_kwargs=kw, reflexes="legs")
    assert own.ctr_reach == (10.0, 5.0)


def test_run_episode_rejects_a_policy_for_another_reach():
    import gymnasium as gym

    from amos_gym.control import LocomotionPolicy
    from amos_gym.rollout import run_episode

    env = gym.make("AmosWD06-v0")  # ctr_reach (0, 0)
    with pytest.raises(ValueError, match="ctr_reach"):
        run_episode(env, LocomotionPolicy("wd06", reflexes="legs"), 0, 2)
    env.close()
    env = gym.make("AmosWD06-v0", ctr_reach=REFLEX_REACH)
    trace = run_episode(env, LocomotionPolicy("wd06", reflexes="legs"), 0, 2)
    assert trace is not None  # the same reach: runs
    env.close()
