"""The walking reward ranks behaviours as the task means (AmosWalkEnv's docstring is the spec).

Reward v1 (``AmosWD06-v1`` / ``AmosWD08-v1``): standing still (the start posture held, and the
zero action) earns at most 10 % of the paper's gait of the command, for every command; walking
at the command beats walking the wrong way. Reward v0 (``-v0``, kept for old records): the old
formula, bit for bit, and its old ranking (the velocity window)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import amos_gym  # noqa: F401
from amos_gym.control import LocomotionPolicy, StandPolicy
from amos_gym.envs import env_ids, legacy_ids
from amos_gym.experiments.reward_window import returns

SEEDS = (0, 1, 2)
ROBOTS = ("wd06", "wd08")


def _check_standing(robot: str, command: str, seconds: float) -> dict[str, float]:
    r = returns(
        seeds=SEEDS, seconds=seconds, version=1, robot=robot, command=command,
        behaviours=("stand", "zero", command),
    )  # fmt: skip
    gait = r[command]
    assert gait > 0.4 * seconds / 0.04, r  # the paper gait earns a good share of 1.5 a step
    assert r["stand"] <= 0.1 * gait, r
    assert r["zero"] <= 0.1 * gait, r
    return r


@pytest.mark.parametrize("seconds", [10.0, 40.0])
@pytest.mark.parametrize("robot", ROBOTS)
def test_v1_standing_earns_at_most_a_tenth_of_the_forward_gait(robot: str, seconds: float) -> None:
    _check_standing(robot, "forward", seconds)


@pytest.mark.parametrize("command", ["turn_left", "turn_right", "marching", "backward", "lar"])
@pytest.mark.parametrize("robot", ROBOTS)
def test_v1_standing_earns_at_most_a_tenth_of_the_commanded_gait(robot: str, command: str) -> None:
    _check_standing(robot, command, 10.0)


@pytest.mark.parametrize("robot", ROBOTS)
def test_v1_walking_forward_beats_walking_backward_and_marching(robot: str) -> None:
    r = returns(seeds=SEEDS, version=1, robot=robot, behaviours=("forward", "backward", "marching"))
    assert r["forward"] > 5 * max(r["backward"], r["marching"], 1.0), r


def test_ids_and_reward_version() -> None:
    assert env_ids()[:2] == ["AmosWD06-v1", "AmosWD08-v1"]
    assert all(i.endswith("-v0") for i in env_ids()[2:])
    assert legacy_ids() == ["AmosWD06-v0", "AmosWD08-v0"]
    assert gym.spec("AmosWD06-v0").kwargs["reward_version"] == 0
    assert gym.make("AmosWD08-v1").unwrapped.scenario.reward_version == 1
    for bad in (2, -1, True, "1", 1.5):
        with pytest.raises(ValueError, match="reward_version must be one of"):
            gym.make("AmosWD06-v1", reward_version=bad)


def _episode(env_id: str, pattern: str | None, steps: int = 150, seed: int = 0, **kw):
    env = gym.make(env_id, **kw)
    obs, _ = env.reset(seed=seed)
    pol = LocomotionPolicy(env.unwrapped.rows.robot.name, pattern=pattern) if pattern else None
    stand = StandPolicy(env)
    out = []
    for _ in range(steps):
        a, _ = (pol or stand).predict(obs)
        obs, reward, term, trunc, info = env.step(a)
        out.append((reward, info))
        assert not (term or trunc)
    env.close()
    return out


@pytest.mark.parametrize("env_id", ["AmosWD06-v0", "AmosWD08-v1"])
def test_reward_is_the_sum_of_its_named_terms(env_id: str) -> None:
    for reward, info in _episode(env_id, "turn_left", command="turn_left"):
        terms = ("reward_linear", "reward_yaw", "reward_ctrl", "reward_contact")
        assert reward == info[terms[0]] + info[terms[1]] + info[terms[2]] + info[terms[3]]
        assert sorted(k for k in info if k.startswith("reward_")) == sorted(terms)


def test_v1_terms_follow_the_spec() -> None:
    """reward_linear = w_lin k_lin P, reward_yaw = w_yaw k_yaw P, P the motion gate (forward)."""
    b = np.exp(-(0.06**2) / 0.05**2)  # standing still's joint kernel under `forward`
    for _, info in _episode("AmosWD06-v1", "forward"):
        k = info["tracking_linear"] * info["tracking_yaw"]
        p = info["tracking_gate"]
        assert p == pytest.approx(min(max((k - b) / (1 - b), 0.0), 1.0), abs=1e-12)
        assert info["reward_linear"] == pytest.approx(info["tracking_linear"] * p, abs=1e-15)
        assert info["reward_yaw"] == pytest.approx(0.5 * info["tracking_yaw"] * p, abs=1e-15)
    stand = _episode("AmosWD06-v1", None, steps=60)  # the start posture held
    gate = np.array([float(info["tracking_gate"]) for _, info in stand])
    assert gate.max() < 0.02  # the trunk's settling after the reset noise: a creep of mm
    assert all(info["stepping"] == 0.0 for _, info in stand)


@pytest.mark.parametrize("robot", ROBOTS)
def test_v1_stepping_measure_of_the_marching_gait(robot: str) -> None:
    """Under `marching` the gate is the stepping measure: every leg steps twice within 3 s."""
    ep = _episode(f"Amos{robot.upper()}-v1", "marching", steps=250, command="marching")
    s = np.array([float(info["stepping"]) for _, info in ep])
    assert s[0] == 0.0
    assert s[75:].min() == 1.0  # after the first 3 s
    assert all(info["tracking_gate"] == info["stepping"] for _, info in ep)


@pytest.mark.parametrize("robot", ROBOTS)
def test_v1_standing_and_the_zero_action_never_step(robot: str) -> None:
    """The zero action's one settling lift after reset is no step (one, not two, in 3 s)."""
    env_id = f"Amos{robot.upper()}-v1"
    for seed in range(4):
        for pattern in (None, "zero"):
            env = gym.make(env_id, command="marching")
            obs, _ = env.reset(seed=seed)
            stand = StandPolicy(env)
            for _ in range(150):
                a = stand.predict(obs)[0] if pattern is None else np.zeros(len(stand.action))
                obs, _, _, _, info = env.step(a)
                assert info["stepping"] == 0.0 and info["reward_linear"] == 0.0
            env.close()


