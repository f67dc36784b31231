"""The kinds of contender a benchmark config can name, each one class in one registry.

A contender's ``kind`` (:data:`KINDS`) says how its jobs train and how the trained controller
is evaluated; everything else in the suite, the config checks and the report asks the kind:

- :class:`Stand` (``stand``): the start posture held (:class:`~amos_gym.control.stand.
  StandPolicy`), no training: the score 0 of the normalised scores;
- :class:`Paper` (``paper``): the paper's hand-set controller (a preset, optionally with the
  AMOS II reflexes), no training; the contender named ``paper`` is the score 1;
- :class:`Evolution` (``cmaes``, ``ens3``): a run of :func:`evolve.api.evolve` that ends with
  the generation reaching its budget, evaluated from its ``best.json`` (and its snapshots
  from ``snapshots/<steps>.json``);
- :class:`Learner` (``ppo``, ``sac``, ``residual``): SB3 training (:mod:`.agents`) from an RL
  Zoo hyperparameter file (:mod:`.zoo`), evaluated as a batched policy (snapshots from
  ``snapshots/<steps>/``).

Training env seeds: a job of training seed ``k`` draws its training episodes from
:func:`env_seeds` ``(k)``, a range of its own, disjoint from every other seed's and from the
held-out seeds (which lie below :data:`SEED_STRIDE`).

A new kind is one subclass here, added to :data:`KINDS`. The configs, jobs and records are plain
mappings (the resolved ``config.yaml``), so a results folder reads back without this module.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

#: What the evolution contenders maximise: the task's return, as RL does.
OBJECTIVE = "episode_return"

#: ``f(task, seeds, options, phases, snapshot) -> Evaluation`` of a trained contender
#: (``snapshot``: None for the final controller, else the env steps of a kept snapshot)
Evaluator = Callable[..., Any]

#: torch seed of the sampled-action side check (``record["sampled"]``, :mod:`.stochastic`)
SAMPLED_SEED = 0

#: Each training seed's env seeds lie in ``[SEED_STRIDE * (k + 1), SEED_STRIDE * (k + 2))``.
SEED_STRIDE = 1_000_000


def env_seeds(seed: int) -> range:
    """The env seeds of the training runs of training seed ``seed`` (disjoint per seed, and
    from the held-out episode seeds, which the config keeps below ``SEED_STRIDE``)."""
    base = SEED_STRIDE * (int(seed) + 1)
    return range(base, base + SEED_STRIDE)


@dataclass(frozen=True)
class Kind:
    """A kind of contender (see the module docstring)."""

    name: str
    #: job order among equals (lower first); see :func:`job_cost`
    cost: int = 0
    #: rough training env steps per CPU second on one core (the job order only)
    rate: float = 1000.0
    #: ``baseline``, ``paper``, ``evolution`` or ``rl``: how the report draws its learning curve
    family: ClassVar[str] = ""

    @property
    def trains(self) -> bool:
        return self.family in ("evolution", "rl")

    def controller(self, task: Mapping[str, Any]) -> str:
        """The controller the contender runs on ``task`` (a Table 1 pattern or ``sensor``)."""
        return str(task["controller"])

    def check(self, contender: Any, where: str) -> None:
        """Checks of a contender section (:class:`.config.Contender`) beyond its fields."""

    def train(self, cfg: Mapping[str, Any], job: Any, out: Path, steps: int) -> dict[str, Any]:
        """Train (or finish training) ``job`` in its folder; ``{env_steps, wall_time, budget,
        snapshots: [{budget, env_steps, wall_time}]}``."""
        return {"env_steps": 0, "wall_time": 0.0, "budget": 0, "snapshots": []}

    def evaluator(self, cfg: Mapping[str, Any], job: Any, out: Path) -> Evaluator:
        raise NotImplementedError

    def sampled_evaluator(self, cfg: Mapping[str, Any], job: Any, out: Path) -> Evaluator | None:
        """The evaluator with sampled actions (the side check of :mod:`.stochastic`), for the
        kinds whose policy has action noise; None for the others."""
        return None


def budget(cfg: Mapping[str, Any], job: Any) -> int:
    """The env-step budget of ``job``."""
    return int(cfg["contenders"][job.contender]["budgets"][job.task])


def snapshots(cfg: Mapping[str, Any], job: Any) -> list[int]:
    """The config's snapshots below ``job``'s budget (the budget itself is the final one)."""
    b = budget(cfg, job)
    return [int(s) for s in cfg["snapshots"] if s < b]


@dataclass(frozen=True)
class Stand(Kind):
    """The start posture held: what the normalised scores call 0."""

    family: ClassVar[str] = "baseline"

    def evaluator(self, cfg: Mapping[str, Any], job: Any, out: Path) -> Evaluator:
        from amos_gym.control.stand import StandPolicy
        from amos_gym.rollout import evaluate_policy

        def f(task, seeds, opts, phases=None, snapshot=None):
            return evaluate_policy(task, StandPolicy.for_rows, seeds, threads=1, options=opts)

        return f


@dataclass(frozen=True)
class Paper(Kind):
    """The paper's controller: a preset of :mod:`amos_gym.experiments.presets`, with the
    contender's ``reflexes`` (the AMOS II leg reflexes; the paper's own has none)."""

    family: ClassVar[str] = "paper"

    def evaluator(self, cfg: Mapping[str, Any], job: Any, out: Path) -> Evaluator:
        from amos_gym.experiments.presets import variant
        from amos_gym.rollout import evaluate

        params = variant(cfg["contenders"][job.contender]["preset"])

        def f(task, seeds, opts, phases=None, snapshot=None):
            return evaluate(task, [params], seeds, threads=1, options=opts, phases=phases)

        return f


@dataclass(frozen=True)
class Evolution(Kind):
    """``strategy``: the :mod:`evolve` strategy; ``structure``: it evolves the sensor-driven
    network itself (ENS3), so it runs as ``sensor`` on every task."""

    strategy: str = "cmaes"
    structure: bool = False
    family: ClassVar[str] = "evolution"

    def controller(self, task: Mapping[str, Any]) -> str:
        return "sensor" if self.structure else str(task["controller"])

    def config(self, cfg: Mapping[str, Any], job: Any, steps: int) -> dict[str, Any]:
        """The evolution config (:mod:`evolve.config` keys) of ``job``: generations until the
        one whose env steps reach the job's budget (the whole budget is used), each
        ``popsize`` candidates on the training seeds and the generation's best once more on
        one held-out training seed; the best so far kept at the snapshots below the budget."""
        t, c = cfg["tasks"][job.task], cfg["contenders"][job.contender]
        seed, n = int(job.seed), int(t["evolve"]["seeds"])
        search: dict[str, Any] = {"start": "paper"}
        strategy: dict[str, Any] = {"name": self.strategy, "popsize": c["popsize"]}
        if self.structure:
            search["empty"] = list(t["evolve"]["empty"])
            search["empty_outputs"] = t["evolve"].get("empty_outputs", "zero")
            if t["evolve"]["frozen"] is not None:
                search["frozen"] = list(t["evolve"]["frozen"])
        else:
            search["params"] = list(t["evolve"]["params"])
            strategy["sigma0"] = c["sigma0"]
        envs = env_seeds(seed)
        return {
            "name": f"{job.task}_{job.contender}_{job.tag}",
            "seed": seed,
            "budget": budget(cfg, job),
            "snapshots": snapshots(cfg, job),
            "task": {
                "env_id": t["env_id"],
                "seconds": float(t["seconds"]),
                "controller": self.controller(t),
                "objective": OBJECTIVE,
                "env_kwargs": dict(t["env_kwargs"]),
            },
            "search": search,
            "strategy": strategy,
            # training episodes from the seed's own range, never a held-out one
            "evaluation": {
                "seeds": [envs[i] for i in range(n)],
                "heldout_seeds": [envs[n]],
                "threads": 1,
                "chunk_size": c["popsize"],
            },
            "backend": {"name": "serial", "workers": 1},
        }

    def train(self, cfg: Mapping[str, Any], job: Any, out: Path, steps: int) -> dict[str, Any]:
        import json

        from evolve.api import evolve
        from evolve.config import resolve

        d = job.train_dir(out)
        res = evolve(resolve(self.config(cfg, job, steps)), d, resume=True)
        index = d / "snapshots" / "index.json"
        snaps = json.loads(index.read_text()) if index.is_file() else []
        keys = ("budget", "env_steps", "wall_time", "cpu_time")
        return {"env_steps": res.env_steps, "wall_time": round(res.wall_time, 3),
                "cpu_time": round(res.cpu_time, 3), "budget": budget(cfg, job),
                "snapshots": [{k: s.get(k) for k in keys} for s in snaps]}  # fmt: skip

    def evaluator(self, cfg: Mapping[str, Any], job: Any, out: Path) -> Evaluator:
        from amos_gym.rollout import evaluate

        d = job.train_dir(out)

        def f(task, seeds, opts, phases=None, snapshot=None):
            best = d / "best.json" if snapshot is None else d / "snapshots" / f"{snapshot}.json"
            return evaluate(task, [best], seeds, threads=1, options=opts, phases=phases)

        return f


@dataclass(frozen=True)
class Learner(Kind):
    """``algorithm``: the SB3 algorithm (the RL Zoo file's section); ``residual``: it learns a
    correction of the paper's controller (:mod:`.residual`)."""

    algorithm: str = "ppo"
    residual: bool = False
    family: ClassVar[str] = "rl"

    def check(self, contender: Any, where: str) -> None:
        import importlib.util

        for pkg in ("stable_baselines3", "torch"):
            if importlib.util.find_spec(pkg) is None:
                raise ValueError(f"{where}.kind: {self.name} needs {pkg}: pip install "
                                 "'amos-gym[rl]'")  # fmt: skip
        if not contender.hyperparams:
            raise ValueError(f"{where}.hyperparams: an RL Zoo hyperparameter file is needed")

    def hyperparams(self, cfg: Mapping[str, Any], job: Any) -> Any:
        """The RL Zoo section of ``job``, with the contender's overrides and the budget. An
        override of ``n_envs`` rescales the file's rollout and update settings
        (:func:`.zoo.scale_to_envs`) before the override's other keys apply."""
        from amos_gym.bench import zoo

        c = cfg["contenders"][job.contender]
        env_id = cfg["tasks"][job.task]["env_id"]
        hp = zoo.load(c["hyperparams"], self.algorithm, env_id)
        override = dict(c["override"])
        if "n_envs" in override:
            hp = zoo.scale_to_envs(hp, override["n_envs"])
        section = {**hp.raw, **override, "n_timesteps": budget(cfg, job)}
        return zoo.parse(section, self.algorithm, env_id)

    def train(self, cfg: Mapping[str, Any], job: Any, out: Path, steps: int) -> dict[str, Any]:
        from amos_gym.bench import agents

        res = agents.train(job.train_dir(out), self.hyperparams(cfg, job),
                           dict(cfg["tasks"][job.task]["env_kwargs"]), steps,
                           int(job.seed), budget(cfg, job), cfg["checkpoint_every"],
                           env_seed=env_seeds(int(job.seed))[0],
                           snapshots=snapshots(cfg, job))  # fmt: skip
        return {"env_steps": res["env_steps"], "wall_time": res["wall_time"],
                "cpu_time": res.get("cpu_time"), "budget": budget(cfg, job),
                "snapshots": res.get("snapshots", [])}  # fmt: skip

    def evaluator(self, cfg: Mapping[str, Any], job: Any, out: Path) -> Evaluator:
        from amos_gym.bench import agents
        from amos_gym.rollout import evaluate_policy

        hp, d = self.hyperparams(cfg, job), job.train_dir(out)

        def f(task, seeds, opts, phases=None, snapshot=None):
            src = d if snapshot is None else d / "snapshots" / str(snapshot)
            return evaluate_policy(task, lambda rows: agents.batch_policy(src, hp, rows), seeds,
                                   threads=1, options=opts, phases=phases)  # fmt: skip

        return f

    def sampled_evaluator(self, cfg: Mapping[str, Any], job: Any, out: Path) -> Evaluator | None:
        """The final agent with its action noise (``deterministic=False``), torch seeded with
        :data:`SAMPLED_SEED` first; residual agents are left out."""
        import torch

        from amos_gym.bench import agents
        from amos_gym.rollout import evaluate_policy

        if self.residual:
            return None
        hp, d = self.hyperparams(cfg, job), job.train_dir(out)

        def make(rows):
            return agents.Sampled(agents.batch_policy(d, hp, rows))

        def f(task, seeds, opts, phases=None, snapshot=None):
            torch.manual_seed(SAMPLED_SEED)
            return evaluate_policy(task, make, seeds, threads=1, options=opts, phases=phases)

        return f


#: Every kind of contender, by the config's ``kind``.
KINDS: dict[str, Kind] = {
    k.name: k
    for k in (
        Stand("stand", cost=-2),  # first: seconds each, and every report needs them
        Paper("paper", cost=-1),
        Evolution("cmaes", cost=4, strategy="cmaes", rate=1800.0),
        Evolution("ens3", cost=3, strategy="ens3", structure=True, rate=1500.0),
        Learner("ppo", cost=2, algorithm="ppo", rate=800.0),
        Learner("sac", cost=0, algorithm="sac", rate=50.0),
        Learner("residual", cost=1, algorithm="ppo", residual=True, rate=900.0),
    )
}


def job_cost(cfg: Mapping[str, Any], job: Any) -> tuple[int, float, int]:
    """The job order's key: the untrained baselines first (seconds each, and a partial run's
    report needs them to normalise), then the trained jobs by their estimated CPU seconds
    (budget / the kind's ``rate``), shortest first, so that each session of a long run finishes
    as many jobs as it can and a stop cuts few."""
    kind = kind_of(cfg, job.contender)
    seconds = budget(cfg, job) / kind.rate if kind.trains else 0.0
    return (int(kind.trains), seconds, kind.cost)


def kind_of(cfg: Mapping[str, Any], contender: str) -> Kind:
    """The kind of the config's contender ``contender``."""
    return KINDS[cfg["contenders"][contender]["kind"]]
