"""Hyperparameters in the RL Zoo's YAML format, so that ``rl_zoo3`` reads the same files.

A file maps env ids to settings (``configs/rl/ppo.yml``)::

    AmosWD06-v1:
      n_timesteps: !!float 1e5
      policy: MlpPolicy
      n_envs: 4
      normalize: true
      env_wrapper:
        - amos_gym.bench.residual.ResidualWrapper: {controller: forward, scale: 0.3}
      learning_rate: lin_3e-4
      policy_kwargs: "dict(net_arch=[64, 64])"
      ...every other key is an argument of the algorithm's constructor.

The benchmark trains on the batched vector env (:func:`amos_gym.envs.sb3.make_sb3_vec_env`,
``n_envs`` rows), each ``env_wrapper`` in its vector form (:meth:`Hyperparams.vector_wrappers`).
:func:`scale_to_envs` changes ``n_envs`` while keeping what an env step budget buys: PPO's
rollout (``n_steps * n_envs``) and an off-policy algorithm's updates per transition.

As in the zoo: ``normalize`` is a bool or ``"dict(norm_obs=..., norm_reward=...)"``;
``env_wrapper`` a class path or a list of ``{path: kwargs}``; ``policy_kwargs`` a Python
``dict(...)`` string (evaluated with ``dict`` and ``nn`` = ``torch.nn`` only); a value
``lin_X`` is a linear schedule from X to 0. The zoo reads these with
``python -m rl_zoo3.train --algo ppo --env AmosWD06-v1 --gym-packages amos_gym
--conf-file configs/rl/ppo.yml``.
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

#: Algorithms of the benchmark (SB3 class names by key).
ALGOS = {"ppo": "PPO", "sac": "SAC", "td3": "TD3", "a2c": "A2C"}
#: Keys this module interprets; every other key goes to the algorithm's constructor.
ZOO_KEYS = ("n_timesteps", "policy", "n_envs", "normalize", "env_wrapper", "policy_kwargs")


@dataclass
class Hyperparams:
    """One env's section of a zoo file, parsed."""

    algo: str
    env_id: str
    n_timesteps: int
    policy: str = "MlpPolicy"
    n_envs: int = 1
    normalize: dict[str, Any] | None = None  # VecNormalize kwargs, None: no normalisation
    wrappers: list[tuple[str, dict[str, Any]]] = field(default_factory=list)
    kwargs: dict[str, Any] = field(default_factory=dict)  # the algorithm's constructor
    raw: dict[str, Any] = field(default_factory=dict)  # the section as written

    def algo_class(self) -> type:
        import stable_baselines3 as sb3

        return getattr(sb3, ALGOS[self.algo])

    def wrapper(self) -> Callable[[Any], Any] | None:
        """The env wrapper chain as one callable (None without wrappers)."""
        if not self.wrappers:
            return None
        chain = [(_import(path), kw) for path, kw in self.wrappers]

        def wrap(env: Any) -> Any:
            for cls, kw in chain:
                env = cls(env, **kw)
            return env

        return wrap

    def vector_wrappers(self) -> list[Callable[[Any], Any]]:
        """The env wrapper chain for a Gymnasium vector env: each wrapper class's
        ``vector_form`` (e.g. :class:`~amos_gym.bench.residual.ResidualVectorWrapper`) with its
        arguments, in order; ValueError names a wrapper that has none."""
        out = []
        for path, kw in self.wrappers:
            form = getattr(_import(path), "vector_form", None)
            if form is None:
                raise ValueError(
                    f"env_wrapper {path!r} has no vector form (a 'vector_form' class attribute); "
                    "the benchmark trains on a vector env"
                )
            out.append(lambda venv, form=form, kw=kw: form(venv, **kw))
        return out


#: SB3's defaults of the keys :func:`scale_to_envs` rescales.
_DEFAULTS = {
    "ppo": {"n_steps": 2048},
    "a2c": {"n_steps": 5},
    "sac": {"train_freq": 1, "gradient_steps": 1},
    "td3": {"train_freq": 1, "gradient_steps": 1},
}


