"""The evolution toolkit: configs, backends, exact resume, best.json round trips."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np
import pytest

from amos_gym.control import LocomotionPolicy
from amos_gym.neural.best import load_best
from amos_gym.rollout import evaluate, run_episode
from amos_gym.rollout import metrics as M
from evolve.backends import Backend, ProcessBackend
from evolve.cli import main as evolve_main
from evolve.config import ConfigError, load_config, resolve
from evolve.run import Run, make_task

REPO = Path(__file__).resolve().parents[1]
TINY = {
    "name": "tiny",
    "generations": 3,
    "task": {"env_id": "AmosWD06-v0", "seconds": 1.5, "controller": "forward"},
    "search": {"params": ["cpg"]},
    "strategy": {"name": "cmaes", "popsize": 6, "sigma0": 0.2},
    "evaluation": {"seeds": [0, 1], "heldout_seeds": [50], "chunk_size": 2},
}


def _figures(run_dir: Path) -> list[dict[str, str]]:
    """progress.csv without the wall time (the one column a machine changes)."""
    with open(run_dir / "progress.csv") as f:
        return [{k: v for k, v in row.items() if k != "wall_time"} for row in csv.DictReader(f)]


def test_config_validation_names_the_path(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"^strategy\.sigma0: must be > 0"):
        resolve({"strategy": {"sigma0": 0}})
    with pytest.raises(ConfigError, match=r"^strategy\.sigmaa: unknown key"):
        resolve({"strategy": {"sigmaa": 0.1}})
    with pytest.raises(ConfigError, match=r"^backend\.name: must be one of"):
        resolve(None, ["backend.name=cluster"])
    with pytest.raises(ConfigError, match=r"^task\.controller"):
        resolve({"task": {"controller": "moonwalk"}})
    with pytest.raises(ConfigError, match=r"^task\.objective"):
        resolve({"task": {"objective": "speed_of_light"}})
    with pytest.raises(ConfigError, match=r"^search\.params: 'cpg\.nothing_\*' names no"):
        resolve({"search": {"params": ["cpg.nothing_*"]}})
    with pytest.raises(ConfigError, match=r"^search\.start: no such file"):
        resolve({"search": {"start": str(tmp_path / "none.json")}})
    assert resolve(None, ["strategy.popsize=16"])["strategy"]["popsize"] == 16
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: !!python/object/apply:os.system ['echo pwned']\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_config(bad)
    smoke = load_config(REPO / "configs" / "smoke.yaml")
    assert smoke["strategy"]["name"] == "cmaes" and smoke["search"]["params"] == ["cpg"]


def test_same_seed_same_numbers_on_every_backend(tmp_path: Path) -> None:
    """Serial with one chunk per candidate vs a 2-worker pool with chunks of 4: identical."""
    a = Run.create(resolve(TINY, ["evaluation.chunk_size=1"]), tmp_path / "a", Backend())
    a.run(progress=False)
    b = Run.create(resolve(TINY), tmp_path / "b", ProcessBackend(2))
    b.run(progress=False)
    assert _figures(tmp_path / "a") == _figures(tmp_path / "b")
    best_a, best_b = (load_best(tmp_path / k / "best.json") for k in "ab")
    np.testing.assert_array_equal(best_a.params.values, best_b.params.values)
    other = Run.create(resolve(TINY, ["seed=1"]), tmp_path / "c", Backend())
    other.run(progress=False)
    assert _figures(tmp_path / "c") != _figures(tmp_path / "a")


def test_run_folder_and_best_round_trip(tmp_path: Path) -> None:
    cfg = resolve(TINY)
    run = Run.create(cfg, tmp_path / "r", Backend())
    best = run.run(progress=False)
    out = tmp_path / "r"
    for name in ("config.yaml", "versions.json", "progress.csv", "best.json"):
        assert (out / name).is_file()
    assert (out / "checkpoint" / "state.pkl").is_file()
    rows = _figures(out)
    assert [int(r["generation"]) for r in rows] == [1, 2, 3]
    assert int(rows[-1]["evaluations"]) == 3 * 6 * 2
    # Untouched parameters stay at the paper's values; searched ones inside their bounds.
    from amos_gym.neural import ParameterSet

    paper = ParameterSet()
    for n in paper.names:
        if not n.startswith("cpg."):
            assert best.params[n] == paper[n]
        else:
            spec = paper.specs[paper.names.index(n)]
            assert spec.low <= best.params[n] <= spec.high
    # evaluate and the policy read best.json and reproduce the recorded fitness.
    task = make_task(cfg, paper)
    ev = evaluate(task, [out / "best.json"], seeds=cfg["evaluation"]["seeds"])
    assert ev.fitness[0] == best.meta["fitness"]
    held = evaluate(task, [out / "best.json"], seeds=cfg["evaluation"]["heldout_seeds"])
    assert held.fitness[0] == best.meta["heldout_fitness"]
    env = task.make_env()
    tr = run_episode(env, LocomotionPolicy.from_best(out / "best.json", pattern="forward"), 0,
                     steps=task.steps)  # fmt: skip
    assert M.forward_velocity(tr) == ev.metrics["forward_velocity"][0, 0]


def test_random_search_baseline(tmp_path: Path) -> None:
    run = Run.create(resolve(TINY, ["strategy.name=random"]), tmp_path / "r", Backend())
    best = run.run(progress=False)
    assert np.isfinite(best.meta["fitness"]) and len(_figures(tmp_path / "r")) == 3


def _die_once(job: tuple[str, int]) -> int:
    marker, value = job
    if value == 1 and not Path(marker).exists():
        Path(marker).write_text("died")
        os._exit(1)  # a worker dies in the middle of a generation
    return value * value


def test_worker_death_is_retried_and_logged(tmp_path: Path) -> None:
    be = ProcessBackend(2, retries=2)
    marker = str(tmp_path / "marker")
    try:
        assert be.map(_die_once, [(marker, v) for v in range(5)]) == [0, 1, 4, 9, 16]
    finally:
        be.close()
    assert Path(marker).exists() and any("worker died" in e for e in be.events)


def test_sigkill_mid_generation_then_resume_is_exact(tmp_path: Path) -> None:
    cfg = dict(TINY, generations=5)
    ref = Run.create(resolve(cfg), tmp_path / "ref", Backend())
    ref.run(progress=False)
    yaml_path = tmp_path / "cfg.yaml"
    import yaml

    yaml_path.write_text(yaml.safe_dump(cfg))
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "evolve.cli", str(yaml_path), "--out", str(out), "--quiet"]
    proc = subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline:  # wait until two generations are checkpointed
        if (out / "progress.csv").exists() and len(_figures(out)) >= 2:
            break
        time.sleep(0.02)
    time.sleep(0.3)  # into the next generation
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = len(_figures(out))
    assert 2 <= done < 5
    assert evolve_main(["--resume", str(out), "--quiet"]) == 0
    assert _figures(out) == _figures(tmp_path / "ref")
    assert (out / "best.json").read_text() == (tmp_path / "ref" / "best.json").read_text()


def test_cli_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert evolve_main([str(tmp_path / "missing.yaml")]) == 2
    assert "not found" in capsys.readouterr().err
    assert evolve_main([str(REPO / "configs" / "smoke.yaml"), "--set", "strategy.sigma0=-1"]) == 2
    assert "strategy.sigma0: must be > 0" in capsys.readouterr().err
    assert evolve_main(["--resume", str(tmp_path)]) == 2


def test_ens3_run_grows_the_preprocessing_from_empty(tmp_path: Path) -> None:
    """ENS3 through the run loop: NP3 and NP4 start empty, everything else stays frozen, and
    the evolved network round-trips through best.json into the policy and evaluate."""
    from amos_gym.control import SensorDrivenPolicy
    from amos_gym.neural import build_network

    cfg = resolve(
        {
            "name": "ens3",
            "generations": 3,
            "task": {
                "env_id": "AmosWD06Obstacles-v0",
                "seconds": 1.5,
                "controller": "sensor",
                "objective": {"path_length": 1.0, "collision_events": -0.1},
                "env_kwargs": {"sensor_noise": 0.05},
            },
            "search": {"empty": ["np3", "np4"]},
            "strategy": {"name": "ens3", "popsize": 6, "p_insert_neuron": 0.5},
            "evaluation": {"seeds": [0], "heldout_seeds": [7], "chunk_size": 3},
        }
    )
    best = Run.create(cfg, tmp_path / "e", Backend()).run(progress=False)
    assert best.network is not None
    paper, _ = build_network(6, sensor_driven=True)
    for name, n in paper.neurons.items():
        if n.module in ("cpg", "psn", "vrn", "motor", "np1", "np2"):
            assert best.network.neurons[name] == n
            incoming = {k: s for k, s in paper.synapses.items() if k[1] == name}
            assert {k: s for k, s in best.network.synapses.items() if k[1] == name} == incoming
    assert "NP3.h1" not in best.network.neurons  # the module started empty
    task = make_task(cfg, best.params)
    ev = evaluate(task, [tmp_path / "e" / "best.json"], seeds=[0])
    assert ev.fitness[0] == best.meta["fitness"]
    env = task.make_env()
    policy = SensorDrivenPolicy.from_best(
        tmp_path / "e" / "best.json", observation_structure=env.unwrapped.observation_structure
    )
    tr = run_episode(env, policy, 0, steps=task.steps)
    assert M.path_length(tr) == ev.metrics["path_length"][0, 0]


def test_amos_evolve_subcommand_and_core_never_imports_evolve(tmp_path: Path) -> None:
    import ast

    from amos_gym.cli import main as amos_main

    assert amos_main(["evolve", "--resume", str(tmp_path)]) == 2
    for path in (REPO / "amos_gym").rglob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            if any(n == "evolve" or n.startswith("evolve.") for n in names):
                # only the subcommand, inside its run(): never at import time
                assert path.name == "evolve.py" and node.col_offset > 0, path
