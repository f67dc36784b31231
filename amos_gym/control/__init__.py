"""Policies that run the paper's controllers in the amos-gym environments."""

from amos_gym.control.policies import (
    LocomotionPolicy,
    SensorDrivenPolicy,
    default_observation_structure,
    load_params,
)

__all__ = [
    "LocomotionPolicy",
    "SensorDrivenPolicy",
    "default_observation_structure",
    "load_params",
]
