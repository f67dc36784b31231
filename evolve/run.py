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
- ``snapshots/<steps>.json`` (with ``snapshots``): ``best.json`` as it stood after the first
  generation whose cumulative env steps reached ``<steps>``, and ``snapshots/index.json``
  (budget, env steps, wall time and generation of each);
- ``best.json``: the best candidate so far with its held-out fitness, in the versioned format
  of :mod:`amos_gym.neural.best`: the one the strategy ranks first (CMA-ES, random search: the
  highest training fitness; ENS3: the highest fitness minus the size cost, its meta records
  ``fitness`` (raw), ``selection_score`` and ``size_cost``).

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
import pickle
import platform
import time
from collections.abc import Mapping
from importlib import metadata
from pathlib import Path
from typing import Any

from amos_gym.neural import ParameterSet
from amos_gym.neural.best import Best, load_best
from amos_gym.records import atomic_write
from amos_gym.rollout import Task
from evolve.backends import make_backend
from evolve.config import EvolveConfig, dump, resolve, upgrade
from evolve.fitness import Fitness
from evolve.space import start_params
from evolve.strategies import STRATEGIES, Problem, Strategy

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
#: v1: the config as a plain dict with one flat strategy section (read by :func:`upgrade`)
CHECKPOINT_FORMAT = "amos-gym/evolve-checkpoint-v2"


