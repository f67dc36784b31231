"""Benchmark configs: YAML validated by the pydantic models below (:mod:`amos_gym.config`)
before anything runs.

Top-level keys (:class:`BenchConfig`, defaults there): ``name``; ``profile`` (the profile
applied unless ``--profile`` names another); ``base`` (a config file, relative to this one,
whose settings this file overrides); ``workers`` (training and evaluation jobs run in parallel);
``budget`` (env steps of a training run, evolution and RL alike, unless its contender's
``budget`` says otherwise); ``snapshots`` (env steps at which every training run keeps its
controller; each one below the run's budget is evaluated on the held-out episodes too);
``checkpoint_every`` (env steps between RL checkpoints); ``train_seeds``; ``evaluation``
(:class:`Evaluation`: ``episodes``, ``seed``: the first held-out seed, ``arena_seed``: the
first held-out arena of the obstacle tasks, ``start``: walking episodes start at a heading and
position drawn from their seed, ``phases``: the controllers' CPG starts at a phase drawn from
it); ``conditions`` (robustness grid: argument -> values, :mod:`.conditions`); ``randomized``
(the ``randomize`` ranges of the condition ``randomized``, or a preset name; None: no such
condition); ``tasks`` (name -> :class:`TaskSpec`); ``contenders`` (name -> :class:`Contender`);
``profiles`` (name -> overrides of any of these; a profile's ``conditions`` replace the grid as
a whole, as a file's do over its ``base``).

A task: ``env_id``, ``seconds`` (training episodes), ``eval_seconds`` (held-out episodes;
default ``seconds``), ``controller`` (the paper's: a Table 1 pattern or ``sensor``),
``env_kwargs`` (checked against the env's constructor arguments), ``eval_kwargs`` (env
arguments of the held-out episodes only, e.g. ``terrain_split: eval``), ``evolve``
(``params``: the parameter groups CMA-ES searches; ``frozen`` and ``empty``: the modules ENS3
leaves alone / grows from nothing, ``empty_outputs``: what the emptied modules' outputs hold;
``seeds``: training episodes per candidate), ``paper`` (the paper's figures: ``speed`` in m/s).

A contender: ``kind`` (one of :data:`.contenders.KINDS`: ``stand``, ``paper``, ``cmaes``,
``ens3``, ``ppo``, ``sac``, ``residual``), ``tasks`` (names, default all), ``budget`` (env
steps: one number, or task -> number; default the top-level ``budget``; resolved into
``budgets``: task -> env steps), and by kind: ``preset`` and ``reflexes`` (paper: a variant of
:mod:`amos_gym.experiments.presets`, the reflex preset), ``popsize``/``sigma0`` (evolution:
candidates per generation, CMA-ES's initial step), ``hyperparams`` (RL: an RL Zoo file,
relative to the config) and ``override`` (RL: settings that replace the file's).

An unknown key or a bad value is a :class:`~amos_gym.config.ConfigError` whose lines start with
the key's dotted path (``tasks.wd06_walk.env_kwargs: ...``). :func:`load_config` returns the
resolved config as plain data (what a results folder's ``config.yaml`` and ``results.json``
hold); ``BenchConfig.model_json_schema()`` is its JSON schema.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, StrictFloat, StrictInt, field_validator, model_validator

from amos_gym.bench.contenders import KINDS
from amos_gym.config import (
    ConfigError,
    ControllerName,
    EnvId,
    StrictModel,
    env_kwargs_for,
    load_yaml,
    validate,
)
from amos_gym.config import dump as _dump

__all__ = ["BenchConfig", "ConfigError", "Contender", "Evaluation", "TaskEvolve", "TaskSpec",
           "dump", "load_config", "resolve"]  # fmt: skip

PROFILES = ("quick", "full")
#: Mappings replaced as a whole by an override (a profile's robustness grid is its own).
REPLACE = ("conditions",)

Count = Annotated[int, Field(strict=True, ge=1)]
Seed = Annotated[int, Field(strict=True, ge=0)]
Positive = Annotated[float, Field(strict=True, gt=0)]


class Evaluation(StrictModel):
    """The held-out episodes of every job."""

    episodes: Count = 10
    seed: Seed = 10_000  # episode seeds seed, seed + 1, ...
    arena_seed: Seed = 20_000  # obstacle tasks: arenas arena_seed, arena_seed + 1, ...
    start: bool = True  # walking tasks: heading and position drawn from the episode seed
    position: Annotated[float, Field(strict=True, ge=0)] = 0.5  # m: start within +-position
    phases: bool = True  # the controllers' CPG starts at a phase drawn from the episode seed


class TaskEvolve(StrictModel):
    """What the evolution contenders search on a task."""

    params: list[str] = Field(default_factory=lambda: ["cpg", "motor"])  # CMA-ES: parameter groups
    frozen: list[str] | None = None  # ENS3: modules left alone (None: evolve's default)
    empty: list[str] = Field(default_factory=list)  # ENS3: modules grown from nothing
    empty_outputs: Literal["zero", "rest"] = "rest"  # ENS3: what the emptied outputs hold
    seeds: Count = 2  # training episodes per candidate


class TaskSpec(StrictModel):
    """A benchmark task: an env, an episode length and the paper's controller for it."""

    env_id: EnvId
    seconds: Positive = 10.0
    eval_seconds: Positive | None = None  # None: seconds
    controller: ControllerName = "forward"
    env_kwargs: dict[str, Any] = Field(default_factory=dict)
    eval_kwargs: dict[str, Any] = Field(default_factory=dict)
    evolve: TaskEvolve = Field(default_factory=TaskEvolve)
    paper: dict[str, Any] = Field(default_factory=dict)

    @field_validator("env_kwargs", "eval_kwargs")
    @classmethod
    def _arguments(cls, v: dict[str, Any], info: Any) -> dict[str, Any]:
        if "env_id" not in info.data:  # the id's own error is reported
            return v
        return env_kwargs_for(info.data["env_id"], v)

    @model_validator(mode="before")
    @classmethod
    def _eval_seconds(cls, data: Any) -> Any:
        if isinstance(data, Mapping) and data.get("eval_seconds") is None and "seconds" in data:
            data = {**data, "eval_seconds": data["seconds"]}
        return data


