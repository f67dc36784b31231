"""Obstacle avoidance in seeded arenas with the paper's preprocessing in the loop (Sects. 6.2,
7.3, Figs. 19-20).

- :func:`switch_levels`: the quasi-static switch-on / switch-off levels of NP2, the NP3 input
  units and NP4 (Figs. 18f, 20c).
- :func:`arena_table`: the variants of :mod:`.presets` (the paper's controller, the NP4 bias
  preset, the memoryless ablation) in the arenas of ``AmosWD0xObstacles-v0`` (``arena_seed`` =
  reset seed), all stepped together by :func:`amos_gym.rollout.evaluate`. Per arena: the time
  stuck (:mod:`amos_gym.envs.stuck`: any 20 s window in which every trunk position lies within
  10 cm of the window's mean; a run is *stuck* when its stuck time is > 0), the ground covered,
  the collision events and the path, all from :mod:`amos_gym.rollout.metrics`.
- :func:`arena_run`: one arena through :func:`amos_gym.rollout.run_episode`, for what needs the
  controller's signals: the switches of NP3 and NP4, the switches of the *other* preprocessing
  (paper <-> ablation) stepped on the same sensor readings, and
  :class:`~amos_gym.control.PersistentTurnPolicy` (beyond the paper).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.contract import CONTROL_DT, SENSOR_NAMES
from amos_gym.control import PersistentTurnPolicy, SensorDrivenPolicy
from amos_gym.control.policies import ParamsArg
from amos_gym.experiments import presets
from amos_gym.experiments.signals import SWITCH_SIGNALS, count_switches, sensor_stream
from amos_gym.neural import ParameterSet, SensorDrivenController
from amos_gym.rollout import Task, Trace, evaluate, run_episode
from amos_gym.rollout import metrics as M

#: Episode length (s) of the arena runs.
EPISODE_SECONDS = 120.0
#: Development arenas (the tables and the tests) and held-out arenas (reported beside them).
ARENA_SEEDS: tuple[int, ...] = tuple(range(10))
HELDOUT_SEEDS: tuple[int, ...] = tuple(range(100, 120))
#: Std of the zero-mean Gaussian noise on IR and UD of the noise runs (env ``sensor_noise``).
NOISE_LEVEL = 0.05
#: Controller variants of the arena table (parameter presets, :data:`presets.VARIANTS`).
VARIANTS: tuple[str, ...] = tuple(presets.VARIANTS)
#: Policy beyond the paper, run through run_episode.
PERSISTENT = "persistent"


# --------------------------------------------------------------------------- switching levels
@dataclass
class SwitchLevels:
    """Quasi-static switching points (readings in [0, 1]) of the preprocessing units.

    ``*_on``: lowest constant reading that switches the unit on from rest; ``*_off``: highest
    reading that switches it off from the on state. NP4 is driven by one side's two sensors
    (FL = L1 = V) with the other side clear; NP3 by IR_L2 with IR_R2 clear.
    """

    np2_on: float
    np2_off: float
    np3_on: float
    np3_off: float
    np4_on: float
    np4_off: float


def _levels(
    params: ParameterSet, sensor: Sequence[str], out: str, thr: float, n: int = 2001
) -> tuple[float, float]:
    v = np.linspace(0.0, 1.0, n)
    cols = [SENSOR_NAMES.index(s) for s in sensor]
    c = SensorDrivenController(6, params=params, batch=n)
    x = np.zeros((n, len(SENSOR_NAMES)))
    for _ in range(150):  # from rest at each constant reading
        x[:, cols] = v[:, None]
        c.step(x)
    on_mask = c.signal(out) > thr
    on = float(v[np.argmax(on_mask)]) if on_mask.any() else math.nan
    c.reset()
    x[:, cols] = 1.0
    for _ in range(50):  # drive on first
        c.step(x)
    x[:, cols] = v[:, None]
    for _ in range(300):
        c.step(x)
    off_mask = c.signal(out) < thr
    off = float(v[np.flatnonzero(off_mask)[-1]]) if off_mask.any() else math.nan
    return on, off


def switch_levels(params: ParamsArg = None) -> SwitchLevels:
    """Sweep NP2, the NP3 input unit (L2) and NP4 (left side) with constant readings."""
    ps = presets.paper(params)
    np2 = _levels(ps, ("IR_RP",), "NP2", 0.5)
    np3 = _levels(ps, ("IR_L2",), "NP3.L2", 0.5)
    np4 = _levels(ps, ("IR_FL", "IR_L1"), "NP4.o1", 0.0)
    return SwitchLevels(*np2, *np3, *np4)


# --------------------------------------------------------------------------- one arena
@dataclass
class ArenaRun:
    """One episode in one arena (metrics of :mod:`amos_gym.rollout.metrics`)."""

    arena_seed: int
    variant: str  # a name of presets.VARIANTS, or "persistent"
    robot: str
    seconds: float
    sensor_noise: float
    stuck_time: float  # s, metrics.stuck_time
    ground_covered: float  # m^2, metrics.ground_covered (10 cm cells)
    collision_events: int  # metrics.collision_events
    path_length: float  # m, metrics.path_length (trunk sampled once a second)
    distance: float  # m, metrics.distance (start to end)
    switches: dict[str, int] = field(default_factory=dict)  # driving preprocessing (run_episode)
    shadow_switches: dict[str, int] = field(default_factory=dict)  # other, same sensors
    turn_locks: int = 0  # persistent turns (PersistentTurnPolicy)
    np4_held: float = math.nan  # of the steps after NP4 first switched on, those with it on

    @property
    def stuck(self) -> bool:
        return self.stuck_time > 0.0


def np4_held(signals: dict[str, np.ndarray]) -> float:
    """Fraction of the steps after NP4's first switch-on (either output > 0) on which an NP4
    output is on; NaN if it never switched on. Near 1: NP4 locked on (the robot spins)."""
    on = (np.asarray(signals["NP4.o1"]) > 0) | (np.asarray(signals["NP4.o2"]) > 0)
    idx = np.flatnonzero(on)
    return float(on[idx[0] :].mean()) if idx.size else math.nan


def _from_trace(
    tr: Trace, arena: int, variant: str, seconds: float, noise: float, **extra: Any
) -> ArenaRun:
    return ArenaRun(
        arena_seed=int(arena),
        variant=variant,
        robot=tr.robot,
        seconds=float(seconds),
        sensor_noise=float(noise),
        stuck_time=M.stuck_time(tr),
        ground_covered=M.ground_covered(tr),
        collision_events=int(M.collision_events(tr)),
        path_length=M.path_length(tr),
        distance=M.distance(tr),
        **extra,
    )


def env_id(robot: str) -> str:
    return f"Amos{robot.upper()}Obstacles-v0"


def make_obstacle_env(
    robot: str = "wd06", seconds: float = EPISODE_SECONDS, sensor_noise: float = 0.0, **kw: Any
) -> gym.Env:
    """The obstacle env (the one stuck definition, the env's defaults), ``seconds`` long."""
    return gym.make(
        env_id(robot),
        max_episode_steps=round(seconds / CONTROL_DT),
        sensor_noise=sensor_noise,
        **kw,
    )


def make_policy(
    env: gym.Env, controller: str, params: ParamsArg = None, **kw: Any
) -> SensorDrivenPolicy:
    """A variant of :data:`VARIANTS` as a :class:`SensorDrivenPolicy`, or ``"persistent"``:
    :class:`PersistentTurnPolicy` on the paper's parameters (``kw`` go to it)."""
    if controller == PERSISTENT:
        return PersistentTurnPolicy.from_env(env, params=params, **kw)
    return SensorDrivenPolicy.from_env(env, params=presets.variant(controller, params))


def shadow_switches(tr: Trace, params: ParameterSet) -> dict[str, int]:
    """Switches of a controller with ``params`` stepped on the sensor readings that the
    trace's policy took in (from its second step on)."""
    x = sensor_stream(tr)
    c = SensorDrivenController(len(tr.leg_names), params=params)
    sig: dict[str, list[float]] = {k: [] for k in SWITCH_SIGNALS}
    for row in x:
        c.step(row)
        for k in SWITCH_SIGNALS:
            sig[k].append(float(c.signal(k)[0]))
    return count_switches({k: np.asarray(v) for k, v in sig.items()})


def arena_run(
    arena_seed: int,
    controller: str = "paper",
    robot: str = "wd06",
    seconds: float = EPISODE_SECONDS,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
    shadow: bool = True,
    **policy_kw: Any,
) -> tuple[ArenaRun, Trace]:
    """One episode in arena ``arena_seed`` (reset seed = arena seed) through run_episode.

    With ``shadow`` the other preprocessing (the ablation for the paper's, NP4 bias and
    persistent runs, the paper's for the ablation's) is stepped on the same sensor readings.
    """
    env = make_obstacle_env(robot, seconds, sensor_noise, arena_seed=int(arena_seed))
    try:
        pol = make_policy(env, controller, params, **policy_kw)
        tr = run_episode(env, pol, int(arena_seed))
    finally:
        env.close()
    other = presets.paper(params) if controller == "ablation" else presets.ablation(params)
    run = _from_trace(
        tr,
        arena_seed,
        controller,
        seconds,
        sensor_noise,
        switches=count_switches(tr.signals),
        shadow_switches=shadow_switches(tr, other) if shadow else {},
        turn_locks=int(getattr(pol, "locks", 0)),
        np4_held=np4_held(tr.signals),
    )
    return run, tr


# --------------------------------------------------------------------------- many arenas
def arena_table(
    variants: Iterable[str] = VARIANTS,
    seeds: Iterable[int] = ARENA_SEEDS,
    robot: str = "wd06",
    seconds: float = EPISODE_SECONDS,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
) -> list[ArenaRun]:
    """Every variant in every arena, stepped together per arena by
    :func:`amos_gym.rollout.evaluate` (the same numbers as :func:`arena_run`)."""
    variants = tuple(variants)
    population = [presets.variant(v, params) for v in variants]
    runs: dict[tuple[str, int], ArenaRun] = {}
    for seed in seeds:
        task = Task(
            env_id(robot),
            seconds,
            objective="stuck_time",
            env_kwargs={"arena_seed": int(seed), "sensor_noise": float(sensor_noise)},
        )
        ev = evaluate(task, population, [int(seed)], keep_traces=True)
        assert ev.traces is not None
        for v, traces in zip(variants, ev.traces, strict=True):
            runs[(v, int(seed))] = _from_trace(traces[0], seed, v, seconds, sensor_noise)
    return [runs[(v, int(s))] for v in variants for s in seeds]


@dataclass
class ObstacleSummary:
    """Totals of the runs of one (robot, variant, noise) over its arenas."""

    variant: str
    robot: str
    sensor_noise: float
    arenas: int
    stuck_arenas: int
    stuck_time: float  # s, summed
    ground_covered: float  # m^2, summed
    collision_events: int  # summed
    path_length: float  # m, summed
    np4_switches: int = 0  # summed, driving preprocessing (run_episode runs only)
    np3_switches: int = 0
    shadow_np4_switches: int = 0
    shadow_np3_switches: int = 0


def summarise(runs: Sequence[ArenaRun]) -> list[ObstacleSummary]:
    """Totals over the arenas, one row per (robot, variant, noise), in first-seen order."""
    keys: list[tuple[str, str, float]] = []
    for r in runs:
        if (r.robot, r.variant, r.sensor_noise) not in keys:
            keys.append((r.robot, r.variant, r.sensor_noise))
    out = []
    for rb, v, nz in keys:
        rs = [r for r in runs if (r.robot, r.variant, r.sensor_noise) == (rb, v, nz)]
        out.append(
            ObstacleSummary(
                variant=v,
                robot=rb,
                sensor_noise=nz,
                arenas=len(rs),
                stuck_arenas=sum(r.stuck for r in rs),
                stuck_time=sum(r.stuck_time for r in rs),
                ground_covered=sum(r.ground_covered for r in rs),
                collision_events=sum(r.collision_events for r in rs),
                path_length=sum(r.path_length for r in rs),
                np4_switches=sum(r.switches.get("NP4", 0) for r in rs),
                np3_switches=sum(r.switches.get("NP3", 0) for r in rs),
                shadow_np4_switches=sum(r.shadow_switches.get("NP4", 0) for r in rs),
                shadow_np3_switches=sum(r.shadow_switches.get("NP3", 0) for r in rs),
            )
        )
    return out
