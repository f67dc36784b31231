"""Runs sized in env steps: a budget ends the run at the generation that reaches it, snapshots
keep the best at given env steps, and both survive a resume; ENS3's emptied modules can hold
the paper network's resting outputs, so that the start network walks."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import amos_gym  # noqa: F401
from amos_gym.neural import build_network
from amos_gym.neural.emptied import empty_modules, module_outputs, resting_outputs
from amos_gym.rollout import Task, evaluate
from evolve.api import evolve
from evolve.config import resolve
from evolve.run import Run

TINY = {
    "name": "tiny",
    "task": {"env_id": "AmosWD06-v0", "seconds": 1.5, "controller": "forward"},
    "search": {"params": ["cpg"]},
    "strategy": {"name": "cmaes", "popsize": 6, "sigma0": 0.2},
    "evaluation": {"seeds": [0, 1], "heldout_seeds": [50], "chunk_size": 2},
}


def _steps(run_dir: Path) -> list[int]:
    import csv

    with open(run_dir / "progress.csv") as f:
        return [int(r["env_steps"]) for r in csv.DictReader(f)]


def test_generations_default_and_budget_validation() -> None:
    assert resolve(TINY).generations == 10
    assert resolve({**TINY, "budget": 1000}).generations is None
    assert resolve({**TINY, "snapshots": [900, 300, 300]}).snapshots == [300, 900]
    from evolve.config import ConfigError

    with pytest.raises(ConfigError, match="budget"):
        resolve({**TINY, "budget": 0})


def test_budget_ends_at_the_generation_that_reaches_it(tmp_path: Path) -> None:
    res = evolve({**TINY, "budget": 1000, "snapshots": [500, 1000]}, tmp_path / "a")
    steps = _steps(tmp_path / "a")
    assert steps[-1] >= 1000 > steps[-2]  # the whole budget, and not one generation more
    assert res.env_steps == steps[-1] and res.cpu_time > 0
    index = json.loads((tmp_path / "a" / "snapshots" / "index.json").read_text())
    assert [s["budget"] for s in index] == [500, 1000]
    for s in index:  # kept after the first generation that reached it
        g = s["generation"]
        assert steps[g - 1] == s["env_steps"] >= s["budget"]
        assert g == 1 or steps[g - 2] < s["budget"]
    # a snapshot is the best.json of a run stopped at that generation
    g500 = index[0]["generation"]
    evolve({**TINY, "generations": g500}, tmp_path / "b")
    a = json.loads((tmp_path / "a" / "snapshots" / "500.json").read_text())
    b = json.loads((tmp_path / "b" / "best.json").read_text())
    a["meta"].pop("run", None), b["meta"].pop("run", None)
    assert a["values"] == b["values"] and a["meta"]["fitness"] == b["meta"]["fitness"]


def test_snapshots_survive_a_resume(tmp_path: Path) -> None:
    cfg = {**TINY, "budget": 1000, "snapshots": [500]}
    evolve(cfg, tmp_path / "whole")
    run = Run.create(resolve(cfg), tmp_path / "split")  # one generation, then "killed"
    run.step()
    run.write_snapshots()
    run.checkpoint()
    run.backend.close()
    evolve(cfg, tmp_path / "split", resume=True)
    for name in ("snapshots/500.json", "best.json"):
        whole = json.loads((tmp_path / "whole" / name).read_text())
        split = json.loads((tmp_path / "split" / name).read_text())
        assert whole["values"] == split["values"], name
    assert _steps(tmp_path / "whole") == _steps(tmp_path / "split")


def test_emptied_modules_holding_their_rest_outputs_walk() -> None:
    """NP3/NP4 emptied with ``empty_outputs: rest`` walk as the paper's network does in the
    open; emptied to zero they do not (the old ENS3 start on obstacles)."""
    net, _ = build_network(6, sensor_driven=True)
    names = module_outputs(net, ["np3", "np4"])
    assert "NP4.o1" in names
    rest = resting_outputs(6, names)
    assert rest["NP4.o1"] < -0.99  # NP4's hysteresis rests low with nothing sensed
    task = Task("AmosWD06-v0", 6.0, "sensor")
    nets = [net, empty_modules(net, ["np3", "np4"], rest), empty_modules(net, ["np3", "np4"])]
    v = np.array([evaluate(task, [n], [0, 1], threads=1).metrics["forward_velocity"].mean()
                  for n in nets])  # fmt: skip
    assert v[0] > 0.04
    assert abs(v[1] - v[0]) < 0.2 * v[0]
    assert v[2] < 0.1 * v[0]
    assert np.all(np.isfinite(v))
