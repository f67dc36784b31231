"""``best.json``: an evolved controller in a versioned file (``format: amos-gym/best``).

Written by evolution runs (``evolve/``) and read by the policies and by ``evaluate``:

- ``format``, ``format_version`` (1), ``robot`` (``wd06`` / ``wd08``);
- ``values``: every controller parameter by name (as in ``amos-gym/params-v1``);
- ``network``: the network graph (``Network.to_dict``) when the structure evolved, else null;
- ``meta``: free information (task, fitness, held-out fitness, generation, run; for ENS3
  also the selection score and the size cost).

A file with a network is one controller: its values alone would run the paper's network with
them. So every reader either takes both (:func:`load_best`, the policies' ``from_best`` and
``params=``, ``evaluate`` with paths) or refuses such a file (:func:`best_params`, which the
readers of parameter values alone go through).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from amos_gym.neural.graph import Network
from amos_gym.neural.params import ParameterSet, read_json

FORMAT = "amos-gym/best"
FORMAT_VERSION = 1


@dataclass
class Best:
    """An evolved controller: its parameters, its network when the structure evolved."""

    robot: str
    params: ParameterSet
    network: Network | None = None
    meta: dict[str, Any] = field(default_factory=dict)

    def to_json(self, path: str | Path | None = None) -> str:
        data = {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "robot": self.robot,
            "values": self.params.to_dict(),
            "network": None if self.network is None else self.network.to_dict(),
            "meta": self.meta,
        }
        text = json.dumps(data, indent=1, sort_keys=False)
        if path is not None:
            Path(path).write_text(text + "\n")
        return text


def is_best_file(path: str | Path) -> bool:
    """Whether ``path`` is a JSON file in this format."""
    try:
        return json.loads(Path(path).read_text()).get("format") == FORMAT
    except (OSError, ValueError, AttributeError):
        return False


def network_refusal(source: object) -> str:
    """The message of a refused best.json with a network (names the readers that take both)."""
    return (
        f"{source} holds an evolved network (structure evolution); its values alone would run "
        "the paper's network. Load the whole controller: LocomotionPolicy.from_best(path) / "
        "SensorDrivenPolicy.from_best(path), evaluate(task, [path]) or load_best(path)"
    )


def best_params(source: str | Path) -> ParameterSet:
    """The values of a ``best.json`` whose network did not evolve; a file with a network is
    refused (ValueError naming ``from_best``)."""
    best = load_best(source)
    if best.network is not None:
        raise ValueError(network_refusal(source))
    return best.params


def load_best(source: str | Path) -> Best:
    """Read a ``best.json`` (a path or its text); ValueError names what is wrong."""
    data = read_json(source, FORMAT)
    if data.get("format_version") != FORMAT_VERSION:
        raise ValueError(
            f"{FORMAT} format_version {data.get('format_version')!r} is not supported "
            f"(this amos-gym reads {FORMAT_VERSION})"
        )
    ps = ParameterSet.from_named(data["values"], "best file")
    net = None if data.get("network") is None else Network.from_dict(data["network"])
    return Best(str(data["robot"]), ps, net, dict(data.get("meta") or {}))
