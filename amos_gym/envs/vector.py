"""A batched ``gymnasium.vector.VectorEnv`` for every amos-gym id, on the envs' own step.

``gym.make_vec("AmosWD06-v1", num_envs=N)`` returns an :class:`AmosVectorEnv`: N rows of one
:class:`~amos_gym.envs.core.Rows`, stepped together (physics on ``mujoco.batch.Batch``,
actuation and sensing batched), in one process. It follows Gymnasium's conventions and gives the
same numbers as ``gym.make_vec(..., vectorization_mode="sync")`` of the same id, seeds and
actions:

- autoreset: ``NEXT_STEP`` (default; the step after an episode ends resets that row, ignores its
  action and returns reward 0) or ``SAME_STEP`` (``info["final_obs"]`` and ``info["final_info"]``),
  set by ``autoreset_mode=`` and reported in ``metadata["autoreset_mode"]``;
- ``reset(seed=s)`` seeds row i with ``s + i`` (a list gives one seed per row; None keeps each
  row's generator), ``options={"reset_mask": mask}`` resets only some rows;
- info: a dict of arrays of length ``num_envs`` with a boolean mask ``_key`` per key;
- ``max_episode_steps`` truncates (``make_vec`` passes the registered limit);
- an argument that is neither the vector env's nor the task's raises
  :class:`~.arguments.UnknownArgumentError` naming it and listing the valid ones;
- ``render()``: a tuple of one ``rgb_array`` frame per row.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
from gymnasium.spaces import Box
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from amos_gym.envs.arguments import check_task_kwargs
from amos_gym.envs.base import AmosEnv
from amos_gym.envs.core import Info, Rows
from amos_gym.envs.escape import AmosEscapeEnv
from amos_gym.envs.obstacles import AmosObstaclesEnv
from amos_gym.envs.physics import default_threads
from amos_gym.envs.reflex import AmosReflexEnv
from amos_gym.envs.rough import AmosRoughEnv
from amos_gym.envs.scene import TRACK_CAMERA
from amos_gym.envs.walk import AmosWalkEnv

#: The vector env's own keyword arguments (the rest are the task's options).
_OWN = (
    "num_envs",
    "max_episode_steps",
    "autoreset_mode",
    "threads",
    "render_mode",
    "width",
    "height",
)


def _column(v: np.ndarray) -> np.ndarray:
    """A batched info value as Gymnasium's vector envs store it: numbers keep their dtype,
    strings and tuples become object arrays."""
    if v.ndim > 1:
        out = np.empty(len(v), dtype=object)
        out[:] = [tuple(x) for x in v.tolist()]
        return out
    if v.dtype.kind in "USO":
        return v.astype(object)
    return v


def _add(infos: dict[str, Any], info: Info, idx: np.ndarray, n: int) -> dict[str, Any]:
    """Merge the batched ``info`` of rows ``idx`` into the vector info ``infos``."""
    if not len(idx):
        return infos
    for key, v in info.items():
        col = _column(np.asarray(v))
        if key not in infos:
            infos[key] = np.zeros(n, dtype=col.dtype) if col.dtype != object else np.full(n, None)
            infos[f"_{key}"] = np.zeros(n, dtype=bool)
        infos[key][idx] = col
        infos[f"_{key}"][idx] = True
    return infos


class AmosVectorEnv(VectorEnv):
    """``num_envs`` episodes of one amos-gym task in one process (see the module docstring)."""

    env_class: type[AmosEnv] = AmosWalkEnv

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        threads: int | None = None,
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
        **kwargs: Any,
    ) -> None:
        if int(num_envs) < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        mode = AutoresetMode(autoreset_mode)
        if mode == AutoresetMode.DISABLED:
            raise ValueError("autoreset_mode DISABLED is not supported; use NEXT_STEP or SAME_STEP")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        check_task_kwargs(self.env_class.scenario_class, kwargs, type(self).__name__, _OWN)
        self.num_envs = int(num_envs)
        self.scenario = self.env_class.scenario_class(**kwargs)
        self.rows = Rows(
            self.scenario,
            self.num_envs,
            threads=threads or default_threads(),
            width=width,
            height=height,
        )
        self.autoreset_mode = mode
        self.max_episode_steps = None if max_episode_steps is None else int(max_episode_steps)
        self.render_mode = render_mode
        self._size = (int(height), int(width))
        self._renderer: mujoco.Renderer | None = None
        self.metadata = {
            "autoreset_mode": mode,
            "render_modes": ["rgb_array"],
            "render_fps": round(1.0 / self.rows.dt),
        }
        s = self.rows.sensing
        self.single_observation_space = Box(s.obs_low, s.obs_high, dtype=np.float64)
        n_act = self.rows.actuation.n
        self.single_action_space = Box(-1.0, 1.0, shape=(n_act,), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._seeded = np.zeros(self.num_envs, dtype=bool)
        self._done = np.zeros(self.num_envs, dtype=bool)  # rows to autoreset (NEXT_STEP)
        self._obs = np.zeros(self.observation_space.shape)
        self._all = np.arange(self.num_envs)

    @property
    def dt(self) -> float:
        return self.rows.dt

    @property
    def observation_structure(self) -> dict[str, slice]:
        return self.rows.observation_structure

    # ---------------------------------------------------------------------------- reset
    def _rngs(self, idx: np.ndarray, seeds: list[int | None]) -> list[np.random.Generator]:
        out = []
        for row, seed in zip(idx.tolist(), seeds, strict=True):
            if seed is not None or not self._seeded[row]:
                self.rows.rngs[row] = seeding.np_random(seed)[0]
                self._seeded[row] = True
            out.append(self.rows.rngs[row])
        return out

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed if isinstance(seed, int | np.integer) else None)
        n = self.num_envs
        if seed is None:
            seeds: list[int | None] = [None] * n
        elif isinstance(seed, int | np.integer):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"got {len(seeds)} seeds for num_envs={n}")
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is None:
            idx = self._all
        else:
            mask = np.asarray(mask)
            if mask.shape != (n,) or mask.dtype != np.bool_ or not mask.any():
                raise ValueError(
                    f"options['reset_mask'] must be a bool array of shape ({n},) with a True"
                )
            idx = np.flatnonzero(mask)
        rngs = self._rngs(idx, [seeds[i] for i in idx.tolist()])
        obs, info = self.rows.reset(idx, rngs, [options] * len(idx))
        self._obs[idx] = obs
        self._done[idx] = False
        return self._obs.copy(), _add({}, info, idx, n)

    # ----------------------------------------------------------------------------- step
    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        n = self.num_envs
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions have shape {a.shape}, expected {self.action_space.shape}")
        reward = np.zeros(n)
        term = np.zeros(n, dtype=bool)
        trunc = np.zeros(n, dtype=bool)
        infos: dict[str, Any] = {}
        rst = np.flatnonzero(self._done)
        live = np.flatnonzero(~self._done)
        if len(rst):  # NEXT_STEP: these rows reset instead of stepping
            obs, info = self.rows.reset(rst, [self.rows.rngs[row] for row in rst.tolist()])
            self._obs[rst] = obs
            self._done[rst] = False
            _add(infos, info, rst, n)
        if len(live):
            obs, step_reward, te, tr, info = self.rows.step(live, a[live])
            if self.max_episode_steps is not None:
                tr = tr | (self.rows.steps[live] >= self.max_episode_steps)
            self._obs[live], reward[live], term[live], trunc[live] = obs, step_reward, te, tr
            ended = live[te | tr]
            if self.autoreset_mode == AutoresetMode.SAME_STEP and len(ended):
                final_obs = np.full(n, None)
                final_obs[ended] = list(self._obs[ended].copy())
                sel = te | tr
                final = _add({}, {k: np.asarray(v)[sel] for k, v in info.items()}, ended, n)
                infos["final_obs"], infos["_final_obs"] = final_obs, np.isin(self._all, ended)
                infos["final_info"], infos["_final_info"] = final, np.isin(self._all, ended)
                obs2, info2 = self.rows.reset(
                    ended, [self.rows.rngs[row] for row in ended.tolist()]
                )
                self._obs[ended] = obs2
                keep = ~sel
                _add(infos, {k: np.asarray(v)[keep] for k, v in info.items()}, live[keep], n)
                _add(infos, info2, ended, n)
            else:
                _add(infos, info, live, n)
                self._done[live] = te | tr
        return self._obs.copy(), reward, term, trunc, infos

    # --------------------------------------------------------------------------- render
    def render(self) -> tuple[np.ndarray, ...] | None:
        if self.render_mode is None:
            return None
        if self._renderer is None:
            h, w = self._size
            self._renderer = mujoco.Renderer(self.rows.model, height=h, width=w)
            self._vopt = mujoco.MjvOption()
            self._vopt.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False
        frames = []
        for d in self.rows.datas:
            self._renderer.update_scene(d, camera=TRACK_CAMERA, scene_option=self._vopt)
            frames.append(self._renderer.render().copy())
        return tuple(frames)

    def close_extras(self, **kwargs: Any) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        self.rows.close()


class AmosObstaclesVectorEnv(AmosVectorEnv):
    env_class = AmosObstaclesEnv


class AmosEscapeVectorEnv(AmosVectorEnv):
    env_class = AmosEscapeEnv


class AmosReflexVectorEnv(AmosVectorEnv):
    env_class = AmosReflexEnv


class AmosRoughVectorEnv(AmosVectorEnv):
    env_class = AmosRoughEnv
