"""An evolution run: a folder, a generation loop, atomic checkpoints and exact resume.

A run folder holds:

- ``config.yaml`` (the resolved config) and ``versions.json`` (the library versions);
- ``checkpoint/state.pkl``: after every generation, written to a temporary file and renamed
  into place (atomic), with the strategy state, every RNG state (the strategy's generators and
  NumPy's global one that pycma uses), the generation, the evaluation and step counts, the
  progress rows and the best so far. It is loaded only from the folder the user names with
  ``--resume``;
- ``progress.csv``: generation, evaluations, env_steps, best, mean, heldout_best, spread (CMA-ES
  sigma, or the best network's size for ENS3), wall_time;
- ``tb/``: TensorBoard events (when ``tensorboard`` is installed);
- ``best.json``: the best candidate so far (by training fitness) with its held-out fitness, in
  the versioned format of :mod:`amos_gym.neural.best`.

Each generation: ask, evaluate on the training seeds, tell; the generation's best is then
re-evaluated on the held-out seeds, and both figures are logged. A run killed at any point
(SIGKILL included) and resumed repeats the unfinished generation from the checkpoint and ends
with the same ``best.json`` and ``progress.csv`` figures as an uninterrupted run (all but
``wall_time``).
"""

from __future__ import annotations

import csv
import io
import json
import os
import pickle
import platform
import time
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from amos_gym.neural import Network, ParameterSet
from amos_gym.neural.best import Best
from amos_gym.robots import get_robot
from amos_gym.rollout import Task
from evolve import config as C
from evolve.backends import make_backend
from evolve.fitness import Fitness
from evolve.space import SearchSpace, start_params
from evolve.strategies import CMAES, RandomSearch, Strategy

COLUMNS = (
    "generation",
    "evaluations",
    "env_steps",
    "best",
    "mean",
    "heldout_best",
    "spread",
    "wall_time",
)
CHECKPOINT = Path("checkpoint") / "state.pkl"