class Contender(StrictModel):
    """A controller that every one of its tasks trains (unless ``paper``) and evaluates."""

    kind: str  # a name of amos_gym.bench.contenders.KINDS
    tasks: list[str] | None = None  # None: every task
    budget: Count | dict[str, Count] | None = None  # None: the top-level budget
    budgets: dict[str, Count] = Field(default_factory=dict)  # resolved: task -> env steps
    preset: str = "paper"
    reflexes: str | bool = False  # paper: the reflex preset (amos_gym.neural.network)
    popsize: Annotated[int, Field(strict=True, ge=2)] = 8
    sigma0: Positive = 0.15
    hyperparams: str | None = None
    override: dict[str, Any] = Field(default_factory=dict)

    @field_validator("kind")
    @classmethod
    def _kind(cls, v: str) -> str:
        if v not in KINDS:
            raise ValueError(f"must be one of {list(KINDS)}, got {v!r}")
        return v

    @field_validator("preset")
    @classmethod
    def _preset(cls, v: str) -> str:
        from amos_gym.experiments.presets import VARIANTS

        if v not in VARIANTS:
            raise ValueError(f"must be one of {list(VARIANTS)}, got {v!r}")
        return v


class BenchConfig(StrictModel):
    """A resolved benchmark config (a profile applied)."""

    name: str = "bench"
    profile: Literal["quick", "full"] = "full"
    workers: Count = 2
    budget: Count = 300_000
    snapshots: list[Count] = Field(default_factory=lambda: [100_000, 300_000, 1_000_000])
    checkpoint_every: Count = 20_000
    train_seeds: list[Seed] = Field(default_factory=lambda: [0, 1, 2, 3, 4], min_length=1)
    evaluation: Evaluation = Field(default_factory=Evaluation)
    conditions: dict[str, list[StrictInt | StrictFloat]] = Field(default_factory=dict)
    randomized: str | dict[str, tuple[float, float]] | None = None
    tasks: dict[str, TaskSpec] = Field(default_factory=dict)
    contenders: dict[str, Contender] = Field(default_factory=dict)
    profiles: dict[Literal["quick", "full"], dict[str, Any]] = Field(default_factory=dict)

    @field_validator("conditions")
    @classmethod
    def _grid(cls, v: dict[str, list[float]]) -> dict[str, list[float]]:
        from amos_gym.bench.conditions import ARGUMENTS

        for arg in v:
            if arg not in ARGUMENTS:
                raise ValueError(f"unknown argument {arg!r} (valid: {', '.join(ARGUMENTS)})")
        return v

    @field_validator("train_seeds", "snapshots")
    @classmethod
    def _distinct(cls, v: list[int]) -> list[int]:
        if len(set(v)) != len(v):
            raise ValueError(f"values must be distinct, got {v}")
        return sorted(v)

    @field_validator("randomized")
    @classmethod
    def _ranges(cls, v: Any) -> Any:
        from amos_gym.envs.randomize import Randomization

        if v is not None:
            Randomization.parse(v)  # a bad quantity or range fails here, named
        return v

    @field_validator("tasks")
    @classmethod
    def _some_task(cls, v: dict[str, TaskSpec]) -> dict[str, TaskSpec]:
        if not v:
            raise ValueError("at least one task is needed")
        return v

    @field_validator("contenders")
    @classmethod
    def _some_contender(cls, v: dict[str, Contender]) -> dict[str, Contender]:
        if not v:
            raise ValueError("at least one contender is needed")
        return v


