"""The batched evaluator: a whole population, over several seeds, stepped together.

:func:`evaluate` runs B candidates x S seeds as R = B * S rows of one
:class:`~amos_gym.envs.core.Rows` (the envs' own step: same actuation, sensing, noise, scripts
and rewards), driven by one batched controller (one network row per episode). The physics of
every row runs in one call per control step on a persistent ``mujoco.batch.Batch`` (native
threads; one row: its live ``MjData``; :mod:`amos_gym.envs.physics`). Rows
whose episode ended are masked. Each row is recorded as a :class:`~.trace.Trace` by the one
:class:`~.recorder.Recorder` (from what ``Rows.reset`` and ``Rows.step`` return, as
:func:`~.episode.run_episode` records an env's) and measured by :mod:`.metrics`, so a
candidate's numbers equal those of :func:`~.episode.run_episode` on
``gym.make(task.env_id, **task.env_kwargs)`` with the matching policy and seed, and never
depend on its batch neighbours or the thread count.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding

from amos_gym.envs.arguments import RENDER_ARGUMENTS, check_env_kwargs, scenario_class_of
from amos_gym.envs.core import Rows, Scenario, control_dt
from amos_gym.envs.physics import default_threads
from amos_gym.neural import Network, ParameterSet
from amos_gym.neural.best import Best, load_best
from amos_gym.neural.motor_stage import REFLEX_REACH
from amos_gym.neural.network import ReflexesArg, reflex_parts
from amos_gym.neural.patterns import PATTERNS
from amos_gym.rollout import metrics
from amos_gym.rollout.recorder import Recorder
from amos_gym.rollout.trace import Trace

#: The controller name of the sensor-driven controller in a :class:`Task`.
SENSOR = "sensor"


@dataclass(frozen=True)
class Task:
    """What to evaluate: an env, an episode length, a controller and an objective.

    - ``env_id``: a registered amos-gym id (``AmosWD06-v1``, ...), with ``env_kwargs``;
    - ``seconds``: episode length in simulated seconds (``round(seconds / env.dt)`` steps);
    - ``controller``: ``"sensor"`` (the sensor-driven controller, Fig. 28) or a Table 1 pattern
      for the locomotion controller (e.g. ``"forward"``);
    - ``objective``: a metric name of :data:`amos_gym.rollout.metrics.METRICS`, or a mapping
      ``{name: weight}`` (a weighted sum), averaged over the seeds;
    - ``params``: the values of every parameter that the population does not set (the paper's
      by default);
    - ``reflexes``: the controller's leg reflexes / backbone control (False: none, the paper's
      controller; True or a preset of ``amos_gym.neural.network.REFLEX_PRESETS``); with the
      backbone the env must be made with ``drive_backbone=True`` in ``env_kwargs``. The leg
      reflexes imply the env option ``ctr_reach`` = ``motor_stage.REFLEX_REACH`` (their room
      below and above the CTr walking range) unless ``env_kwargs`` gives it; the policy always
      gets the env's reach, so the paper gait's joint targets stay the same.
    """

    env_id: str
    seconds: float
    controller: str = SENSOR
    objective: str | Mapping[str, float] = "forward_velocity"
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    params: ParameterSet | None = None
    reflexes: ReflexesArg = False

    def __post_init__(self) -> None:
        spec = gym.spec(self.env_id)  # raises for an unknown id
        entry = spec.entry_point
        if not (isinstance(entry, str) and entry.startswith("amos_gym.envs.")):
            raise ValueError(f"{self.env_id!r} is not an amos-gym environment")
        if not (np.isfinite(self.seconds) and self.seconds > 0):
            raise ValueError(f"Task.seconds must be a positive number, got {self.seconds!r}")
        if self.controller != SENSOR and self.controller not in PATTERNS:
            raise ValueError(
                f"unknown controller {self.controller!r}; use {SENSOR!r} or a Table 1 pattern: "
                f"{', '.join(PATTERNS)}"
            )
        for bad in RENDER_ARGUMENTS:
            if bad in self.env_kwargs:
                raise ValueError(f"Task.env_kwargs: {bad!r} is a rendering option")
        check_env_kwargs(self.env_id, self.env_kwargs, rendering=False)
        metrics.spec_names(self.objective)
        parts = reflex_parts(self.reflexes)
        if "backbone" in parts and not self.env_kwargs.get("drive_backbone"):
            raise ValueError(
                f"Task.reflexes={self.reflexes!r} drives the backbone joint: give env_kwargs "
                "drive_backbone=True (its action BJ follows the leg motors)"
            )
        if ("search" in parts or "elevate" in parts) and "ctr_reach" not in self.env_kwargs:
            kwargs = {**dict(self.env_kwargs), "ctr_reach": REFLEX_REACH}
            object.__setattr__(self, "env_kwargs", kwargs)  # the reach the preset implies

    @property
    def ctr_reach(self) -> tuple[float, float]:
        """The env's CTr reach (below, above) degrees, which the policy gets too."""
        below, above = self.task_kwargs.get("ctr_reach", (0.0, 0.0))
        return float(below), float(above)

    @property
    def task_kwargs(self) -> dict[str, Any]:
        """The options of the env's scenario: the registered kwargs, then ``env_kwargs``."""
        return {**gym.spec(self.env_id).kwargs, **dict(self.env_kwargs)}

    def scenario(self) -> Scenario:
        """The env's task part (options only: its per-row state belongs to a ``Rows``)."""
        return scenario_class_of(self.env_id)(**self.task_kwargs)

    def make_env(self, **kwargs: Any) -> gym.Env:
        """The matching single env, truncated at the task's length."""
        return gym.make(
            self.env_id, max_episode_steps=self.steps, **{**dict(self.env_kwargs), **kwargs}
        )

    @property
    def steps(self) -> int:
        """Control steps of one episode (without building the scenario or compiling its scene)."""
        return steps_of(self.seconds, control_dt(scenario_class_of(self.env_id), self.task_kwargs))


