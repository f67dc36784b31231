"""Benchmark configs: YAML (safe loader), validated before anything runs.

Top-level keys (defaults in :data:`DEFAULTS`): ``name``; ``profile`` (the profile applied
unless ``--profile`` names another); ``base`` (a config file, relative to this one, whose
settings this file overrides); ``workers`` (training and evaluation jobs run in parallel);
``budget`` (env steps of every training run, evolution and RL alike); ``checkpoint_every``
(env steps between RL checkpoints); ``train_seeds``; ``evaluation`` (``episodes``, ``seed``:
the first held-out seed, ``arena_seed``: the first held-out arena of the obstacle tasks);
``conditions`` (robustness grid: argument -> values, :mod:`.conditions`); ``tasks`` (name ->
task); ``contenders`` (name -> contender); ``profiles`` (name -> overrides of any of these).

A task: ``env_id``, ``seconds``, ``controller`` (the paper's: a Table 1 pattern or ``sensor``),
``env_kwargs``, ``evolve`` (``params``: the parameter groups CMA-ES searches; ``frozen`` and
``empty``: the modules ENS3 leaves alone / grows from nothing; ``seeds``: training episodes per
candidate), ``paper`` (the paper's figures: ``speed`` in m/s).

A contender: ``kind`` (``paper``, ``cmaes``, ``ens3``, ``ppo``, ``sac``, ``residual``),
``tasks`` (names, default all), and by kind: ``preset`` (paper: a variant of
:mod:`amos_gym.experiments.presets`), ``popsize``/``sigma0`` (evolution), ``hyperparams`` (RL:
an RL Zoo file, relative to the config) and ``override`` (RL: settings that replace the file's).
An unknown key or a bad value fails with its dotted path.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

KINDS = ("paper", "cmaes", "ens3", "ppo", "sac", "residual")
EVOLUTION = ("cmaes", "ens3")
RL = {"ppo": "ppo", "sac": "sac", "residual": "ppo"}  # kind -> SB3 algorithm
PROFILES = ("quick", "full")

DEFAULTS: dict[str, Any] = {
    "name": "bench",
    "profile": "full",
    "workers": 2,
    "budget": 100_000,
    "checkpoint_every": 20_000,
    "train_seeds": [0, 1, 2],
    "evaluation": {"episodes": 10, "seed": 10_000, "arena_seed": 20_000},
    "conditions": {},
    "tasks": {},
    "contenders": {},
    "profiles": {},
}
TASK = {"env_id": None, "seconds": 10.0, "controller": "forward", "env_kwargs": {},
        "evolve": {"params": ["cpg", "motor"], "frozen": None, "empty": [], "seeds": 2},
        "paper": {}}  # fmt: skip
CONTENDER = {"kind": None, "tasks": None, "preset": "paper", "popsize": 8, "sigma0": 0.15,
             "hyperparams": None, "override": {}}  # fmt: skip


class ConfigError(ValueError):
    """A config problem; the message starts with the dotted path of the key."""


#: Mappings whose keys are the user's (names, env arguments): merged without a key check.
OPEN = ("tasks", "contenders", "profiles", "env_kwargs", "override", "paper")
#: Mappings replaced as a whole by an override (a profile's robustness grid is its own).
REPLACE = ("conditions",)


def _merge(base: dict[str, Any], data: Any, path: str, open_keys: bool = False) -> None:
    """Deep-merge ``data`` into ``base``; unknown keys are errors unless ``open_keys``."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path or 'config'}: must be a mapping, got {data!r}")
    for k, v in data.items():
        where = f"{path}.{k}" if path else str(k)
        if k not in base and not open_keys:
            raise ConfigError(f"{where}: unknown key (valid: {', '.join(base)})")
        if isinstance(base.get(k), dict) and isinstance(v, Mapping) and k not in REPLACE:
            _merge(base[k], v, where, open_keys=open_keys or k in OPEN)
        else:
            base[k] = copy.deepcopy(v)


def _int(v: Any, where: str, lo: int = 0) -> None:
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise ConfigError(f"{where}: must be an integer >= {lo}, got {v!r}")


def _seeds(v: Any, where: str) -> None:
    if not (isinstance(v, list) and v and all(isinstance(s, int) and s >= 0 for s in v)):
        raise ConfigError(f"{where}: must be a non-empty list of non-negative integers, got {v!r}")


def _task(name: str, data: Any) -> dict[str, Any]:
    import gymnasium as gym

    import amos_gym  # noqa: F401  (registers the ids)
    from amos_gym.neural.patterns import PATTERNS

    t = copy.deepcopy(TASK)
    _merge(t, data, f"tasks.{name}")
    w = f"tasks.{name}"
    if t["env_id"] not in gym.registry:
        raise ConfigError(f"{w}.env_id: unknown id {t['env_id']!r}")
    if (
        isinstance(t["seconds"], bool)
        or not isinstance(t["seconds"], int | float)
        or not (t["seconds"] > 0)
    ):
        raise ConfigError(f"{w}.seconds: must be > 0, got {t['seconds']!r}")
    if t["controller"] != "sensor" and t["controller"] not in PATTERNS:
        raise ConfigError(f"{w}.controller: must be 'sensor' or a Table 1 pattern, got "
                          f"{t['controller']!r}")  # fmt: skip
    _int(t["evolve"]["seeds"], f"{w}.evolve.seeds", 1)
    return t