def overlay(base: Mapping[str, Any], data: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of ``base`` with ``data`` merged in key by key, except the :data:`REPLACE`
    mappings (at any depth: a profile's too), which ``data`` replaces as a whole."""
    out = dict(base)
    for k, v in data.items():
        if k not in REPLACE and isinstance(out.get(k), Mapping) and isinstance(v, Mapping):
            out[k] = overlay(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def _check(cfg: BenchConfig, root: Path) -> None:
    """What one section cannot check alone: contenders' tasks and RL files, and the grid on
    every task."""

    from amos_gym.bench import zoo
    from amos_gym.bench.conditions import conditions
    from amos_gym.bench.contenders import SEED_STRIDE
    from amos_gym.envs.arguments import check_env_kwargs

    ev = cfg.evaluation
    if ev.seed + ev.episodes > SEED_STRIDE:  # training env seeds start at SEED_STRIDE
        raise ConfigError(f"evaluation.seed: held-out seeds must lie below {SEED_STRIDE:,} (the "
                          f"training seeds' env seeds start there), got {ev.seed}")  # fmt: skip
    tasks = cfg.tasks
    for name, c in cfg.contenders.items():
        w = f"contenders.{name}"
        if c.tasks is None:
            c.tasks = list(tasks)
        for t in c.tasks:
            if t not in tasks:
                raise ConfigError(f"{w}.tasks: unknown task {t!r} (tasks: {', '.join(tasks)})")
        per = c.budget if isinstance(c.budget, dict) else {}
        for t in per:
            if t not in c.tasks:
                raise ConfigError(f"{w}.budget: {t!r} is not one of its tasks ({c.tasks})")
        one = c.budget if isinstance(c.budget, int) else cfg.budget
        c.budgets = {t: int(per.get(t, one)) for t in c.tasks}
        kind = KINDS[c.kind]
        try:
            kind.check(c, w)
        except ValueError as e:
            raise ConfigError(str(e)) from None
        if kind.family != "rl":
            continue
        path = (root / c.hyperparams).resolve()
        if not path.is_file():
            raise ConfigError(f"{w}.hyperparams: file {c.hyperparams!r} not found")
        # relative to the working directory when under it: no machine path in a results folder
        try:
            c.hyperparams = str(path.relative_to(Path.cwd().resolve()))
        except ValueError:
            c.hyperparams = str(path)
        for t in c.tasks:
            try:  # the file's section, as the job's training env takes it
                hp = zoo.load(path, kind.algorithm, tasks[t].env_id)
                if "n_envs" in c.override:
                    hp = zoo.scale_to_envs(hp, c.override["n_envs"])
                hp.vector_wrappers()
            except ValueError as e:
                raise ConfigError(f"{w}.hyperparams: {e}") from None
    for name, t in tasks.items():
        try:
            check_env_kwargs(t.env_id, dict.fromkeys(cfg.conditions), rendering=False)
            conditions({**t.env_kwargs, **t.eval_kwargs}, cfg.conditions, cfg.randomized)
        except (ValueError, TypeError) as e:
            raise ConfigError(f"conditions: {e} (task {name})") from None


def _anchor(data: dict[str, Any], folder: Path) -> dict[str, Any]:
    """``data`` with the relative ``hyperparams`` files of its contenders (and of its profiles'
    contenders) made relative to ``folder``: a file names files relative to itself."""
    sections = [data, *(data.get("profiles") or {}).values()]
    for section in sections:
        contenders = section.get("contenders") if isinstance(section, Mapping) else None
        for c in (contenders or {}).values():
            h = c.get("hyperparams") if isinstance(c, Mapping) else None
            if isinstance(h, str) and h and not Path(h).is_absolute():
                c["hyperparams"] = str(folder / h)
    return data


def _read(path: Path, seen: tuple[Path, ...] = ()) -> dict[str, Any]:
    """A config file with its ``base`` files merged under it."""
    if path in seen:
        raise ConfigError(f"{path}: base configs form a loop")
    data = _anchor(load_yaml(path), path.parent)
    if "base" not in data:
        return data
    base = data.pop("base")
    if not isinstance(base, str):
        raise ConfigError(f"{path}: base: must be a file name, got {base!r}")
    return overlay(_read((path.parent / base).resolve(), (*seen, path)), data)


def _model(data: Mapping[str, Any], root: Path, profile: str | None) -> BenchConfig:
    data = {k: v for k, v in data.items() if k != "base"}
    name = profile or data.get("profile", "full")
    if name not in PROFILES:
        raise ConfigError(f"profile: must be one of {list(PROFILES)}, got {name!r}")
    profiles = data.get("profiles") or {}
    over = profiles.get(name) if isinstance(profiles, Mapping) else None
    if over is None:
        cfg = validate(BenchConfig, {**data, "profile": name})
    else:
        if not isinstance(over, Mapping):
            raise ConfigError(f"profiles.{name}: must be a mapping, got {over!r}")
        if "profiles" in over:
            raise ConfigError(f"profiles.{name}.profiles: unknown key (a profile has no profiles)")
        merged = {**overlay(data, over), "profile": name}
        try:
            cfg = validate(BenchConfig, merged)
        except ConfigError as error:
            try:  # is the file fine without its profile? then the profile is at fault
                validate(BenchConfig, {**data, "profile": name})
            except ConfigError:
                raise error from None
            cfg = validate(BenchConfig, merged, where=f"profiles.{name}")
    _check(cfg, root)
    return cfg


def resolve(data: Mapping[str, Any], root: Path, profile: str | None = None) -> dict[str, Any]:
    """The complete, validated config of ``data`` with ``profile`` (default: its own) applied,
    as plain data; the files it names are relative to ``root``."""
    return _model(data, Path(root), profile).model_dump(mode="json")


def load_config(path: str | Path, profile: str | None = None) -> dict[str, Any]:
    """Read a YAML config (and its ``base``), apply the profile, validate."""
    p = Path(path).resolve()
    return resolve(_read(p), p.parent, profile)


def dump(cfg: Mapping[str, Any]) -> str:
    """The YAML of a resolved config (a results folder's ``config.yaml``)."""
    return _dump(cfg)