def versions() -> dict[str, str]:
    out = {"python": platform.python_version(), "machine": platform.machine()}
    for pkg in ("amos-gym", "numpy", "mujoco", "gymnasium", "cma", "ray"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            pass
    return out


def make_tasks(cfg: EvolveConfig, base: ParameterSet) -> list[Task]:
    """The config's tasks: one per env id (one parameter set for several robots)."""
    t = cfg.task
    return [
        Task(i, float(t.seconds), t.controller, t.objective, dict(t.env_kwargs), base, t.reflexes)
        for i in cfg.env_ids
    ]


def make_task(cfg: EvolveConfig, base: ParameterSet) -> Task:
    """The config's (first) task."""
    return make_tasks(cfg, base)[0]


def _robot(task: Task) -> str:
    import gymnasium as gym

    return str(gym.spec(task.env_id).kwargs["robot"])


def make_strategy(cfg: EvolveConfig, problem: Problem) -> Strategy:
    """The config's strategy (the class registered under ``strategy.name``)."""
    return STRATEGIES[cfg.strategy.name].create(cfg.strategy, problem)


class Run:
    """One evolution run in a folder (see the module docstring)."""

    def __init__(self, cfg: EvolveConfig | Mapping[str, Any], out: str | Path,
                 backend: Any = None) -> None:  # fmt: skip
        self.cfg = cfg if isinstance(cfg, EvolveConfig) else resolve(cfg)
        cfg = self.cfg
        self.out = Path(out)
        self.base = start_params(cfg.search.start)
        self.tasks = make_tasks(cfg, self.base)
        self.task = self.tasks[0]
        self.robot = _robot(self.task)
        self.problem = Problem(self.base, cfg.search, self.robot, cfg.seed)
        b = cfg.backend
        self.backend = backend or make_backend(b.name, b.workers, b.retries, b.address)
        ev = cfg.evaluation
        self.fitness = Fitness(self.tasks, self.backend, ev.chunk_size, ev.threads)
        self.strategy = make_strategy(cfg, self.problem)
        self.rows: list[dict[str, Any]] = []
        self.evaluations = 0
        self.env_steps = 0
        self.wall = 0.0
        self.cpu = 0.0  # this process's CPU seconds in the generations (all sessions)
        self.best: dict[str, Any] | None = None  # candidate, fitness, heldout, generation
        self.saved = 0  # generations in the checkpoint on disk

    # ------------------------------------------------------------------ folder
    @classmethod
    def create(cls, cfg: EvolveConfig | Mapping[str, Any], out: str | Path,
               backend: Any = None) -> Run:  # fmt: skip
        out = Path(out)
        if (out / CHECKPOINT).exists():
            raise FileExistsError(f"{out} holds a run already; resume it with --resume {out}")
        (out / CHECKPOINT.parent).mkdir(parents=True, exist_ok=True)
        run = cls(cfg, out, backend)
        atomic_write(out / "config.yaml", dump(run.cfg))
        atomic_write(out / "versions.json", json.dumps(versions(), indent=1))
        return run

    @staticmethod
    def load_checkpoint(out: str | Path) -> tuple[dict[str, Any], EvolveConfig]:
        """(the checkpoint's state, its config) of the run folder ``out`` (a checkpoint of this
        version or of the previous one, whose config was a plain dict)."""
        path = Path(out) / CHECKPOINT
        if not path.is_file():
            raise FileNotFoundError(f"no checkpoint in {out} ({CHECKPOINT})")
        with open(path, "rb") as f:  # a file in the folder the user named
            state = pickle.load(f)
        config = state["config"]
        if state.get("format") != CHECKPOINT_FORMAT:  # v1
            config = upgrade(config)
        return state, resolve(config)

    @classmethod
    def resume(cls, out: str | Path, backend: Any = None) -> Run:
        """The run of the checkpoint in ``out``, ready to continue exactly."""
        out = Path(out)
        state, cfg = cls.load_checkpoint(out)
        run = cls(cfg, out, backend)
        run.strategy = type(run.strategy).from_state(state["strategy"], run.problem)
        for k in ("rows", "evaluations", "env_steps", "wall", "best"):
            setattr(run, k, state[k])
        run.cpu = float(state.get("cpu", 0.0))  # absent from older checkpoints
        run.saved = len(run.rows)
        return run

    def checkpoint(self) -> None:
        state = {
            "format": CHECKPOINT_FORMAT,
            "config": self.cfg.model_dump(mode="json"),
            "strategy": self.strategy.state(),
            "rows": self.rows,
            "evaluations": self.evaluations,
            "env_steps": self.env_steps,
            "wall": self.wall,
            "cpu": self.cpu,
            "best": self.best,
            "events": list(self.backend.events),
        }
        atomic_write(self.out / CHECKPOINT, pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL))
        self.saved = len(self.rows)

    def write_progress(self) -> None:
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        for row in self.rows:
            w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
        atomic_write(self.out / "progress.csv", buf.getvalue())

    def finished(self) -> bool:
        """Every generation run, or the env-step budget reached."""
        g, budget = self.cfg.generations, self.cfg.budget
        return (g is not None and len(self.rows) >= g) or (
            budget is not None and self.env_steps >= budget
        )

    def write_snapshots(self) -> None:
        """The best so far as ``snapshots/<s>.json`` for every snapshot ``s`` the run's env steps
        reached, unless already kept (written before the checkpoint: a repeated generation
        writes the same file)."""
        due = [s for s in self.cfg.snapshots if self.env_steps >= s]
        folder = self.out / "snapshots"
        new = [s for s in due if not (folder / f"{s}.json").is_file()]
        if not new:
            return
        index_file = folder / "index.json"
        index = json.loads(index_file.read_text()) if index_file.is_file() else []
        for s in new:
            self.write_best(folder / f"{s}.json")
            index.append(
                {
                    "budget": s,
                    "env_steps": self.env_steps,
                    "wall_time": round(self.wall, 3),
                    "cpu_time": round(self.cpu, 3),
                    "generation": len(self.rows),
                }
            )
        atomic_write(index_file, json.dumps(index, indent=1) + "\n")

    def write_best(self, path: Path | None = None) -> None:
        b = self.best
        cand, fit = b["candidate"], b["fitness"]
        params, net = self.strategy.export(cand)
        meta = {
            "task": self.cfg.task.model_dump(mode="json"),
            "fitness": fit,
            **self.strategy.best_meta(cand, fit),
            "heldout_fitness": b["heldout"],
            "seeds": list(self.cfg.evaluation.seeds),
            "heldout_seeds": list(self.cfg.evaluation.heldout_seeds),
            "generation": b["generation"],
            "strategy": self.cfg.strategy.name,
            "searched": self.strategy.searched,
            "run": self.cfg.name,
        }
        text = Best(self.robot, params, net, meta).to_json()
        atomic_write(path or self.out / "best.json", text + "\n")

    # ------------------------------------------------------------------ loop
    def step(self) -> dict[str, Any]:
        """One generation: ask, evaluate, tell; the candidate the strategy's selection ranks
        first is measured on the held-out seeds and, when it ranks above the best so far (the
        strategy's ``rank_key``), becomes the best. Returns the progress row."""
        t0, c0 = time.perf_counter(), time.process_time()
        s, ev = self.strategy, self.cfg.evaluation
        cands = s.ask()
        res = self.fitness([s.phenotype(x) for x in cands], ev.seeds)
        s.tell(res.fitness)
        lead, lead_f = s.leader()
        held = self.fitness([s.phenotype(lead)], ev.heldout_seeds)
        self.evaluations += len(cands) * len(ev.seeds)
        self.env_steps += res.env_steps + held.env_steps
        b = self.best
        if b is None or s.rank_key(lead, lead_f) > s.rank_key(b["candidate"], b["fitness"]):
            self.best = {
                "candidate": lead,
                "fitness": lead_f,
                "heldout": float(held.fitness[0]),
                "generation": s.generation,
            }
        self.wall += time.perf_counter() - t0
        self.cpu += time.process_time() - c0
        row = {
            "generation": s.generation,
            "evaluations": self.evaluations,
            "env_steps": self.env_steps,
            "best": lead_f,
            "mean": float(res.fitness.mean()),
            "heldout_best": float(held.fitness[0]),
            "spread": s.spread,
            "wall_time": round(self.wall, 3),
        }
        self.rows.append(row)
        return row

    def run(self, progress: bool = True) -> Best:
        """Run the remaining generations; returns the best candidate. A KeyboardInterrupt
        leaves the folder at its last checkpoint (``--resume`` continues it)."""
        from tqdm import tqdm

        total = self.cfg.generations
        writer = self._tensorboard()
        bar = tqdm(total=total, initial=len(self.rows), desc=self.cfg.name, unit="gen",
                   disable=None if progress else True)  # fmt: skip
        try:
            while not self.finished():
                row = self.step()
                self.write_snapshots()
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
        return load_best(self.out / "best.json")

    def _tensorboard(self) -> Any:
        try:
            from torch.utils.tensorboard import SummaryWriter
        except ImportError:  # optional: the rl extra installs it
            return None
        return SummaryWriter(str(self.out / "tb"), purge_step=len(self.rows) + 1)
