"""The batched evaluator: a whole population, over several seeds, stepped together.

:func:`evaluate` runs B candidates x S seeds as R = B * S rows of one
:class:`~amos_gym.envs.core.Rows` (the envs' own step: same actuation, sensing, noise, scripts
and rewards), driven by one batched controller (one network row per episode). The physics of
every row's own ``MjData`` runs in one call per control step on a persistent thread pool. Rows
whose episode ended are masked. Each row is recorded as a :class:`~.trace.Trace` and measured
by :mod:`.metrics`, so a candidate's numbers equal those of :func:`~.episode.run_episode` on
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
from gymnasium.envs.registration import load_env_creator
from gymnasium.utils import seeding

from amos_gym.envs.core import Rows, Scenario, shared_model
from amos_gym.envs.physics import default_threads
from amos_gym.neural import Network, ParameterSet
from amos_gym.neural.best import Best, load_best
from amos_gym.neural.patterns import PATTERNS
from amos_gym.rollout import metrics as M
from amos_gym.rollout.trace import STEP_INFO, Trace

#: The controller name of the sensor-driven controller in a :class:`Task`.
SENSOR = "sensor"


@dataclass(frozen=True)
class Task:
    """What to evaluate: an env, an episode length, a controller and an objective.

    - ``env_id``: a registered amos-gym id (``AmosWD06-v0``, ...), with ``env_kwargs``;
    - ``seconds``: episode length in simulated seconds (``round(seconds / env.dt)`` steps);
    - ``controller``: ``"sensor"`` (the sensor-driven controller, Fig. 28) or a Table 1 pattern
      for the locomotion controller (e.g. ``"forward"``);
    - ``objective``: a metric name of :data:`amos_gym.rollout.metrics.METRICS`, or a mapping
      ``{name: weight}`` (a weighted sum), averaged over the seeds;
    - ``params``: the values of every parameter that the population does not set (the paper's
      by default).
    """

    env_id: str
    seconds: float
    controller: str = SENSOR
    objective: str | Mapping[str, float] = "forward_velocity"
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    params: ParameterSet | None = None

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
        for bad in ("render_mode", "width", "height", "camera"):
            if bad in self.env_kwargs:
                raise ValueError(f"Task.env_kwargs: {bad!r} is a rendering option")
        M.spec_names(self.objective)

    def scenario(self) -> Scenario:
        """The env's task part, built from the registered kwargs and ``env_kwargs``."""
        spec = gym.spec(self.env_id)
        env_cls = load_env_creator(spec.entry_point)
        return env_cls.scenario_class(**{**spec.kwargs, **dict(self.env_kwargs)})

    def make_env(self, **kwargs: Any) -> gym.Env:
        """The matching single env, truncated at the task's length."""
        return gym.make(
            self.env_id, max_episode_steps=self.steps, **{**dict(self.env_kwargs), **kwargs}
        )

    @property
    def steps(self) -> int:
        """Control steps of one episode."""
        sc = self.scenario()
        return steps_of(
            self.seconds,
            shared_model(sc).opt.timestep * sc.frame_skip,
        )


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
    if task.controller == SENSOR:
        return SensorDrivenPolicy(name, values, rows.observation_structure, network=networks)
    return LocomotionPolicy(name, pattern=task.controller, params=values, network=networks)


