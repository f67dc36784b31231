"""Policies that run the paper's controllers in the amos-gym environments."""

from amos_gym.control.persistence import PersistentTurnPolicy
from amos_gym.control.policies import (
    LocomotionPolicy,
    SensorDrivenPolicy,
    default_observation_structure,
    load_params,
)
from amos_gym.control.stand import StandPolicy

__all__ = [
    "LocomotionPolicy",
    "PersistentTurnPolicy",
    "SensorDrivenPolicy",
    "StandPolicy",
    "default_observation_structure",
    "load_params",
]