def steps_of(seconds: float, dt: float) -> int:
    """Control steps of an episode of ``seconds`` at period ``dt``."""
    return max(1, round(seconds / dt))


@dataclass
class Evaluation:
    """Results of :func:`evaluate` for B candidates over S seeds."""

    fitness: np.ndarray  # (B,) the objective averaged over the seeds
    metrics: dict[str, np.ndarray]  # name -> (B, S)
    seeds: tuple[int, ...]
    env_steps: int  # control steps simulated, all rows together
    wall_time: float  # s
    traces: list[list[Trace]] | None = None  # [candidate][seed] when asked for


Population = np.ndarray | Sequence[ParameterSet] | Sequence[Network] | Sequence[Best | str | Path]


def _population(
    population: Population, groups: Sequence[str] | str | None, base: ParameterSet
) -> tuple[np.ndarray, list[Network] | None]:
    """(parameter rows (B, P), networks or None) of a population."""
    if isinstance(population, np.ndarray):
        if groups is None:
            raise ValueError("a (B, k) population array needs groups= (the parameter groups)")
        return base.stack(population, groups), None
    items = [load_best(p) if isinstance(p, str | Path) else p for p in population]
    if not items:
        raise ValueError("the population is empty")
    if all(isinstance(p, Best) for p in items):
        nets = [p.network for p in items]
        if any(n is None for n in nets) and not all(n is None for n in nets):
            raise ValueError("mixing best files with and without an evolved network")
        values = np.stack([p.params.values for p in items])
        return values, None if nets[0] is None else nets
    if all(isinstance(p, ParameterSet) for p in items):
        return np.stack([p.values for p in items]), None
    if all(isinstance(p, Network) for p in items):
        return np.repeat(base.values[None], len(items), axis=0), items
    raise TypeError(
        "population must be a (B, k) array with groups=, a sequence of ParameterSet, or a "
        "sequence of Network of one topology"
    )


def make_policy(task: Task, rows: Rows, values: np.ndarray, networks: list[Network] | None):
    """The paper's controller as a policy over ``len(values)`` rows, one parameter row (and
    network) per row."""
    from amos_gym.control import LocomotionPolicy, SensorDrivenPolicy

    name = rows.robot.name
    extra = {"reflexes": task.reflexes} if task.reflexes else {}
    if task.reflexes or rows.scenario.ctr_reach != (0.0, 0.0):
        extra["ctr_reach"] = rows.scenario.ctr_reach  # the env's own map
    if task.controller == SENSOR:
        return SensorDrivenPolicy(
            name, values, rows.observation_structure, network=networks, **extra
        )
    if extra:
        extra["observation_structure"] = rows.observation_structure
    return LocomotionPolicy(name, pattern=task.controller, params=values, network=networks, **extra)


def evaluate(
    task: Task,
    population: Population,
    seeds: Sequence[int],
    threads: int | None = None,
    groups: Sequence[str] | str | None = None,
    keep_traces: bool = False,
    options: Sequence[Mapping[str, Any] | None] | None = None,
    phases: Sequence[int | None] | None = None,
) -> Evaluation:
    """Evaluate every candidate of ``population`` on every seed of ``seeds``.

    ``options``: reset options, one per seed (e.g. ``{"arena_seed": k}`` for the obstacle
    task), as ``env.reset(seed=seed, options=...)`` takes them. ``phases``: one seed per
    episode seed of the controller's CPG start (``policy.reset(seed=...)``; None: the rest
    state, as without ``phases``).
    ``population``: a (B, k) array over the parameter ``groups`` (the rest from ``task.params``),
    a sequence of ``ParameterSet``, a sequence of ``Network`` of one topology (structure
    evolution), or evolved controllers (``best.json`` paths or ``Best``). ``threads``: physics
    threads (None: every CPU of this process).
    """
    t0 = time.perf_counter()
    seeds = tuple(int(s) for s in seeds)
    if not seeds:
        raise ValueError("evaluate needs at least one seed")
    base = task.params if task.params is not None else ParameterSet()
    values, nets = _population(population, groups, base)
    b, s = len(values), len(seeds)
    if options is not None and len(options) != s:
        raise ValueError(f"got {len(options)} reset options for {s} seeds")
    if phases is not None and len(phases) != s:
        raise ValueError(f"got {len(phases)} CPG phase seeds for {s} seeds")
    rows = Rows(task.scenario(), b * s, threads=threads or default_threads())
    try:
        policy = make_policy(
            task,
            rows,
            np.repeat(values, s, axis=0),
            None if nets is None else [n for n in nets for _ in seeds],
        )
        traces = _run(task, rows, policy, seeds * b, None if options is None else list(options) * b,
                      None if phases is None else list(phases) * b)  # fmt: skip
    finally:
        rows.close()
    return _evaluation(task, traces, b, seeds, keep_traces, t0)