def scale_to_envs(hp: Hyperparams, n_envs: int) -> Hyperparams:
    """``hp`` on ``n_envs`` envs, sized so that a budget of env steps (transitions) trains the
    same way: PPO / A2C keep their rollout ``n_steps * n_envs`` (``n_steps`` divided), SAC /
    TD3 their gradient steps per transition, ``gradient_steps / (train_freq * n_envs)`` (one
    ``env.step`` is ``n_envs`` transitions; ``gradient_steps`` is multiplied, or else
    ``train_freq`` divided). ValueError when that takes a fraction (a rollout not divisible by
    ``n_envs``) or ``train_freq`` counts episodes."""
    where = f"{hp.algo} hyperparameters for {hp.env_id}"
    if not isinstance(n_envs, int) or n_envs < 1:
        raise ValueError(f"{where}: n_envs must be a positive integer, got {n_envs!r}")
    old = hp.n_envs
    if n_envs == old:
        return hp
    defaults = _DEFAULTS.get(hp.algo, {})
    new: dict[str, Any] = {}
    if "n_steps" in defaults:
        n_steps = int(hp.kwargs.get("n_steps", defaults["n_steps"]))
        rollout = n_steps * old
        if rollout % n_envs:
            raise ValueError(
                f"{where}: the rollout of {rollout} steps ({n_steps} x {old} envs) is not "
                f"divisible by n_envs={n_envs}"
            )
        new["n_steps"] = rollout // n_envs
    if "gradient_steps" in defaults:
        freq = hp.kwargs.get("train_freq", defaults["train_freq"])
        if isinstance(freq, list | tuple):
            if len(freq) != 2 or freq[1] != "step":
                raise ValueError(f"{where}: train_freq {freq!r} counts episodes; only "
                                 "train_freq in steps scales with n_envs")  # fmt: skip
            freq = freq[0]
        freq, grad = int(freq), int(hp.kwargs.get("gradient_steps", defaults["gradient_steps"]))
        if grad >= 0:  # -1: one gradient step per transition already
            if (grad * n_envs) % old == 0:
                new["gradient_steps"], new["train_freq"] = grad * n_envs // old, freq
            elif (freq * old) % n_envs == 0:
                new["gradient_steps"], new["train_freq"] = grad, freq * old // n_envs
            else:
                raise ValueError(
                    f"{where}: {grad} gradient steps per {freq} env steps of {old} envs is no "
                    f"whole number of gradient steps or env steps with n_envs={n_envs}"
                )
    raw = {**hp.raw, **new, "n_envs": n_envs}
    return dataclasses.replace(hp, n_envs=n_envs, kwargs={**hp.kwargs, **new}, raw=raw)


def _import(path: str) -> Any:
    mod, _, name = path.rpartition(".")
    try:
        return getattr(importlib.import_module(mod), name)
    except (ImportError, AttributeError, ValueError):
        raise ValueError(f"env_wrapper: cannot import {path!r}") from None


def _eval_dict(text: str, where: str) -> dict[str, Any]:
    import torch.nn as nn

    try:
        value = eval(text, {"__builtins__": {}}, {"dict": dict, "nn": nn})
    except Exception as e:  # a config typo: say where
        raise ValueError(f"{where}: cannot read {text!r} ({e})") from None
    if not isinstance(value, dict):
        raise ValueError(f"{where}: expected dict(...), got {text!r}")
    return value


def _schedule(value: Any) -> Any:
    if isinstance(value, str) and value.startswith("lin_"):
        start = float(value[4:])
        return lambda progress: progress * start  # progress: 1 -> 0
    return value


def parse(section: Mapping[str, Any], algo: str, env_id: str) -> Hyperparams:
    """A zoo section -> :class:`Hyperparams`; ValueError names the bad key."""
    if algo not in ALGOS:
        raise ValueError(f"unknown algorithm {algo!r}; use one of {', '.join(ALGOS)}")
    where = f"{algo} hyperparameters for {env_id}"
    if not isinstance(section, Mapping):
        raise ValueError(f"{where}: must be a mapping, got {section!r}")
    s = dict(section)
    if "n_timesteps" not in s:
        raise ValueError(f"{where}: n_timesteps is missing")
    norm = s.get("normalize", False)
    if isinstance(norm, str):
        norm = _eval_dict(norm, f"{where}: normalize")
    elif norm is True:
        norm = {}
    elif norm is False:
        norm = None
    else:
        raise ValueError(f"{where}: normalize must be a bool or a dict(...) string")
    wr = s.get("env_wrapper") or []
    wr = [wr] if isinstance(wr, str | Mapping) else list(wr)
    wrappers = []
    for w in wr:
        if isinstance(w, str):
            wrappers.append((w, {}))
        elif isinstance(w, Mapping) and len(w) == 1:
            ((path, kw),) = w.items()
            wrappers.append((str(path), dict(kw or {})))
        else:
            raise ValueError(f"{where}: env_wrapper entries are a path or {{path: kwargs}}")
    kwargs = {k: _schedule(v) for k, v in s.items() if k not in ZOO_KEYS}
    if "policy_kwargs" in s:
        pk = s["policy_kwargs"]
        kwargs["policy_kwargs"] = _eval_dict(pk, f"{where}: policy_kwargs") if isinstance(
            pk, str) else dict(pk)  # fmt: skip
    n_envs = s.get("n_envs", 1)
    if not isinstance(n_envs, int) or n_envs < 1:
        raise ValueError(f"{where}: n_envs must be a positive integer, got {n_envs!r}")
    return Hyperparams(
        algo=algo,
        env_id=env_id,
        n_timesteps=int(float(s["n_timesteps"])),
        policy=str(s.get("policy", "MlpPolicy")),
        n_envs=n_envs,
        normalize=norm,
        wrappers=wrappers,
        kwargs=kwargs,
        raw=s,
    )


def load(path: str | Path, algo: str, env_id: str) -> Hyperparams:
    """The ``env_id`` section of the zoo file ``path`` for ``algo``."""
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"hyperparameter file {str(path)!r} not found")
    data = yaml.load(p.read_text(), Loader=yaml.SafeLoader)  # anchors and !!float are safe
    if not isinstance(data, Mapping) or env_id not in data:
        have = ", ".join(data) if isinstance(data, Mapping) else "nothing"
        raise ValueError(f"{path}: no section for {env_id!r} (it has {have})")
    return parse(data[env_id], algo, env_id)
