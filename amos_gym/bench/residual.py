"""Residual control: a learned, bounded correction on top of the paper's neural controller.

The action sent to the robot is ``clip(u + scale * a, -1, 1)``, where ``u`` is the neural
controller's motor output for the current observation and ``a`` in ``[-1, 1]`` is the learned
policy's action. The learned policy observes the env's observation followed by ``u`` (which
carries the CPG's phase, absent from the env's observation). With ``a = 0`` the robot runs the
paper's controller unchanged.

- :class:`ResidualWrapper` is the training env (a Gymnasium wrapper, usable from an RL Zoo
  ``env_wrapper`` entry);
- :class:`ResidualPolicy` is the same composition over a batch of rows, for
  :func:`amos_gym.rollout.evaluate_policy`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.control import LocomotionPolicy, SensorDrivenPolicy
from amos_gym.neural.patterns import PATTERNS

#: Default bound of the learned correction, in motor-neuron units (the action range is [-1, 1]).
SCALE = 0.3


def make_controller(
    robot: str, controller: str, structure: Mapping[str, slice], params: Any = None
) -> LocomotionPolicy | SensorDrivenPolicy:
    """The paper's controller as a policy: ``"sensor"`` (Fig. 28) or a Table 1 pattern.
    ``params``: None (the paper's), a ParameterSet, or a params / ``best.json`` file."""
    if isinstance(params, str) and params.endswith("best.json"):
        cls = SensorDrivenPolicy if controller == "sensor" else LocomotionPolicy
        kw = {"observation_structure": structure} if controller == "sensor" else {}
        if controller != "sensor":
            kw["pattern"] = controller
        return cls.from_best(params, **kw)
    if controller == "sensor":
        return SensorDrivenPolicy(robot, params=params, observation_structure=structure)
    if controller not in PATTERNS:
        raise ValueError(
            f"unknown controller {controller!r}; use 'sensor' or a Table 1 pattern: "
            f"{', '.join(PATTERNS)}"
        )
    return LocomotionPolicy(robot, pattern=controller, params=params)


def _check_scale(scale: float) -> float:
    scale = float(scale)
    if not (np.isfinite(scale) and 0.0 < scale <= 2.0):
        raise ValueError(f"residual scale must be in (0, 2], got {scale!r}")
    return scale


def compose(u: np.ndarray, a: np.ndarray, scale: float) -> np.ndarray:
    """The robot's action: ``clip(u + scale * clip(a, -1, 1), -1, 1)``."""
    return np.clip(u + scale * np.clip(a, -1.0, 1.0), -1.0, 1.0)


class ResidualWrapper(gym.Wrapper):
    """An amos-gym env whose action is a correction of the paper's controller (module docstring).

    Args:
        env: an amos-gym env (``gym.make("AmosWD06-v0")``, ...).
        controller: ``"sensor"`` or a Table 1 pattern (``"forward"``).
        scale: bound of the correction (motor-neuron units), in (0, 2].
        params: the controller's parameters (None: the paper's; a params or best.json path).

    Observation: ``Box`` of the env's observation followed by the controller's n motor outputs
    (bounds [-1, 1]). Action: ``Box(-1, 1, (n,))``, the same shape as the env's.
    """

    def __init__(
        self, env: gym.Env, controller: str = "forward", scale: float = SCALE, params: Any = None
    ) -> None:
        super().__init__(env)
        u = env.unwrapped
        self.scale = _check_scale(scale)
        self.controller_name = controller
        self.controller = make_controller(u.robot.name, controller, u.observation_structure, params)
        n = env.action_space.shape[0]
        if len(self.controller.motor_names) != n:
            raise ValueError(
                f"the controller drives {len(self.controller.motor_names)} motors, the env "
                f"takes {n} actions (drive_tail is not supported)"
            )
        lo = np.concatenate([env.observation_space.low, -np.ones(n)]).astype(np.float32)
        hi = np.concatenate([env.observation_space.high, np.ones(n)]).astype(np.float32)
        self.observation_space = gym.spaces.Box(lo, hi, dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (n,), dtype=np.float32)
        self._u = np.zeros(n)

    def _observe(self, obs: np.ndarray) -> np.ndarray:
        self._u = self.controller.predict(obs, deterministic=True)[0]
        return np.concatenate([obs, self._u]).astype(np.float32)

    def reset(self, **kwargs: Any):
        obs, info = self.env.reset(**kwargs)
        self.controller.reset()
        return self._observe(obs), info

    def step(self, action: np.ndarray):
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action must have shape {self.action_space.shape}, got {a.shape}")
        obs, r, term, trunc, info = self.env.step(compose(self._u, a, self.scale))
        return self._observe(obs), r, term, trunc, info


class ResidualPolicy:
    """:class:`ResidualWrapper`'s composition over a batch: the controller and the learned
    policy (``predict(x, deterministic)`` on (n, obs + motors) rows, e.g. an SB3 model with
    :class:`~amos_gym.bench.agents.Normalized` inputs) for every row at once."""

    def __init__(self, controller: LocomotionPolicy | SensorDrivenPolicy, learned: Any,
                 scale: float = SCALE) -> None:  # fmt: skip
        self.controller, self.learned, self.scale = controller, learned, _check_scale(scale)

    def reset(self) -> None:
        self.controller.reset()

    def predict(self, observation: np.ndarray, deterministic: bool = True):
        u = self.controller.predict(observation, deterministic=True)[0]
        x = np.concatenate([observation, u], axis=1).astype(np.float32)
        a = self.learned.predict(x, deterministic=deterministic)[0]
        return compose(u, np.asarray(a, dtype=np.float64), self.scale), None
