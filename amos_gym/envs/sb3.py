"""Stable-Baselines3 on a Gymnasium ``VectorEnv``: :class:`SB3VecEnv`.

SB3 (2.x) trains on its own ``VecEnv`` interface and ships no adapter for Gymnasium vector
envs; this is that adapter, for any ``VectorEnv`` in ``SAME_STEP`` autoreset mode (SB3 resets a
finished env in the same step and keeps the last observation in
``infos[i]["terminal_observation"]``). ``make_sb3_vec_env(id, n)`` builds one from an amos-gym id
(the batched env, ``vectorization_mode="vector_entry_point"``), optionally behind Gymnasium
vector wrappers and seeded as SB3's ``make_vec_env`` seeds (env i: ``seed + i``):

    from stable_baselines3 import PPO
    from amos_gym.envs.sb3 import make_sb3_vec_env

    model = PPO("MlpPolicy", make_sb3_vec_env("AmosWD06-v1", num_envs=8), seed=0)

Requires the ``rl`` extra (``pip install -e .[rl]``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices


def _split(info: dict[str, Any], n: int) -> list[dict[str, Any]]:
    """Gymnasium's vector info (arrays with ``_key`` masks) -> one dict per env."""
    out: list[dict[str, Any]] = [{} for _ in range(n)]
    for key, v in info.items():
        if key.startswith("_") or key in ("final_obs", "final_info"):
            continue
        mask = info.get(f"_{key}", np.ones(n, dtype=bool))
        for i in np.flatnonzero(mask).tolist():
            x = v[i]
            out[i][key] = x.item() if isinstance(x, np.generic) else x
    return out


class SB3VecEnv(VecEnv):
    """SB3's ``VecEnv`` over a Gymnasium ``VectorEnv`` in ``SAME_STEP`` autoreset mode."""

    def __init__(self, venv: VectorEnv) -> None:
        mode = venv.metadata.get("autoreset_mode")
        if mode != AutoresetMode.SAME_STEP:
            raise ValueError(
                f"SB3VecEnv needs a vector env with autoreset_mode SAME_STEP, got {mode}"
            )
        self.venv = venv
        self.render_mode = getattr(venv, "render_mode", None)
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        seeds = None if all(s is None for s in self._seeds) else list(self._seeds)
        options = self._options[0] if self._options and self._options[0] else None
        obs, info = self.venv.reset(seed=seeds, options=options)
        self.reset_infos = _split(info, self.num_envs)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        obs, reward, term, trunc, info = self.venv.step(self._actions)
        infos = _split(info, self.num_envs)
        done = term | trunc
        if done.any():
            final_obs, final_info = info["final_obs"], info["final_info"]
            per_env = _split(final_info, self.num_envs)
            for i in np.flatnonzero(done).tolist():
                self.reset_infos[i] = infos[i]  # the new episode's reset info
                infos[i] = {**per_env[i], "terminal_observation": final_obs[i]}
                infos[i]["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
        return obs, reward.astype(np.float32), done, infos

    def close(self) -> None:
        self.venv.close()

    def get_images(self) -> list[np.ndarray | None]:
        frames = self.venv.render()
        return list(frames) if frames is not None else [None] * self.num_envs

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return [getattr(self.venv, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **kw: Any
    ) -> list[Any]:
        fn = getattr(self.venv, method_name)
        return [fn(*method_args, **kw) for _ in self._get_indices(indices)]

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        return [False for _ in self._get_indices(indices)]


def make_sb3_vec_env(
    env_id: str,
    num_envs: int = 8,
    seed: int | None = None,
    wrappers: Sequence[Callable[[VectorEnv], VectorEnv]] = (),
    **kwargs: Any,
) -> SB3VecEnv:
    """SB3's VecEnv on ``gym.make_vec(env_id, num_envs)`` (the batched amos-gym vector env, in
    SAME_STEP autoreset mode; ``kwargs`` are the vector env's and the task's), each of
    ``wrappers`` applied in order to the Gymnasium vector env. ``seed``: the first reset seeds
    env i with ``seed + i`` (as SB3's ``make_vec_env``; a model's ``seed=`` does the same)."""
    venv: VectorEnv = gym.make_vec(
        env_id,
        num_envs=num_envs,
        vectorization_mode="vector_entry_point",
        autoreset_mode="SameStep",
        **kwargs,
    )
    for wrap in wrappers:
        venv = wrap(venv)
    env = SB3VecEnv(venv)
    if seed is not None:
        env.seed(seed)
    return env