def _contender(name: str, data: Any, tasks: Mapping[str, Any], root: Path) -> dict[str, Any]:
    c = copy.deepcopy(CONTENDER)
    _merge(c, data, f"contenders.{name}")
    w = f"contenders.{name}"
    if c["kind"] not in KINDS:
        raise ConfigError(f"{w}.kind: must be one of {list(KINDS)}, got {c['kind']!r}")
    c["tasks"] = list(tasks) if c["tasks"] is None else c["tasks"]
    for t in c["tasks"]:
        if t not in tasks:
            raise ConfigError(f"{w}.tasks: unknown task {t!r} (tasks: {', '.join(tasks)})")
    if c["kind"] == "paper":
        from amos_gym.experiments.presets import VARIANTS

        if c["preset"] not in VARIANTS:
            raise ConfigError(f"{w}.preset: must be one of {list(VARIANTS)}, got {c['preset']!r}")
    if c["kind"] in EVOLUTION:
        _int(c["popsize"], f"{w}.popsize", 2)
    if c["kind"] in RL:
        import importlib.util

        for pkg in ("stable_baselines3", "torch"):
            if importlib.util.find_spec(pkg) is None:
                raise ConfigError(f"{w}.kind: {c['kind']} needs {pkg}: pip install 'amos-gym[rl]'")
        if not c["hyperparams"]:
            raise ConfigError(f"{w}.hyperparams: an RL Zoo hyperparameter file is needed")
        path = (root / c["hyperparams"]).resolve()
        if not path.is_file():
            raise ConfigError(f"{w}.hyperparams: file {c['hyperparams']!r} not found")
        # relative to the working directory when under it: no machine path in a results folder
        try:
            c["hyperparams"] = str(path.relative_to(Path.cwd().resolve()))
        except ValueError:
            c["hyperparams"] = str(path)
        from amos_gym.bench import zoo

        for t in c["tasks"]:
            try:
                zoo.load(path, RL[c["kind"]], tasks[t]["env_id"])
            except ValueError as e:
                raise ConfigError(f"{w}.hyperparams: {e}") from None
    return c


def _read(path: Path, seen: tuple[Path, ...] = ()) -> dict[str, Any]:
    if not path.is_file():
        raise ConfigError(f"config file {str(path)!r} not found")
    if path in seen:
        raise ConfigError(f"{path}: base configs form a loop")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as e:
        raise ConfigError(f"{path}: not valid YAML ({e})") from None
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path}: must be a mapping")
    data = dict(data)
    if "base" in data:
        merged = _read((path.parent / str(data.pop("base"))).resolve(), (*seen, path))
        _merge(merged, data, "", open_keys=True)
        return merged
    return data


def resolve(data: Mapping[str, Any], root: Path, profile: str | None = None) -> dict[str, Any]:
    """A complete, validated config from ``data`` with ``profile`` (default: its own) applied;
    files it names are relative to ``root``."""
    cfg = copy.deepcopy(DEFAULTS)
    _merge(cfg, {k: v for k, v in data.items() if k != "base"}, "")
    name = profile or cfg["profile"]
    if name not in PROFILES:
        raise ConfigError(f"profile: must be one of {list(PROFILES)}, got {name!r}")
    if name in cfg["profiles"]:
        over = cfg["profiles"][name]
        _merge(cfg, {k: v for k, v in over.items() if k != "profiles"}, f"profiles.{name}")
    cfg["profile"] = name
    for k in ("workers", "budget", "checkpoint_every"):
        _int(cfg[k], k, 1)
    _seeds(cfg["train_seeds"], "train_seeds")
    ev = cfg["evaluation"]
    _int(ev["episodes"], "evaluation.episodes", 1)
    _int(ev["seed"], "evaluation.seed")
    _int(ev["arena_seed"], "evaluation.arena_seed")
    if not cfg["tasks"]:
        raise ConfigError("tasks: at least one task is needed")
    if not cfg["contenders"]:
        raise ConfigError("contenders: at least one contender is needed")
    cfg["tasks"] = {n: _task(n, t) for n, t in cfg["tasks"].items()}
    cfg["contenders"] = {
        n: _contender(n, c, cfg["tasks"], root) for n, c in cfg["contenders"].items()
    }
    from amos_gym.bench.conditions import conditions

    try:
        for t in cfg["tasks"].values():
            conditions(t["env_kwargs"], cfg["conditions"])
    except (ValueError, TypeError) as e:
        raise ConfigError(f"conditions: {e}") from None
    return cfg


def load_config(path: str | Path, profile: str | None = None) -> dict[str, Any]:
    """Read a YAML config (and its ``base``), apply the profile, validate."""
    p = Path(path).resolve()
    return resolve(_read(p), p.parent, profile)


def dump(cfg: Mapping[str, Any]) -> str:
    return yaml.safe_dump(dict(cfg), sort_keys=False)