def evaluate(
    task: Task,
    population: Population,
    seeds: Sequence[int],
    threads: int | None = None,
    groups: Sequence[str] | str | None = None,
    keep_traces: bool = False,
    options: Sequence[Mapping[str, Any] | None] | None = None,
) -> Evaluation:
    """Evaluate every candidate of ``population`` on every seed of ``seeds``.

    ``options``: reset options, one per seed (e.g. ``{"arena_seed": k}`` for the obstacle
    task), as ``env.reset(seed=seed, options=...)`` takes them.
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
    rows = Rows(task.scenario(), b * s, threads=threads or default_threads())
    try:
        policy = make_policy(
            task,
            rows,
            np.repeat(values, s, axis=0),
            None if nets is None else [n for n in nets for _ in seeds],
        )
        traces = _run(task, rows, policy, seeds * b, None if options is None else list(options) * b)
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
) -> Evaluation:
    """Evaluate one policy of any kind (an SB3 model, a residual policy, ...) on every seed of
    ``seeds``, with the same rows, steps, traces and metrics as :func:`evaluate`.

    ``make(rows)`` builds the policy for ``rows`` (``rows.n == len(seeds)`` rows, one episode
    each; ``rows.observation_structure`` describes the observation). The result has B = 1.
    """
    t0 = time.perf_counter()
    seeds = tuple(int(s) for s in seeds)
    if not seeds:
        raise ValueError("evaluate_policy needs at least one seed")
    if options is not None and len(options) != len(seeds):
        raise ValueError(f"got {len(options)} reset options for {len(seeds)} seeds")
    rows = Rows(task.scenario(), len(seeds), threads=threads or default_threads())
    try:
        traces = _run(task, rows, make(rows), seeds, options)
    finally:
        rows.close()
    return _evaluation(task, traces, 1, seeds, keep_traces, t0)


def _evaluation(
    task: Task, traces: list[Trace], b: int, seeds: tuple[int, ...], keep: bool, t0: float
) -> Evaluation:
    """Metrics (B, S) and the objective of B x S traces, candidate-major."""
    s = len(seeds)
    names = list(M.METRICS)
    out = {k: np.zeros((b, s)) for k in names}
    for i, tr in enumerate(traces):
        for k, v in M.compute(tr, names).items():
            out[k][i // s, i % s] = v
    fit = np.array(
        [
            [M.objective({k: out[k][i, j] for k in names}, task.objective) for j in range(s)]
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
) -> list[Trace]:
    """Every row from its reset to its end under ``policy``; one Trace per row."""
    n, steps = rows.n, steps_of(task.seconds, rows.dt)
    all_rows = np.arange(n)
    obs, info = rows.reset(all_rows, [seeding.np_random(sd)[0] for sd in seeds], options)
    policy.reset()
    start = np.stack([info["x_position"], info["y_position"], info["z_position"]], axis=1)
    start_yaw = info["yaw"].copy()
    nl = rows.robot.n_legs
    pos = np.zeros((n, steps, 3))
    yaw = np.zeros((n, steps))
    rew = np.zeros((n, steps))
    rec = {k: np.zeros((n, steps)) for k in STEP_INFO}
    contacts = np.zeros((n, steps, nl))
    length = np.zeros(n, dtype=np.int64)
    terminated = np.zeros(n, dtype=bool)
    truncated = np.zeros(n, dtype=bool)
    diverged = np.zeros(n, dtype=bool)
    fc = rows.sensing.slices["foot_contacts"]
    live = all_rows
    cur = obs
    for k in range(steps):
        act, _ = policy.predict(cur, deterministic=True)
        o, r, term, trunc, inf = rows.step(live, act[live] if len(live) < n else act)
        pos[live, k] = np.stack([inf["x_position"], inf["y_position"], inf["z_position"]], axis=1)
        yaw[live, k] = inf["yaw"]
        rew[live, k] = r
        for key in STEP_INFO:
            if key in inf:
                rec[key][live, k] = inf[key]
        contacts[live, k] = rows.v[live, fc]
        length[live] = k + 1
        cur[live] = o
        ended = term | trunc
        if ended.any():
            gone = live[ended]
            terminated[gone], truncated[gone] = term[ended], trunc[ended]
            diverged[gone] = inf["diverged"][ended]
            live = live[~ended]
            if not len(live):
                break
    truncated[live] = True  # the task's time limit
    u = rows
    out = []
    for i in range(n):
        L = int(length[i])
        out.append(
            Trace(
                robot=u.robot.name,
                dt=u.dt,
                mass=u.index.mass,
                gravity=u.index.gravity,
                action_names=u.actuation.names,
                leg_names=tuple(leg.name for leg in u.robot.legs),
                start_position=start[i],
                start_yaw=float(start_yaw[i]),
                position=pos[i, :L],
                yaw=yaw[i, :L],
                reward=rew[i, :L],
                info={key: rec[key][i, :L] for key in STEP_INFO},
                foot_contacts=contacts[i, :L],
                terminated=bool(terminated[i]),
                truncated=bool(truncated[i]),
                diverged=bool(diverged[i]),
            )
        )
    return out