class BatchPolicy(Protocol):
    """What :func:`evaluate_policy` steps: one action row per observation row (SB3's
    ``predict`` convention), reset at the start of the episodes."""

    def predict(self, observation: np.ndarray, deterministic: bool = True) -> tuple[Any, Any]: ...

    def reset(self) -> None: ...


def evaluate_policy(
    task: Task,
    make: Callable[[Rows], BatchPolicy],
    seeds: Sequence[int],
    threads: int | None = None,
    keep_traces: bool = False,
    options: Sequence[Mapping[str, Any] | None] | None = None,
    phases: Sequence[int | None] | None = None,
) -> Evaluation:
    """Evaluate one policy of any kind (an SB3 model, a residual policy, ...) on every seed of
    ``seeds``, with the same rows, steps, traces and metrics as :func:`evaluate`. ``phases``:
    as for :func:`evaluate`, for policies that hold a CPG (``reset_phases``); a policy without
    one ignores them.

    ``make(rows)`` builds the policy for ``rows`` (``rows.n == len(seeds)`` rows, one episode
    each; ``rows.observation_structure`` describes the observation). The result has B = 1.
    """
    t0 = time.perf_counter()
    seeds = tuple(int(s) for s in seeds)
    if not seeds:
        raise ValueError("evaluate_policy needs at least one seed")
    if options is not None and len(options) != len(seeds):
        raise ValueError(f"got {len(options)} reset options for {len(seeds)} seeds")
    if phases is not None and len(phases) != len(seeds):
        raise ValueError(f"got {len(phases)} CPG phase seeds for {len(seeds)} seeds")
    rows = Rows(task.scenario(), len(seeds), threads=threads or default_threads())
    try:
        traces = _run(task, rows, make(rows), seeds, options, phases)
    finally:
        rows.close()
    return _evaluation(task, traces, 1, seeds, keep_traces, t0)


def _evaluation(
    task: Task, traces: list[Trace], b: int, seeds: tuple[int, ...], keep: bool, t0: float
) -> Evaluation:
    """Metrics (B, S) and the objective of B x S traces, candidate-major."""
    s = len(seeds)
    names = list(metrics.METRICS)
    out = {k: np.zeros((b, s)) for k in names}
    for i, tr in enumerate(traces):
        for k, v in metrics.compute(tr, names).items():
            out[k][i // s, i % s] = v
    fit = np.array(
        [
            [metrics.objective({k: out[k][i, j] for k in names}, task.objective) for j in range(s)]
            for i in range(b)
        ]
    ).mean(axis=1)
    return Evaluation(
        fitness=fit,
        metrics=out,
        seeds=seeds,
        env_steps=int(sum(t.steps for t in traces)),
        wall_time=time.perf_counter() - t0,
        traces=[traces[i * s : (i + 1) * s] for i in range(b)] if keep else None,
    )


def _run(
    task: Task,
    rows: Rows,
    policy: BatchPolicy,
    seeds: Sequence[int],
    options: Sequence[Mapping[str, Any] | None] | None = None,
    phases: Sequence[int | None] | None = None,
) -> list[Trace]:
    """Every row from its reset to its end under ``policy``; one Trace per row. The task's length
    truncates as a ``TimeLimit`` of that many steps does."""
    n, steps = rows.n, steps_of(task.seconds, rows.dt)
    live = np.arange(n)
    obs, info = rows.reset(live, [seeding.np_random(seed)[0] for seed in seeds], options)
    policy.reset()
    if phases is not None and hasattr(policy, "reset_phases"):
        policy.reset_phases(list(phases))
    recorder = Recorder(info, capacity=steps)
    for _ in range(steps):
        action, _ = policy.predict(obs, deterministic=True)
        step_obs, reward, terminated, truncated, info = rows.step(
            live, action[live] if len(live) < n else action
        )
        truncated = truncated | (rows.steps[live] >= steps)
        ended = recorder.record(live, step_obs, reward, terminated, truncated, info)
        obs[live] = step_obs
        live = live[~ended]
        if not len(live):
            break
    return recorder.traces()
