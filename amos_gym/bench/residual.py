"""Residual control: a learned, bounded correction on top of the paper's neural controller.

The action sent to the robot is ``clip(u + scale * a, -1, 1)``, where ``u`` is the neural
controller's motor output for the current observation and ``a`` in ``[-1, 1]`` is the learned
policy's action. The learned policy observes the env's observation followed by ``u`` (which
carries the CPG's phase, absent from the env's observation). With ``a = 0`` the robot runs the
paper's controller unchanged.

- :class:`ResidualWrapper` is the training env (a Gymnasium wrapper, usable from an RL Zoo
  ``env_wrapper`` entry);
- :class:`ResidualVectorWrapper` is the same env over a Gymnasium vector env (the batched
  amos-gym env the benchmark trains on), with one batched controller serving every row; it
  gives the numbers of :class:`ResidualWrapper` on each row;
- :class:`ResidualPolicy` is the same composition over a batch of rows, for
  :func:`amos_gym.rollout.evaluate_policy`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv, VectorWrapper
from gymnasium.vector.utils import batch_space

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


def _observation_space(space: gym.spaces.Box, n: int) -> gym.spaces.Box:
    """The env's observation space followed by ``n`` motor outputs in [-1, 1] (float32)."""
    lo = np.concatenate([space.low, -np.ones(n)]).astype(np.float32)
    hi = np.concatenate([space.high, np.ones(n)]).astype(np.float32)
    return gym.spaces.Box(lo, hi, dtype=np.float32)


def _controller(unwrapped: Any, controller: str, params: Any, n: int) -> Any:
    """The controller of an (unwrapped) single or vector env, checked against its ``n`` actions."""
    robot = unwrapped.robot.name if hasattr(unwrapped, "robot") else unwrapped.rows.robot.name
    ctrl = make_controller(robot, controller, unwrapped.observation_structure, params)
    if len(ctrl.motor_names) != n:
        raise ValueError(
            f"the controller drives {len(ctrl.motor_names)} motors, the env takes {n} actions "
            "(drive_tail is not supported)"
        )
    return ctrl


class ResidualWrapper(gym.Wrapper):
    """An amos-gym env whose action is a correction of the paper's controller (module docstring).

    Args:
        env: an amos-gym env (``gym.make("AmosWD06-v1")``, ...).
        controller: ``"sensor"`` or a Table 1 pattern (``"forward"``).
        scale: bound of the correction (motor-neuron units), in (0, 2].
        params: the controller's parameters (None: the paper's; a params or best.json path).

    Observation: ``Box`` of the env's observation followed by the controller's n motor outputs
    (bounds [-1, 1]). Action: ``Box(-1, 1, (n,))``, the same shape as the env's.
    """

    #: the same wrapper over a vector env (set below)
    vector_form: ClassVar[type[VectorWrapper]]

    def __init__(
        self, env: gym.Env, controller: str = "forward", scale: float = SCALE, params: Any = None
    ) -> None:
        super().__init__(env)
        self.scale = _check_scale(scale)
        self.controller_name = controller
        n = env.action_space.shape[0]
        self.controller = _controller(env.unwrapped, controller, params, n)
        self.observation_space = _observation_space(env.observation_space, n)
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