def test_stepping_arguments_are_validated() -> None:
    for name in ("min_swing", "stepping_window"):
        for bad in (0.0, -1.0, float("nan"), "2"):
            with pytest.raises(ValueError, match=f"{name} must be a finite number of seconds"):
                gym.make("AmosWD06-v1", **{name: bad})


def test_v0_is_the_old_formula() -> None:
    """reward_linear = exp(-|v - v_cmd|^2 / 0.05^2), reward_yaw = 0.5 exp(-(w - w_cmd)^2 /
    0.35^2), v and w the means of the last 25 steps' velocities (fewer at the start)."""
    ep = _episode("AmosWD06-v0", "forward", steps=100)
    vel = np.array([[i["forward_velocity"], i["lateral_velocity"], i["yaw_rate"]] for _, i in ep])
    vel = vel.reshape(len(ep), 3)
    for t, (_, info) in enumerate(ep):
        v = vel[max(0, t - 24) : t + 1].mean(axis=0)
        lin = np.exp(-((v[0] - 0.06) ** 2 + v[1] ** 2) / 0.05**2)
        yaw = 0.5 * np.exp(-(v[2] ** 2) / 0.35**2)
        assert info["reward_linear"] == pytest.approx(lin, rel=1e-12)
        assert info["reward_yaw"] == pytest.approx(yaw, rel=1e-12)
        assert "tracking_gate" not in info


def test_v0_returns_are_the_old_ones() -> None:
    """The -v0 returns of before v1 (WD06, forward, 10 s, seeds 0 and 1), to 1e-9: the paper's
    forward gait 290.8, the zero action 183.0 (docs/changelog.md)."""
    r = returns(seeds=(0, 1), version=0, behaviours=("forward", "backward", "zero"))
    assert r["forward"] == pytest.approx(V0_FORWARD, rel=1e-9)
    assert r["backward"] == pytest.approx(V0_BACKWARD, rel=1e-9)
    assert r["zero"] == pytest.approx(V0_ZERO, rel=1e-9)
    # reward_version=0 on the -v1 id is the -v0 id
    a = _episode("AmosWD08-v0", "lar", steps=40, command="lar")
    b = _episode("AmosWD08-v1", "lar", steps=40, command="lar", reward_version=0)
    assert [x[0] for x in a] == [x[0] for x in b]


# measured on main before reward v1 (commit 0957627), `returns(seeds=(0, 1), version=0, ...)`
V0_FORWARD = 290.8062574266164
V0_BACKWARD = 108.2665103906339
V0_ZERO = 183.00628169291178


def test_v0_default_window_scores_walking_at_the_command_highest() -> None:
    r = returns(1.0, seeds=(0,), version=0, behaviours=("forward", "backward", "zero", "marching"))
    assert r["forward"] > 1.4 * r["zero"] > 1.4 * r["backward"]
    assert r["zero"] > r["marching"]


def test_v0_per_step_tracking_scored_standing_above_walking() -> None:
    """Why the window exists: without it, a learner of the return learns to stand."""
    r = returns(0.0, seeds=(0,), version=0, behaviours=("forward", "zero"))
    assert r["zero"] > r["forward"]


def test_velocity_window_is_validated() -> None:
    with pytest.raises(ValueError, match="velocity_window must be >= 0"):
        gym.make("AmosWD06-v1", velocity_window=-1.0)
