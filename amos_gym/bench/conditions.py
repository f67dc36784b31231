"""Robustness conditions: one env argument moved away from the task's nominal value at a time.

A condition is named ``<argument>=<value>`` (``sensor_noise=0.1``, ``servo_latency=2``,
``floor_friction=0.6``, ``trunk_mass_scale=1.15``) and is the task's ``env_kwargs`` with that
one argument replaced; ``nominal`` is the task's own ``env_kwargs``. Conditions that give the
same arguments as ``nominal`` (``sensor_noise=0.05`` on a task trained at 0.05) are evaluated
once and reported under both names.

``randomized`` (with the config's ``randomized`` ranges) is the task's ``env_kwargs`` with
those ``randomize`` ranges: each held-out episode draws its friction, masses and servo
strength from them (:mod:`amos_gym.envs.randomize`), values no learner trained on.

The physics variants (``floor_friction``, ``trunk_mass_scale``) are evaluated as a degenerate
``randomize`` range (:mod:`amos_gym.envs.randomize`: ``{"friction": (0.6, 0.6)}``), written into
the rows' model values, so every condition runs on the task's one nominal compiled model (the
same bits as compiling the variant: ``tests/bench/test_bench.py``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from amos_gym.envs.randomize import Randomization

#: The varied env arguments (:class:`amos_gym.envs.core.Scenario`) and their default values.
ARGUMENTS: dict[str, float | None] = {
    "sensor_noise": 0.0,
    "servo_latency": 0,
    "floor_friction": None,  # None: the models' own (feet 1.0, with priority over the floor)
    "trunk_mass_scale": 1.0,
}
NOMINAL = "nominal"
RANDOMIZED_CONDITION = "randomized"
#: The condition arguments evaluated as a ``randomize`` quantity.
RANDOMIZED = {"floor_friction": "friction", "trunk_mass_scale": "trunk_mass"}


def conditions(
    nominal: Mapping[str, Any],
    grid: Mapping[str, Sequence[float]],
    randomized: str | Mapping[str, Sequence[float]] | None = None,
) -> dict[str, dict[str, Any]]:
    """``{name: env_kwargs}``: ``nominal`` first, then one entry per value of ``grid``
    (argument -> values), then ``randomized`` (with ``randomized`` ranges: a ``randomize``
    spec added to the task's own)."""
    out = {NOMINAL: dict(nominal)}
    if randomized is not None:
        ranges = Randomization.parse(nominal.get("randomize")).as_dict()
        extra = Randomization.parse(randomized).as_dict()
        out[RANDOMIZED_CONDITION] = {**nominal, "randomize": {**ranges, **extra}}
    for arg, values in grid.items():
        if arg not in ARGUMENTS:
            valid = ", ".join(ARGUMENTS)
            raise ValueError(f"conditions: unknown argument {arg!r} (valid: {valid})")
        for v in values:
            out[f"{arg}={v:g}"] = _condition(nominal, arg, v)
    if RANDOMIZED_CONDITION in out:  # last in the tables
        out[RANDOMIZED_CONDITION] = out.pop(RANDOMIZED_CONDITION)
    return out


def _condition(nominal: Mapping[str, Any], arg: str, v: float) -> dict[str, Any]:
    """``nominal`` with ``arg`` set to ``v`` (a physics variant as a degenerate range of
    ``randomize``, added to the task's own)."""
    if arg not in RANDOMIZED:
        return {**nominal, arg: int(v) if arg == "servo_latency" else float(v)}
    ranges = Randomization.parse(nominal.get("randomize")).as_dict()
    return {**nominal, "randomize": {**ranges, RANDOMIZED[arg]: (float(v), float(v))}}


def key(env_kwargs: Mapping[str, Any]) -> tuple:
    """A hashable identity of a condition's arguments, with defaults filled in, so that two
    names of the same env evaluate once."""
    full = {**ARGUMENTS, **env_kwargs}
    return tuple(sorted((k, repr(v)) for k, v in full.items()))
