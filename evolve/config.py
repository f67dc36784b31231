"""Evolution configs: YAML (safe loader) into one pydantic model, validated before anything runs.

:class:`EvolveConfig` is the model (on :mod:`amos_gym.config`); an unknown key or a bad value
fails with its dotted path (``strategy.sigma0: Input should be greater than 0``, ``task:
Field required``), and an unknown key names the valid ones. ``--set KEY=VALUE`` overrides go
through the same validation (the value is read as YAML, so ``--set strategy.popsize=16`` is an
int). :func:`schema` is the JSON schema (``amos evolve --schema``).

Sections: ``name``, ``seed``, ``generations``, ``budget`` (env steps: the run ends after the
first generation whose cumulative env steps reach it; ``generations`` is then only a cap),
``snapshots`` (env steps: the best so far after the first generation that reaches each is
kept as ``snapshots/<steps>.json``); ``task`` (required: the
``amos_gym.rollout.Task``; ``env_id`` required, one id or a list, ``seconds``, ``controller``,
``objective``, ``env_kwargs``: checked against the env's constructor arguments); ``search``
(``params``: groups or name patterns, ``start``: ``paper`` or a params-v1 / best.json file;
for ENS3 the ``frozen`` and ``empty`` modules and ``empty_outputs``, what the emptied
modules' outputs hold: ``zero`` or ``rest``, the paper network's own resting outputs);
``strategy`` (``name``: one of :data:`evolve.strategies.STRATEGIES`, cmaes by default, and
that strategy's ``Settings``: :class:`CMAESSettings`, :class:`RandomSettings`,
:class:`ENS3Settings`); ``evaluation`` (``seeds``, ``heldout_seeds``, ``threads`` per
worker, ``chunk_size``); ``backend`` (``name``: serial, process or ray, ``workers``,
``address``, ``retries``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import (
    AfterValidator,
    BeforeValidator,
    Field,
    ValidationInfo,
    field_validator,
    model_validator,
)

from amos_gym.config import (
    ConfigError,
    ControllerName,
    StrictModel,
    apply_overrides,
    env_kwargs_for,
    load_yaml,
    registered_ids,
    validate,
)
from evolve.ens3 import ENS3Settings
from evolve.strategies import STRATEGIES, CMAESSettings, RandomSettings

__all__ = [
    "CMAESSettings",
    "ConfigError",
    "ENS3Settings",
    "EvolveConfig",
    "RandomSettings",
    "dump",
    "load_config",
    "resolve",
    "schema",
    "upgrade",
]


def _names(v: Any, empty: bool = False) -> Any:
    if isinstance(v, str) and v:
        return v
    if isinstance(v, list | tuple) and all(isinstance(x, str) and x for x in v):
        if v or empty:
            return list(v)
    what = "a name or a list of names" if empty else "a name or a non-empty list of names"
    raise ValueError(f"must be {what}, got {v!r}")


Names = Annotated[str | list[str], BeforeValidator(_names)]
NamesOrNone = Annotated[str | list[str], BeforeValidator(lambda v: _names(v, empty=True))]
Seeds = Annotated[list[Annotated[int, Field(strict=True, ge=0)]], Field(min_length=1)]


def _objective(v: Any) -> Any:
    from amos_gym.rollout import metrics

    if isinstance(v, Mapping):
        if not all(isinstance(w, int | float) and not isinstance(w, bool) for w in v.values()):
            raise ValueError(f"weights must be numbers, got {dict(v)!r}")
    elif not isinstance(v, str):
        raise ValueError(f"must be a metric name or a mapping of weights, got {v!r}")
    metrics.spec_names(v)  # ValueError names the unknown metric
    return v


Objective = Annotated[str | dict[str, float], BeforeValidator(_objective)]


def _ids(v: str | list[str]) -> list[str]:
    return [v] if isinstance(v, str) else list(v)


class TaskSection(StrictModel):
    """What a candidate is measured on (an ``amos_gym.rollout.Task`` per env id)."""

    env_id: Annotated[Names, AfterValidator(registered_ids)] = Field(
        description="env id, or a list: one parameter set for every env"
    )
    seconds: float = Field(10.0, strict=True, gt=0, description="episode length (s)")
    controller: ControllerName = Field("forward", description="'sensor' or a Table 1 pattern")
    objective: Objective = Field(
        "forward_velocity", description="a metric name or {metric: weight} (rollout.metrics)"
    )
    env_kwargs: dict[str, Any] = Field(
        default_factory=dict, description="arguments of gym.make(env_id, ...)"
    )
    reflexes: bool | str = Field(
        False,
        description="leg reflexes / backbone control: false, true or a preset "
        "(off, search, elevate, legs, backbone, all; the backbone needs "
        "env_kwargs.drive_backbone: true); search their weights with params [reflex, bjc]",
    )

    @field_validator("reflexes")
    @classmethod
    def _reflexes(cls, v: bool | str) -> bool | str:
        from amos_gym.neural.network import reflex_parts

        reflex_parts(v)  # raises for an unknown preset
        return v

    @field_validator("env_kwargs")
    @classmethod
    def _env_kwargs(cls, v: dict[str, Any], info: ValidationInfo) -> dict[str, Any]:
        return env_kwargs_for(info.data.get("env_id", []), v)


class SearchSection(StrictModel):
    """What is searched: parameters (CMA-ES, random) or structure (ENS3)."""

    params: Names = Field(["cpg"], description="parameter groups or name patterns to search")
    start: str = Field(
        "paper", min_length=1, description="start values: 'paper' or a params-v1/best.json file"
    )
    frozen: Names = Field(
        ["inputs", "sensors", "cpg", "psn", "vrn", "motor", "np1", "np2"],
        description="ENS3: modules or neurons never changed",
    )
    empty: NamesOrNone = Field([], description="ENS3: modules that start empty")
    empty_outputs: Literal["zero", "rest"] = Field(
        "zero",
        description="ENS3: the emptied modules' outputs hold 0 (zero) or the paper network's "
        "resting outputs (rest: the robot walks as the paper's controller does with nothing "
        "sensed)",
    )

    @field_validator("start")
    @classmethod
    def _start(cls, v: str) -> str:
        from evolve.space import start_params

        try:
            start_params(v)
        except ValueError as e:  # no such file, not a parameter file, a network in it
            raise ValueError(str(e).removeprefix("search.start: ")) from None
        return v


class EvaluationSection(StrictModel):
    seeds: Seeds = Field([0, 1], description="training episode seeds")
    heldout_seeds: Seeds = Field([1000, 1001], description="seeds of the held-out check")
    threads: int = Field(1, strict=True, ge=1, description="physics threads per worker")
    chunk_size: int = Field(4, strict=True, ge=1, description="candidates per backend job")


class BackendSection(StrictModel):
    name: Literal["serial", "process", "ray"] = "serial"
    workers: int = Field(1, strict=True, ge=1)
    address: str | None = Field(None, description="Ray cluster address (null: local)")
    retries: int = Field(2, strict=True, ge=0, description="reruns of a failed job")


#: the ``strategy`` section: the ``Settings`` of every registered strategy, by ``name``
StrategySection = Annotated[
    Union[tuple(cls.Settings for cls in STRATEGIES.values())],  # noqa: UP007
    Field(discriminator="name"),
]


class EvolveConfig(StrictModel):
    """A complete, validated evolution config (see the module docstring)."""

    name: str = Field("run", min_length=1, description="the run's name (runs/<name>)")
    seed: int = Field(0, strict=True, ge=0)
    generations: int | None = Field(
        None, strict=True, ge=1, description="generations (default 10, or unlimited with budget)"
    )
    budget: int | None = Field(
        None, strict=True, ge=1, description="env steps: end after the generation reaching them"
    )
    snapshots: list[Annotated[int, Field(strict=True, ge=1)]] = Field(
        [], description="env steps at which the best so far is kept (snapshots/<steps>.json)"
    )
    task: TaskSection
    search: SearchSection = Field(default_factory=SearchSection)
    strategy: StrategySection = Field(default_factory=CMAESSettings)
    evaluation: EvaluationSection = Field(default_factory=EvaluationSection)
    backend: BackendSection = Field(default_factory=BackendSection)

    @model_validator(mode="before")
    @classmethod
    def _default_strategy(cls, data: Any) -> Any:
        s = data.get("strategy") if isinstance(data, Mapping) else None
        if isinstance(s, Mapping) and "name" not in s:
            data = {**data, "strategy": {"name": "cmaes", **s}}
        return data

    @model_validator(mode="before")
    @classmethod
    def _length(cls, data: Any) -> Any:
        if not isinstance(data, Mapping):
            return data
        if data.get("generations") is None and data.get("budget") is None:
            data = {**data, "generations": 10}
        snaps = data.get("snapshots")
        if isinstance(snaps, list) and all(isinstance(v, int) for v in snaps):
            data = {**data, "snapshots": sorted(set(snaps))}
        return data

    @model_validator(mode="after")
    def _strategy_checks(self) -> EvolveConfig:
        STRATEGIES[self.strategy.name].check(self)
        return self

    @property
    def env_ids(self) -> list[str]:
        return _ids(self.task.env_id)


def schema() -> dict[str, Any]:
    """The JSON schema of :class:`EvolveConfig` (every section, every strategy's settings)."""
    return EvolveConfig.model_json_schema()


def resolve(
    data: Mapping[str, Any] | EvolveConfig | None, overrides: Sequence[str] = ()
) -> EvolveConfig:
    """A complete, validated config from (partial) ``data`` and ``--set`` overrides; ``task``
    (with ``task.env_id``) is required, every other key has a default."""
    if isinstance(data, EvolveConfig):
        data = data.model_dump()
    if data is not None and not isinstance(data, Mapping):
        raise ConfigError(f"config: must be a mapping of settings, got {type(data).__name__}")
    return validate(EvolveConfig, apply_overrides(dict(data or {}), overrides))


def load_config(path: str | Path, overrides: Sequence[str] = ()) -> EvolveConfig:
    """Read a YAML config (safe loader; an empty file is an error) and resolve it."""
    return resolve(load_yaml(path), overrides)


def dump(cfg: EvolveConfig) -> str:
    """The YAML of a config (every key, the strategy's ``name`` first)."""
    data = cfg.model_dump(mode="json")
    s = data["strategy"]
    data["strategy"] = {"name": s.pop("name"), **s}
    return yaml.safe_dump(data, sort_keys=False)


def upgrade(old: Mapping[str, Any]) -> dict[str, Any]:
    """A config dict saved before the pydantic models (checkpoint format v1: one flat
    ``strategy`` section holding every strategy's keys) as :func:`resolve` takes it: the
    ``strategy`` section keeps the keys of its own strategy."""
    data = {k: dict(v) if isinstance(v, Mapping) else v for k, v in old.items()}
    s = data.get("strategy", {})
    name = s.get("name", "cmaes")
    if name in STRATEGIES:
        keys = STRATEGIES[name].Settings.model_fields
        data["strategy"] = {k: v for k, v in s.items() if k in keys}
    return data
