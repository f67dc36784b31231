"""The constructor arguments of every amos-gym id, and the one check of them.

A task's options are the keyword arguments of its scenario class (``Scenario.__init__`` and the
task's own, followed up the MRO through ``**kwargs``). :func:`check_task_kwargs` checks keyword
arguments against a scenario class: ``AmosEnv`` (``gym.make(id, **kwargs)``) and the vector env
(``gym.make_vec``) call it with their own class, ``rollout.Task`` and the configs of
``amos evolve`` / ``amos bench`` through :func:`check_env_kwargs` with an id. A misspelt argument
(``sensor_nosie``) fails at once with :class:`UnknownArgumentError`, whose message names it and
lists the valid ones, instead of as a ``TypeError`` inside ``Scenario.__init__`` (or inside a
backend job).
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


class UnknownArgumentError(TypeError, ValueError):
    """An argument that the env does not take. A ``ValueError`` (a bad configuration) and a
    ``TypeError`` (what Python raises for an unexpected keyword argument)."""


def _parameters(cls: type) -> dict[str, inspect.Parameter]:
    """The keyword parameters of ``cls.__init__``, following ``**kwargs`` up the MRO; a subclass's
    parameter (its default) comes first."""
    out: dict[str, inspect.Parameter] = {}
    for klass in cls.__mro__:
        init = klass.__dict__.get("__init__")
        if init is None:
            continue
        params = list(inspect.signature(init).parameters.values())[1:]  # self
        for p in params:
            if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY):
                out.setdefault(p.name, p)
        if not any(p.kind is p.VAR_KEYWORD for p in params):
            break
    return out


def task_arguments(scenario_class: type) -> tuple[str, ...]:
    """The task options a scenario class takes (``robot`` included)."""
    return tuple(_parameters(scenario_class))


def task_defaults(scenario_class: type) -> dict[str, Any]:
    """Each task option of a scenario class with its default (the subclass's where it sets one)."""
    return {name: p.default for name, p in _parameters(scenario_class).items()}


def scenario_class_of(env_id: str) -> type:
    """The scenario class of a registered amos-gym id (``ValueError`` for another id)."""
    spec = gym.spec(env_id)  # raises for an unknown id
    scenario_class = getattr(load_env_creator(spec.entry_point), "scenario_class", None)
    if scenario_class is None:
        raise ValueError(f"{env_id!r} is not an amos-gym environment")
    return scenario_class


def env_arguments(env_id: str) -> tuple[str, ...]:
    """Every keyword argument of ``gym.make(env_id, ...)``: the task's options, then the
    rendering ones."""
    return (*task_arguments(scenario_class_of(env_id)), *RENDER_ARGUMENTS)


def unknown_message(what: str, bad: str, valid: tuple[str, ...]) -> str:
    close = difflib.get_close_matches(bad, valid, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return f"{what} has no argument {bad!r}{hint}; valid: {', '.join(valid)}"


def check_task_kwargs(
    scenario_class: type,
    kwargs: Mapping[str, Any],
    what: str,
    also: tuple[str, ...] = RENDER_ARGUMENTS,
) -> None:
    """Raise :class:`UnknownArgumentError` naming the first key of ``kwargs`` that is neither a
    task option of ``scenario_class`` nor in ``also`` (the caller's own arguments), with the
    valid ones; ``what`` names the caller in the message."""
    valid = (*task_arguments(scenario_class), *also)
    for key in kwargs:
        if key not in valid:
            raise UnknownArgumentError(unknown_message(what, str(key), valid))


def check_env_kwargs(env_id: str, kwargs: Mapping[str, Any], *, rendering: bool = True) -> None:
    """Raise :class:`UnknownArgumentError` (a ``ValueError``) naming the first key of ``kwargs``
    that ``gym.make(env_id)`` does not take, with the valid ones; ``rendering=False`` also refuses
    the rendering arguments (a batched evaluation does not render)."""
    also = RENDER_ARGUMENTS if rendering else ()
    check_task_kwargs(scenario_class_of(env_id), kwargs, env_id, also)