def versions() -> dict[str, str]:
    out = {"python": platform.python_version(), "machine": platform.machine()}
    for pkg in ("amos-gym", "numpy", "mujoco", "gymnasium", "cma", "ray"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            pass
    return out


def atomic_write(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def make_tasks(cfg: dict[str, Any], base: ParameterSet) -> list[Task]:
    """The config's tasks: one per env id (one parameter set for several robots)."""
    t = cfg["task"]
    ids = [t["env_id"]] if isinstance(t["env_id"], str) else list(t["env_id"])
    return [
        Task(i, float(t["seconds"]), t["controller"], t["objective"], dict(t["env_kwargs"]), base)
        for i in ids
    ]


def make_task(cfg: dict[str, Any], base: ParameterSet) -> Task:
    """The config's (first) task."""
    return make_tasks(cfg, base)[0]


def _robot(task: Task) -> str:
    import gymnasium as gym

    return str(gym.spec(task.env_id).kwargs["robot"])


def make_strategy(
    cfg: dict[str, Any], space: SearchSpace | None, robot: str, base: ParameterSet | None = None
) -> Strategy:
    s = cfg["strategy"]
    seed = int(cfg["seed"])
    if s["name"] == "cmaes":
        return CMAES(
            space.start(), s["sigma0"], s["popsize"], seed, s["restarts"], s["max_restarts"]
        )
    if s["name"] == "random":
        return RandomSearch(space.dim, s["popsize"], seed)
    from amos_gym.neural import build_network
    from evolve.ens3 import ENS3, ENS3Config

    net, _ = build_network(get_robot(robot).n_legs, sensor_driven=True)
    empty = cfg["search"]["empty"]
    net = empty_modules(net, [empty] if isinstance(empty, str) else empty)
    keys = ("selection_pressure", "elite", "reevaluate_elite", "neuron_cost", "synapse_cost",
            "p_insert_neuron", "p_delete_neuron", "p_insert_synapse", "p_delete_synapse",
            "p_weight", "p_bias", "sigma", "max_hidden", "w_max")  # fmt: skip
    ens_cfg = ENS3Config(population=s["popsize"], **{k: s[k] for k in keys})
    frozen = cfg["search"]["frozen"]
    from amos_gym.contract import motor_names

    return ENS3(
        net,
        ens_cfg,
        frozen=[frozen] if isinstance(frozen, str) else frozen,
        seed=seed,
        # the controller reads the motor neurons: never delete them when the motor layer evolves
        protected=[m for m in motor_names(get_robot(robot).n_legs) if m in net.neurons],
        params=ParameterSet().to_dict() if base is None else base.to_dict(),
    )


def empty_modules(net: Network, modules: list[str]) -> Network:
    """A copy of ``net`` whose ``modules`` keep only their outputs: the neurons that feed a
    neuron of another module (e.g. NP4.o1 -> I5), with bias 0 and no incoming synapses; every
    other neuron of those modules goes. ENS3 then grows the modules from nothing."""
    out = net.copy()
    inside = {n.name for n in out.neurons.values() if n.module in modules}
    keep = {s.pre for s in out.synapses.values() if s.pre in inside and s.post not in inside}
    for name in sorted(inside - keep):
        out.remove_neuron(name)
    for key in [k for k in out.synapses if k[1] in keep]:
        out.remove_synapse(*key)
    for name in keep:
        out.set_transfer(name, out.neurons[name].transfer, bias=0.0)
    return out


class Run:
    """One evolution run in a folder (see the module docstring)."""

    def __init__(self, cfg: dict[str, Any], out: str | Path, backend: Any = None) -> None:
        self.cfg = cfg
        self.out = Path(out)
        self.base = start_params(cfg["search"]["start"])
        self.tasks = make_tasks(cfg, self.base)
        self.task = self.tasks[0]
        self.robot = _robot(self.task)
        self.structure = cfg["strategy"]["name"] == "ens3"
        self.space = None if self.structure else SearchSpace(cfg["search"]["params"], self.base)
        b = cfg["backend"]
        self.backend = backend or make_backend(b["name"], b["workers"], b["retries"], b["address"])
        ev = cfg["evaluation"]
        self.fitness = Fitness(self.tasks, self.backend, ev["chunk_size"], ev["threads"])
        self.strategy = make_strategy(cfg, self.space, self.robot, self.base)
        self.rows: list[dict[str, Any]] = []
        self.evaluations = 0
        self.env_steps = 0
        self.wall = 0.0
        self.best: dict[str, Any] | None = None  # candidate, fitness, heldout, generation

    # ------------------------------------------------------------------ folder
    @classmethod
    def create(cls, cfg: dict[str, Any], out: str | Path, backend: Any = None) -> Run:
        out = Path(out)
        if (out / CHECKPOINT).exists():
            raise FileExistsError(f"{out} holds a run already; resume it with --resume {out}")
        (out / CHECKPOINT.parent).mkdir(parents=True, exist_ok=True)
        run = cls(cfg, out, backend)
        atomic_write(out / "config.yaml", C.dump(cfg).encode())
        atomic_write(out / "versions.json", json.dumps(versions(), indent=1).encode())
        return run

    @classmethod
    def resume(cls, out: str | Path, backend: Any = None) -> Run:
        out = Path(out)
        path = out / CHECKPOINT
        if not path.is_file():
            raise FileNotFoundError(f"no checkpoint in {out} ({CHECKPOINT})")
        with open(path, "rb") as f:  # a file in the folder the user named
            state = pickle.load(f)
        run = cls(state["config"], out, backend)
        run.strategy = type(run.strategy).from_state(state["strategy"])
        for k in ("rows", "evaluations", "env_steps", "wall", "best"):
            setattr(run, k, state[k])
        return run

    def checkpoint(self) -> None:
        state = {
            "format": "amos-gym/evolve-checkpoint-v1",
            "config": self.cfg,
            "strategy": self.strategy.state(),
            "rows": self.rows,
            "evaluations": self.evaluations,
            "env_steps": self.env_steps,
            "wall": self.wall,
            "best": self.best,
            "events": list(self.backend.events),
        }
        atomic_write(self.out / CHECKPOINT, pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL))

    def write_progress(self) -> None:
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        for row in self.rows:
            w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
        atomic_write(self.out / "progress.csv", buf.getvalue().encode())

    def write_best(self) -> None:
        b = self.best
        cand = b["candidate"]
        params = self.base if self.structure else self.space.params(cand)
        net = cand if self.structure else None
        meta = {
            "task": {k: v for k, v in self.cfg["task"].items()},
            "fitness": b["fitness"],
            "heldout_fitness": b["heldout"],
            "seeds": list(self.cfg["evaluation"]["seeds"]),
            "heldout_seeds": list(self.cfg["evaluation"]["heldout_seeds"]),
            "generation": b["generation"],
            "strategy": self.cfg["strategy"]["name"],
            "searched": list(self.space.names) if self.space else "structure",
            "run": self.cfg["name"],
        }
        text = Best(self.robot, params, net, meta).to_json()
        atomic_write(self.out / "best.json", (text + "\n").encode())

    # ------------------------------------------------------------------ loop
    def _population(self, cands: list[Any]) -> list[ParameterSet | Network]:
        return list(cands) if self.structure else [self.space.params(x) for x in cands]

    def step(self) -> dict[str, Any]:
        """One generation; returns its progress row."""
        t0 = time.perf_counter()
        cands = self.strategy.ask()
        res = self.fitness(self._population(cands), self.cfg["evaluation"]["seeds"])
        self.strategy.tell(res.fitness)
        i = int(np.argmax(res.fitness))
        held = self.fitness(self._population([cands[i]]), self.cfg["evaluation"]["heldout_seeds"])
        self.evaluations += len(cands) * len(self.cfg["evaluation"]["seeds"])
        self.env_steps += res.env_steps + held.env_steps
        if self.best is None or res.fitness[i] > self.best["fitness"]:
            self.best = {
                "candidate": cands[i],
                "fitness": float(res.fitness[i]),
                "heldout": float(held.fitness[0]),
                "generation": self.strategy.generation,
            }
        if self.structure:  # the best network's size: hidden neurons + evolvable synapses
            spread = float(sum(self.strategy.size(self.best["candidate"])))
        else:
            spread = self.strategy.spread
        self.wall += time.perf_counter() - t0
        row = {
            "generation": self.strategy.generation,
            "evaluations": self.evaluations,
            "env_steps": self.env_steps,
            "best": float(res.fitness[i]),
            "mean": float(res.fitness.mean()),
            "heldout_best": float(held.fitness[0]),
            "spread": spread,
            "wall_time": round(self.wall, 3),
        }
        self.rows.append(row)
        return row

    def run(self, progress: bool = True) -> Best:
        """Run the remaining generations; returns the best candidate."""
        from tqdm import tqdm

        total = int(self.cfg["generations"])
        writer = self._tensorboard()
        bar = tqdm(total=total, initial=len(self.rows), desc=self.cfg["name"], unit="gen",
                   disable=None if progress else True)  # fmt: skip
        try:
            while len(self.rows) < total:
                row = self.step()
                self.checkpoint()  # first: a kill after this point loses nothing
                self.write_progress()
                self.write_best()
                if writer is not None:
                    g = row["generation"]
                    for k in ("best", "mean", "heldout_best", "spread"):
                        writer.add_scalar(f"fitness/{k}" if k != "spread" else k, row[k], g)
                    writer.add_scalar("env_steps", row["env_steps"], g)
                    writer.flush()
                rate = row["evaluations"] / max(row["wall_time"], 1e-9)
                bar.set_postfix(best=f"{self.best['fitness']:.4g}", evals_per_s=f"{rate:.1f}")
                bar.update(1)
        finally:
            bar.close()
            if writer is not None:
                writer.close()
            self.backend.close()
        from amos_gym.neural.best import load_best

        return load_best(self.out / "best.json")

    def _tensorboard(self) -> Any:
        try:
            from torch.utils.tensorboard import SummaryWriter
        except ImportError:  # optional: the rl extra installs it
            return None
        return SummaryWriter(str(self.out / "tb"), purge_step=len(self.rows) + 1)
