"""The constructor arguments of every amos-gym id, and the one check of them.

:func:`check_env_kwargs` is what ``gym.make(id, **kwargs)``, the vector env and the configs of
``amos evolve`` / ``amos bench`` call, so that a misspelt argument (``sensor_nosie``) fails at
once with a message that names it and lists the valid ones, instead of as a ``TypeError``
inside ``Scenario.__init__`` (or inside a backend job).
"""

from __future__ import annotations

import difflib
import inspect
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
from gymnasium.envs.registration import load_env_creator

#: Arguments of every env that only concern rendering (``AmosEnv.__init__``).
RENDER_ARGUMENTS = ("render_mode", "width", "height", "camera")


def _keywords(cls: type) -> list[str]:
    """The keyword arguments of ``cls.__init__``, following ``**kwargs`` up the MRO."""
    names: list[str] = []
    for klass in cls.__mro__:
        init = klass.__dict__.get("__init__")
        if init is None:
            continue
        params = list(inspect.signature(init).parameters.values())[1:]  # self
        names += [p.name for p in params if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
        if not any(p.kind is p.VAR_KEYWORD for p in params):
            break
    return list(dict.fromkeys(names))


def task_arguments(scenario_class: type) -> tuple[str, ...]:
    """The task options a scenario class takes (``robot`` included)."""
    return tuple(_keywords(scenario_class))


def env_arguments(env_id: str) -> tuple[str, ...]:
    """Every keyword argument of ``gym.make(env_id, ...)``: the task's options, then the
    rendering ones."""
    spec = gym.spec(env_id)  # raises for an unknown id
    env_cls = load_env_creator(spec.entry_point)
    scenario_class = getattr(env_cls, "scenario_class", None)
    if scenario_class is None:
        raise ValueError(f"{env_id!r} is not an amos-gym environment")
    return (*task_arguments(scenario_class), *RENDER_ARGUMENTS)


def unknown_message(what: str, bad: str, valid: tuple[str, ...]) -> str:
    close = difflib.get_close_matches(bad, valid, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return f"{what} has no argument {bad!r}{hint}; valid: {', '.join(valid)}"


def check_env_kwargs(env_id: str, kwargs: Mapping[str, Any], *, rendering: bool = True) -> None:
    """Raise ``ValueError`` naming the first key of ``kwargs`` that ``gym.make(env_id)`` does not
    take, with the valid ones; ``rendering=False`` also refuses the rendering arguments (a
    batched evaluation does not render)."""
    valid = env_arguments(env_id)
    if not rendering:
        valid = tuple(v for v in valid if v not in RENDER_ARGUMENTS)
    for key in kwargs:
        if key not in valid:
            raise ValueError(unknown_message(env_id, str(key), valid))