class ResidualVectorWrapper(VectorWrapper):
    """:class:`ResidualWrapper` over a vector env: one batched controller, a row per env.

    A Gymnasium ``VectorWrapper`` (not an SB3 ``VecEnvWrapper``): it sits on the batched env,
    under :class:`~amos_gym.envs.sb3.SB3VecEnv`, so it sees each row's final observation
    (``info["final_obs"]``, SAME_STEP) or its reset step (NEXT_STEP) in Gymnasium's own terms,
    and it serves any Gymnasium vector pipeline, not only SB3's. Row i's observations, rewards
    and the actions sent equal those of ``ResidualWrapper`` on env i with the same seeds:
    a row whose episode ends takes one controller step on its final observation (the wrapper's
    last ``_observe``), restarts its controller row from rest and steps it on the new episode's
    first observation, while the other rows' controller state is left as it was.

    Arguments as for :class:`ResidualWrapper`; ``env`` is a vector env of an amos-gym id
    (``gym.make_vec("AmosWD06-v1", num_envs=n)``). :attr:`sent` holds the last actions sent.
    """

    def __init__(
        self, env: VectorEnv, controller: str = "forward", scale: float = SCALE, params: Any = None
    ) -> None:
        super().__init__(env)
        self.scale = _check_scale(scale)
        self.controller_name = controller
        m, n = env.single_action_space.shape[0], env.num_envs
        self.controller = _controller(env.unwrapped, controller, params, m)
        # one controller row per env from the start (a masked reset keeps the other rows)
        self.controller.predict(np.zeros((n, env.single_observation_space.shape[0])))
        self.single_observation_space = _observation_space(env.single_observation_space, m)
        self.single_action_space = gym.spaces.Box(-1.0, 1.0, (m,), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)
        self._u = np.zeros((n, m))
        self._restart = np.zeros(n, dtype=bool)  # NEXT_STEP: rows the env resets next step
        self.sent: np.ndarray | None = None

    def _restarted(self, obs: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """The controller's outputs for ``rows`` restarted from rest on ``obs``; the other
        rows' state is kept (their outputs in the result are not used)."""
        policy = self.controller
        if rows.all():
            policy.reset()
            return policy.predict(obs)[0]
        runner = policy.controller.runner
        state = runner.o.copy()
        policy.controller.reset_rows(rows)
        u = policy.predict(obs)[0]
        runner.o[~rows] = state[~rows]
        return u

    def _observe(self, obs: np.ndarray) -> np.ndarray:
        return np.concatenate([obs, self._u], axis=1).astype(np.float32)

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        mask = (options or {}).get("reset_mask")
        rows = np.ones(self.num_envs, dtype=bool) if mask is None else np.asarray(mask, bool)
        self._u[rows] = self._restarted(obs, rows)[rows]
        self._restart[rows] = False
        return self._observe(obs), info

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions must have shape {self.action_space.shape}, got {a.shape}")
        self.sent = compose(self._u, a, self.scale)
        obs, reward, term, trunc, info = self.env.step(self.sent)
        ended = term | trunc
        mode = self.env.metadata.get("autoreset_mode")
        policy = self.controller
        if mode == AutoresetMode.NEXT_STEP:
            if self._restart.any():  # these rows' obs start a new episode
                policy.controller.reset_rows(self._restart)
            u = policy.predict(obs)[0]
            self._restart = ended.copy()
        elif mode == AutoresetMode.SAME_STEP and ended.any():
            idx = np.flatnonzero(ended)
            final = obs.copy()
            final[idx] = np.stack([info["final_obs"][i] for i in idx.tolist()])
            u = policy.predict(final)[0]  # the ended rows' last step, on their final obs
            final_obs = info["final_obs"].copy()
            for i in idx.tolist():
                final_obs[i] = np.concatenate([final[i], u[i]]).astype(np.float32)
            info = {**info, "final_obs": final_obs}
            u[idx] = self._restarted(obs, ended)[idx]
        else:
            u = policy.predict(obs)[0]
        self._u = u
        return self._observe(obs), reward, term, trunc, info


#: The vector form of the wrapper (see :meth:`amos_gym.bench.zoo.Hyperparams.vector_wrappers`).
ResidualWrapper.vector_form = ResidualVectorWrapper


class ResidualPolicy:
    """:class:`ResidualWrapper`'s composition over a batch: the controller and the learned
    policy (``predict(x, deterministic)`` on (n, obs + motors) rows, e.g. an SB3 model with
    :class:`~amos_gym.bench.agents.Normalized` inputs) for every row at once."""

    def __init__(self, controller: LocomotionPolicy | SensorDrivenPolicy, learned: Any,
                 scale: float = SCALE) -> None:  # fmt: skip
        self.controller, self.learned, self.scale = controller, learned, _check_scale(scale)

    def reset(self) -> None:
        self.controller.reset()

    def reset_phases(self, seeds: Sequence[int | None]) -> None:
        """The controller's rows at seeded CPG phases (``LocomotionPolicy.reset_phases``)."""
        self.controller.reset_phases(seeds)

    def predict(self, observation: np.ndarray, deterministic: bool = True):
        u = self.controller.predict(observation, deterministic=True)[0]
        x = np.concatenate([observation, u], axis=1).astype(np.float32)
        a = self.learned.predict(x, deterministic=deterministic)[0]
        return compose(u, np.asarray(a, dtype=np.float64), self.scale), None
