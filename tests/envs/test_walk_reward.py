"""The walking reward ranks behaviours as the task means: walking at the command beats
standing still, which beats walking the wrong way (the velocity window, AmosWalkEnv)."""

from __future__ import annotations

import gymnasium as gym
import pytest

import amos_gym  # noqa: F401
from amos_gym.experiments.reward_window import returns


def test_default_window_scores_walking_at_the_command_highest() -> None:
    r = returns(1.0, seeds=(0,))
    assert r["forward"] > 1.4 * r["stand"] > 1.4 * r["backward"]
    assert r["stand"] > r["marching"]


def test_per_step_tracking_scored_standing_above_walking() -> None:
    """Why the window exists: without it, a learner of the return learns to stand."""
    r = returns(0.0, seeds=(0,))
    assert r["stand"] > r["forward"]


def test_velocity_window_is_validated() -> None:
    with pytest.raises(ValueError, match="velocity_window must be >= 0"):
        gym.make("AmosWD06-v0", velocity_window=-1.0)
