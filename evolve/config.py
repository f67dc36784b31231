"""Evolution configs: YAML (safe loader), validated before anything runs.

Every key has a type, a default and a check; an unknown key or a bad value fails with its
dotted path (``strategy.sigma0: must be > 0``). ``--set KEY=VALUE`` overrides go through the
same validation (the value is read as YAML, so ``--set strategy.popsize=16`` is an int).

Sections (defaults in :data:`SCHEMA`): ``name``, ``seed``, ``generations``; ``task`` (the
``amos_gym.rollout.Task``: ``env_id``, ``seconds``, ``controller``, ``objective``,
``env_kwargs``); ``search`` (``params``: groups or name patterns, ``start``: ``paper`` or a
params-v1 / best.json file; for ENS3 ``frozen`` modules); ``strategy`` (``name``: cmaes,
random or ens3, and its settings); ``evaluation`` (``seeds``, ``heldout_seeds``, ``threads``
per worker, ``chunk_size``); ``backend`` (``name``: serial, process or ray, ``workers``,
``address``, ``retries``).
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml


class ConfigError(ValueError):
    """A config problem; the message starts with the dotted path of the key."""


@dataclass(frozen=True)
class Field:
    default: Any
    check: Callable[[Any], str | None]  # None if fine, else the problem


def _int(lo: int | None = None) -> Callable[[Any], str | None]:
    def check(v: Any) -> str | None:
        if not isinstance(v, int) or isinstance(v, bool):
            return f"must be an integer, got {v!r}"
        if lo is not None and v < lo:
            return f"must be >= {lo}, got {v}"
        return None

    return check


def _positive(v: Any) -> str | None:
    if isinstance(v, bool) or not isinstance(v, int | float) or not v > 0:
        return f"must be > 0, got {v!r}"
    return None


def _number(v: Any) -> str | None:
    if isinstance(v, bool) or not isinstance(v, int | float):
        return f"must be a number, got {v!r}"
    return None


def _prob(v: Any) -> str | None:
    if _number(v) or not 0 <= v <= 1:
        return f"must be a probability in [0, 1], got {v!r}"
    return None


def _one_of(*values: Any) -> Callable[[Any], str | None]:
    def check(v: Any) -> str | None:
        return None if v in values else f"must be one of {list(values)}, got {v!r}"

    return check


def _str(v: Any) -> str | None:
    return None if isinstance(v, str) and v else f"must be a non-empty string, got {v!r}"


def _opt_str(v: Any) -> str | None:
    return None if v is None or isinstance(v, str) else f"must be a string or null, got {v!r}"


def _mapping(v: Any) -> str | None:
    return None if isinstance(v, Mapping) else f"must be a mapping, got {v!r}"


def _names(v: Any) -> str | None:
    if isinstance(v, str):
        return None
    if isinstance(v, Sequence) and v and all(isinstance(x, str) for x in v):
        return None
    return f"must be a name or a non-empty list of names, got {v!r}"


def _names_or_empty(v: Any) -> str | None:
    return None if v == [] else _names(v)


def _seeds(v: Any) -> str | None:
    if isinstance(v, Sequence) and v and all(isinstance(x, int) and x >= 0 for x in v):
        return None
    return f"must be a non-empty list of non-negative integers, got {v!r}"


def _objective(v: Any) -> str | None:
    from amos_gym.rollout import metrics

    try:
        if isinstance(v, Mapping) and not all(_number(w) is None for w in v.values()):
            return f"weights must be numbers, got {dict(v)!r}"
        metrics.spec_names(v if isinstance(v, str | Mapping) else str(v))
    except ValueError as e:
        return str(e)
    return None


SCHEMA: dict[str, Any] = {
    "name": Field("run", _str),
    "seed": Field(0, _int(0)),
    "generations": Field(10, _int(1)),
    "task": {
        "env_id": Field("AmosWD06-v0", _names),  # a list: one parameter set for every env
        "seconds": Field(10.0, _positive),
        "controller": Field("forward", _str),
        "objective": Field("forward_velocity", _objective),
        "env_kwargs": Field({}, _mapping),
    },
    "search": {
        "params": Field(["cpg"], _names),
        "start": Field("paper", _str),
        "frozen": Field(["inputs", "sensors", "cpg", "psn", "vrn", "motor", "np1", "np2"], _names),
        "empty": Field([], _names_or_empty),
    },
    "strategy": {
        "name": Field("cmaes", _one_of("cmaes", "random", "ens3")),
        "popsize": Field(8, _int(2)),
        "sigma0": Field(0.2, _positive),
        "restarts": Field(None, _one_of(None, "ipop", "bipop")),
        "max_restarts": Field(4, _int(0)),
        # ENS3 (strategy.name: ens3; popsize is its population N)
        "selection_pressure": Field(1.5, _number),
        "elite": Field(1, _int(0)),
        "reevaluate_elite": Field(False, _one_of(False, True)),
        "neuron_cost": Field(0.01, _number),
        "synapse_cost": Field(0.001, _number),
        "p_insert_neuron": Field(0.05, _prob),
        "p_delete_neuron": Field(0.05, _prob),
        "p_insert_synapse": Field(0.2, _prob),
        "p_delete_synapse": Field(0.1, _prob),
        "p_weight": Field(0.2, _prob),
        "p_bias": Field(0.2, _prob),
        "sigma": Field(0.3, _positive),
        "max_hidden": Field(20, _int(0)),
        "w_max": Field(10.0, _positive),
    },
    "evaluation": {
        "seeds": Field([0, 1], _seeds),
        "heldout_seeds": Field([1000, 1001], _seeds),
        "threads": Field(1, _int(1)),
        "chunk_size": Field(4, _int(1)),
    },
    "backend": {
        "name": Field("serial", _one_of("serial", "process", "ray")),
        "workers": Field(1, _int(1)),
        "address": Field(None, _opt_str),
        "retries": Field(2, _int(0)),
    },
}


def defaults(schema: Mapping[str, Any] = SCHEMA) -> dict[str, Any]:
    return {
        k: defaults(v) if isinstance(v, Mapping) else copy.deepcopy(v.default)
        for k, v in schema.items()
    }


def _merge(base: dict[str, Any], data: Mapping[str, Any], schema: Mapping[str, Any], path: str):
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path or 'config'}: must be a mapping, got {data!r}")
    for k, v in data.items():
        where = f"{path}.{k}" if path else str(k)
        if k not in schema:
            raise ConfigError(f"{where}: unknown key (valid: {', '.join(schema)})")
        sub = schema[k]
        if isinstance(sub, Mapping):
            _merge(base[k], v, sub, where)
        else:
            base[k] = v


def _validate(cfg: Mapping[str, Any], schema: Mapping[str, Any], path: str = "") -> None:
    for k, sub in schema.items():
        where = f"{path}.{k}" if path else k
        if isinstance(sub, Mapping):
            _validate(cfg[k], sub, where)
        else:
            problem = sub.check(cfg[k])
            if problem:
                raise ConfigError(f"{where}: {problem}")


def _check_task(cfg: dict[str, Any]) -> None:
    """Cross-field checks that need the rest of the project (the env id, the controller)."""
    import gymnasium as gym

    import amos_gym  # noqa: F401  (registers the ids)
    from amos_gym.neural.patterns import PATTERNS

    t = cfg["task"]
    for env_id in [t["env_id"]] if isinstance(t["env_id"], str) else t["env_id"]:
        if env_id not in gym.registry:
            raise ConfigError(f"task.env_id: unknown id {env_id!r}")
    if t["controller"] != "sensor" and t["controller"] not in PATTERNS:
        raise ConfigError(
            f"task.controller: must be 'sensor' or a Table 1 pattern ({', '.join(PATTERNS)}), "
            f"got {t['controller']!r}"
        )
    from evolve.space import SearchSpace, start_params

    try:
        base = start_params(cfg["search"]["start"])
        if cfg["strategy"]["name"] != "ens3":
            SearchSpace(cfg["search"]["params"], base)
    except ValueError as e:
        msg = str(e)
        raise ConfigError(msg if msg.startswith("search.") else f"search.start: {msg}") from None
    if cfg["strategy"]["name"] == "ens3" and not isinstance(t["env_id"], str):
        raise ConfigError("task.env_id: ens3 evolves one robot's network; give one id")
    if cfg["strategy"]["name"] == "ens3" and t["controller"] != "sensor":
        raise ConfigError("strategy.name: ens3 evolves the sensor-driven network; set "
                          "task.controller: sensor")  # fmt: skip


def parse_override(item: str) -> tuple[list[str], Any]:
    """``a.b=value`` -> (["a", "b"], value read as YAML)."""
    if "=" not in item:
        raise ConfigError(f"--set {item!r}: expected KEY=VALUE")
    key, _, raw = item.partition("=")
    return key.strip().split("."), yaml.safe_load(raw)


def resolve(data: Mapping[str, Any] | None, overrides: Sequence[str] = ()) -> dict[str, Any]:
    """A complete, validated config from (partial) ``data`` and ``--set`` overrides."""
    cfg = defaults()
    _merge(cfg, data or {}, SCHEMA, "")
    for item in overrides:
        keys, value = parse_override(item)
        nested: Any = value
        for k in reversed(keys):
            nested = {k: nested}
        _merge(cfg, nested, SCHEMA, "")
    _validate(cfg, SCHEMA)
    _check_task(cfg)
    return cfg


def load_config(path: str | Path, overrides: Sequence[str] = ()) -> dict[str, Any]:
    """Read a YAML config (safe loader) and resolve it."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"config file {str(path)!r} not found")
    try:
        data = yaml.safe_load(p.read_text())
    except yaml.YAMLError as e:
        raise ConfigError(f"{path}: not valid YAML ({e})") from None
    return resolve(data, overrides)


def dump(cfg: Mapping[str, Any]) -> str:
    return yaml.safe_dump(dict(cfg), sort_keys=False)
