"""The paper's controller without and with the reflexes on held-out rough terrain.

Both robots, each controller of :func:`controllers` (``paper``: the Table 1 ``forward``
pattern without reflexes; ``reflexes``: preset ``all`` with the backbone on WD06, ``legs`` on
WD08; ``evolved``: the reflex weights of a committed CMA-ES run, ``<out>/evolve_<robot>/best.json``,
when present), on held-out terrains (``terrain_split="eval"``, terrain id
``EVAL_TERRAIN0 + seed`` for seeds no training run uses) of every kind and level of a
:class:`Profile`. One :func:`amos_gym.rollout.evaluate` call per (robot, controller, kind,
level) over all seeds. Per point: forward speed (mean, 95 % percentile-bootstrap CI over the
seeds), falls, stuck time, cost of transport, off-track episodes; and a finer obstacle sweep
for the largest climbable height (:func:`climbed`, :func:`climbable`).

``python -m amos_gym.experiments.terrain --out docs/terrain`` writes ``results.json`` (the run's
record: code version, machine, start and wall time), ``docs/terrain.md``
(:mod:`.terrain_report`), the figure and the climb filmstrip; the video goes to
``runs/terrain/climb.mp4``. ``--quick``: the notebook's short sweep (the document next to the
results; about 12 s of sweep, 35 s with the video, on 2 cores).

Cost (2 cores, AMD EPYC): the full sweep of WD08 took 200 s (paper 86 s, reflexes 114 s, before
the climb sweep reused the speed sweep's obstacle heights); WD06 costs about the same, so both
robots take about 7 min, about 10 min with both evolved controllers, plus up to a minute of
video: one run, no resume.
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import platform
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from amos_gym.envs import terrain as tr
from amos_gym.envs.rough import SPLITS, leg_length
from amos_gym.experiments import terrain_report as report
from amos_gym.neural import ParameterSet
from amos_gym.neural.best import load_best
from amos_gym.records import code_version, write_json
from amos_gym.rollout import Task, Trace, evaluate, metrics

FORMAT = "amos-gym/terrain-v1"
COMMAND = "python -m amos_gym.experiments.terrain --out docs/terrain"
ROBOTS: tuple[str, ...] = ("wd06", "wd08")
#: The reflex preset and the extra env arguments of each robot's ``reflexes`` controller.
REFLEXES: dict[str, tuple[str, dict[str, Any]]] = {
    "wd06": ("all", {"drive_backbone": True}),
    "wd08": ("legs", {}),
}
#: Each kind's env argument and unit.
LEVEL_ARG: dict[str, tuple[str, str]] = {
    "blocks": ("terrain_height", "m"),
    "steps": ("terrain_height", "m"),
    "slope": ("slope_angle", "deg"),
    "obstacle": ("obstacle_height", "leg lengths"),
}
#: First held-out terrain id: seed s runs on terrain EVAL_TERRAIN0 + s.
EVAL_TERRAIN0 = SPLITS["eval"][0]
#: Held-out episode seeds (the evolve configs train on seeds 0..3 of the train split).
SEEDS = tuple(range(5000, 5008))
NOISE = 0.05
#: Trunk x past the obstacle's far edge (m) that counts as climbed: both robots' rear feet
#: stand at most 0.123 m behind the trunk, so at 0.15 m the whole robot is past it.
CLIMB_MARGIN = 0.15
#: A height is climbable when at least this share of the seeds climb it.
CLIMB_SHARE = 0.5
BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 0


@dataclass(frozen=True)
class Profile:
    """How big a sweep is."""

    name: str
    seconds: float
    seeds: tuple[int, ...]
    levels: dict[str, tuple[float, ...]]  # kind -> levels in the unit of LEVEL_ARG
    climb_heights: tuple[float, ...]  # leg lengths
    climb_seconds: float
    climb_seeds: tuple[int, ...]


FULL = Profile(
    name="full",
    seconds=40.0,
    seeds=SEEDS,
    levels={
        "blocks": (0.0, 0.01, 0.02, 0.03, 0.04),
        "steps": (0.01, 0.02, 0.03, 0.04),
        "slope": (5.0, 10.0, 15.0, 20.0),
        "obstacle": (0.1, 0.2, 0.3, 0.5, 0.75),
    },
    climb_heights=tuple(round(0.05 * i, 2) for i in range(1, 13)),
    climb_seconds=40.0,
    climb_seeds=SEEDS,
)
QUICK = Profile(
    name="quick",
    seconds=10.0,
    seeds=SEEDS[:2],
    levels={"blocks": (0.0, 0.02), "slope": (10.0,)},
    climb_heights=(0.05, 0.1, 0.2),
    climb_seconds=20.0,
    climb_seeds=SEEDS[:2],
)
PROFILES = {p.name: p for p in (FULL, QUICK)}


@dataclass(frozen=True)
class Controller:
    """One controller of the sweep: a reflex preset, extra env arguments and parameters."""

    name: str
    reflexes: bool | str = False
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    params: ParameterSet | None = None  # None: the paper's
    source: str = "paper"  # where the parameters come from
    searched: tuple[str, ...] = ()  # the evolved parameters' names


def evolved_path(root: Path, robot: str) -> Path:
    """The ``best.json`` of a robot's reflex run (``configs/reflex_rough_<robot>.yaml``)."""
    return Path(root) / f"evolve_{robot}" / "best.json"


def controllers(
    robot: str,
    evolved_root: Path | None = None,
    env_kwargs: Mapping[str, Mapping[str, Any]] | None = None,
) -> list[Controller]:
    """``paper``, ``reflexes`` and (when its best.json exists) ``evolved`` for ``robot``;
    ``env_kwargs``: extra env arguments per controller name (added to :data:`REFLEXES`')."""
    out = _controllers(robot, evolved_root)
    more = env_kwargs or {}
    return [replace(c, env_kwargs={**c.env_kwargs, **more.get(c.name, {})}) for c in out]


def _controllers(robot: str, evolved_root: Path | None) -> list[Controller]:
    preset, extra = REFLEXES[robot]
    out = [Controller("paper"), Controller("reflexes", preset, dict(extra), None, "hand-set")]
    path = None if evolved_root is None else evolved_path(evolved_root, robot)
    if path is not None and path.is_file():
        best = load_best(path)
        src = f"evolve_{robot}/best.json"  # relative to the results folder
        preset = best.meta.get("task", {}).get("reflexes", preset)  # what the run trained
        names = tuple(best.meta.get("searched", ()))
        out.append(Controller("evolved", preset, dict(extra), best.params, src, names))
    return out


def level_kwargs(kind: str, level: float) -> dict[str, Any]:
    """The env arguments of one terrain kind and level."""
    return {"terrain": kind, LEVEL_ARG[kind][0]: float(level)}


def terrain_id(seed: int) -> int:
    """The held-out terrain of an episode seed."""
    return EVAL_TERRAIN0 + int(seed)


def make_task(
    robot: str, ctrl: Controller, kind: str, level: float, seconds: float, noise: float
) -> Task:
    """The rough-terrain task of one point (held-out split)."""
    kw = {
        **level_kwargs(kind, level),
        "terrain_split": "eval",
        "sensor_noise": float(noise),
        **dict(ctrl.env_kwargs),
    }
    return Task(
        f"Amos{robot.upper()}Rough-v0", seconds, "forward", "x_position", kw, None, ctrl.reflexes
    )


# --------------------------------------------------------------------------- per episode
def off_track(trace: Trace) -> bool:
    """The episode ended by leaving the lane: terminated, not fallen, the trunk's last |y|
    beyond half the lane (what ``terminate_off_track`` tests)."""
    return bool(
        trace.terminated
        and not metrics.fell(trace)
        and not trace.diverged
        and abs(float(trace.position[-1, 1])) > tr.LANE / 2
    )


def obstacle_far_edge(terrain: tr.Terrain) -> float:
    """x (m) of an ``obstacle`` terrain's far edge (its front edge is ``terrain.start``)."""
    return float(terrain.start + tr.OBSTACLE_DEPTH)


def climb_step(trace: Trace, far_edge: float, margin: float = CLIMB_MARGIN) -> int | None:
    """The first step on which the trunk is at x > ``far_edge + margin`` inside the lane
    (|y| <= half of it) with no fall (true UD above ``metrics.FALL_UD``) on it or before; None
    if there is none."""
    x, y = trace.position[:, 0], trace.position[:, 1]
    upright = np.cumsum(np.asarray(trace.info["ud"]) > metrics.FALL_UD) == 0
    hit = np.flatnonzero((x > far_edge + margin) & (np.abs(y) <= tr.LANE / 2) & upright)
    return int(hit[0]) if hit.size else None


def climbed(trace: Trace, far_edge: float, margin: float = CLIMB_MARGIN) -> bool:
    """The episode climbed the obstacle: :func:`climb_step` found a step."""
    return climb_step(trace, far_edge, margin) is not None


# --------------------------------------------------------------------------- statistics
def mean_ci(values: Sequence[float]) -> tuple[float, float, float]:
    """(mean, low, high): the mean and its 95 % percentile-bootstrap CI over the values
    (``scipy.stats.bootstrap``, a fixed seed); one value: its own interval."""
    v = np.asarray(values, dtype=float)
    m = float(v.mean())
    if v.size < 2 or np.all(v == v[0]):
        return m, m, m
    res = stats.bootstrap(
        (v,),
        np.mean,
        confidence_level=0.95,
        n_resamples=BOOTSTRAP_RESAMPLES,
        method="percentile",
        random_state=np.random.default_rng(BOOTSTRAP_SEED),
    )
    ci = res.confidence_interval
    return m, float(ci.low), float(ci.high)


def summarize(per_seed: Mapping[str, Sequence[float]], seconds: float) -> dict[str, Any]:
    """A point's numbers from its per-seed values. ``progress``: the trunk's final x over the
    task's whole ``seconds`` (an episode that ended early, by a fall or off the track, keeps
    the x it reached); ``speed``: the mean forward velocity over the steps an episode ran;
    ``failures``: episodes that fell or left the track."""
    v, lo, hi = mean_ci(per_seed["forward_velocity"])
    g, glo, ghi = mean_ci([x / seconds for x in per_seed["x_position"]])
    f, flo, fhi = mean_ci(per_seed["fell"])
    bad = [max(a, b) for a, b in zip(per_seed["fell"], per_seed["off_track"], strict=True)]
    e, elo, ehi = mean_ci(bad)
    return {
        "progress": {"mean": g, "ci": [glo, ghi]},
        "speed": {"mean": v, "ci": [lo, hi]},
        "failures": {"fraction": e, "ci": [elo, ehi], "count": int(np.sum(bad))},
        "falls": {"fraction": f, "ci": [flo, fhi], "count": int(np.sum(per_seed["fell"]))},
        "stuck_time": float(np.mean(per_seed["stuck_time"])),
        "cost_of_transport": float(np.mean(per_seed["cost_of_transport"])),
        "off_track": float(np.mean(per_seed["off_track"])),
    }


# --------------------------------------------------------------------------- runs
def run_point(
    robot: str,
    ctrl: Controller,
    kind: str,
    level: float,
    seconds: float,
    seeds: Sequence[int],
    noise: float,
    threads: int | None = None,
) -> dict[str, Any]:
    """One (robot, controller, kind, level) over every seed: one ``evaluate`` call."""
    task = make_task(robot, ctrl, kind, level, seconds, noise)
    ev = evaluate(
        task,
        [ctrl.params or ParameterSet()],
        seeds,
        threads=threads,
        keep_traces=True,
        options=[{"terrain_id": terrain_id(s)} for s in seeds],
    )
    traces = ev.traces[0]
    per_seed: dict[str, list[float]] = {
        k: [float(x) for x in ev.metrics[k][0]]
        for k in ("forward_velocity", "x_position", "fell", "stuck_time", "cost_of_transport")
    }
    per_seed["off_track"] = [float(off_track(t)) for t in traces]
    if kind == "obstacle":
        scen = task.scenario()
        edges = [obstacle_far_edge(scen.make_terrain(terrain_id(s))) for s in seeds]
        steps = [climb_step(t, e) for t, e in zip(traces, edges, strict=True)]
        per_seed["climbed"] = [float(k is not None) for k in steps]
        per_seed["climb_time"] = [
            None if k is None else (k + 1) * t.dt for k, t in zip(steps, traces, strict=True)
        ]
    return {
        "robot": robot,
        "controller": ctrl.name,
        "kind": kind,
        "level": float(level),
        "unit": LEVEL_ARG[kind][1],
        "seconds": float(seconds),
        "seeds": [int(s) for s in seeds],
        "per_seed": per_seed,
        **summarize(per_seed, float(seconds)),
        "wall_time": ev.wall_time,
    }


def climbable(points: Sequence[Mapping[str, Any]], share: float = CLIMB_SHARE) -> float | None:
    """The largest obstacle height (leg lengths) of ``points`` (one robot and controller) that at
    least ``share`` of the seeds climb; None if none is."""
    ok = [p["level"] for p in points if np.mean(p["per_seed"]["climbed"]) >= share]
    return max(ok) if ok else None


def climbable_up_to(
    points: Sequence[Mapping[str, Any]], share: float = CLIMB_SHARE
) -> float | None:
    """The largest height below which every height of ``points`` (and itself) is climbable by
    :func:`climbable`'s rule: the success need not fall monotonically with the height."""
    best = None
    for p in sorted(points, key=lambda q: q["level"]):
        if np.mean(p["per_seed"]["climbed"]) < share:
            break
        best = p["level"]
    return best


def machine() -> dict[str, Any]:
    """The machine and library versions of the run."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    out: dict[str, Any] = {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "system": platform.system(),
        "python": platform.python_version(),
    }
    for pkg in ("numpy", "scipy", "mujoco", "gymnasium"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            pass
    return out


def controller_record(c: Controller) -> dict[str, Any]:
    """What results.json says of a controller (an evolved one: each searched parameter's
    hand-set and evolved value)."""
    hand = ParameterSet()
    weights = {n: [float(hand[n]), float(c.params[n])] for n in c.searched if c.params}
    return {
        "name": c.name,
        "reflexes": c.reflexes,
        "env_kwargs": dict(c.env_kwargs),
        "source": c.source,
        "weights": weights,
    }


def _log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def run_sweep(
    profile: Profile = FULL,
    robots: Sequence[str] = ROBOTS,
    noise: float = NOISE,
    evolved_root: Path | None = None,
    threads: int | None = None,
    command: str = COMMAND,
    log: bool = True,
    env_kwargs: Mapping[str, Mapping[str, Any]] | None = None,
) -> dict[str, Any]:
    """Every point and the climb sweep of ``profile``: the results dict that ``results.json``
    holds (its own record: code version, machine, start and wall time). ``env_kwargs``: extra
    env arguments per controller name (:func:`controllers`)."""
    started = dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")
    t0 = time.perf_counter()
    points, climb, walls = [], [], {}
    used: dict[str, list[dict[str, Any]]] = {}
    done: dict[tuple, dict[str, Any]] = {}  # a climb height the speed sweep ran already

    def point(
        robot: str, ctrl: Controller, kind: str, level: float, seconds: float, seeds: Sequence[int]
    ) -> dict[str, Any]:
        key = (robot, ctrl.name, kind, float(level), float(seconds), tuple(seeds))
        if key not in done:
            done[key] = run_point(robot, ctrl, kind, level, seconds, seeds, noise, threads)
        return done[key]

    for robot in robots:
        tr0 = time.perf_counter()
        ctrls = controllers(robot, evolved_root, env_kwargs)
        used[robot] = [controller_record(c) for c in ctrls]
        for ctrl in ctrls:
            for kind, levels in profile.levels.items():
                for level in levels:
                    points.append(point(robot, ctrl, kind, level, profile.seconds, profile.seeds))
            for h in profile.climb_heights:
                secs, seeds = profile.climb_seconds, profile.climb_seeds
                climb.append(point(robot, ctrl, "obstacle", h, secs, seeds))
            if log:
                _log(f"{robot} {ctrl.name}: {time.perf_counter() - tr0:.0f} s")
        walls[robot] = time.perf_counter() - tr0
    best: dict[str, dict[str, Any]] = {}
    for robot in robots:
        best[robot] = {}
        for c in used[robot]:
            mine = [p for p in climb if p["robot"] == robot and p["controller"] == c["name"]]
            best[robot][c["name"]] = {"largest": climbable(mine), "up_to": climbable_up_to(mine)}
    return {
        "format": FORMAT,
        "command": command,
        "profile": profile.name,
        "code_version": code_version(),
        "machine": machine(),
        "started": started,
        "wall_time": time.perf_counter() - t0,
        "wall_time_per_robot": walls,
        "conditions": {
            "sensor_noise": float(noise),
            "seconds": profile.seconds,
            "seeds": list(profile.seeds),
            "climb_seconds": profile.climb_seconds,
            "climb_seeds": list(profile.climb_seeds),
            "terrain_split": "eval",
            "eval_terrain0": EVAL_TERRAIN0,
            "leg_lengths": {r: leg_length(r) for r in robots},
            "climb_margin": CLIMB_MARGIN,
            "climb_share": CLIMB_SHARE,
            "levels": {k: list(v) for k, v in profile.levels.items()},
            "climb_heights": list(profile.climb_heights),
            "units": dict(LEVEL_ARG),
            "bootstrap": {
                "confidence": 0.95,
                "method": "percentile",
                "n_resamples": BOOTSTRAP_RESAMPLES,
                "seed": BOOTSTRAP_SEED,
            },
        },
        "controllers": used,
        "points": points,
        "climb": climb,
        "climbable": best,
    }


# --------------------------------------------------------------------------- the climb video
def climb_to_film(results: Mapping[str, Any]) -> dict[str, Any] | None:
    """The episode to film: the largest height any controller climbs (WD06 first), the first
    seed that climbs it."""
    for robot in results["climbable"]:
        per = results["climbable"][robot]
        cands = [(v["largest"], n) for n, v in per.items() if v["largest"] is not None]
        if not cands:
            continue
        h, name = max(cands)
        p = next(
            q
            for q in results["climb"]
            if q["robot"] == robot and q["controller"] == name and q["level"] == h
        )
        k = int(np.argmax(p["per_seed"]["climbed"]))
        seed, at = p["seeds"][k], p["per_seed"]["climb_time"][k]
        return {
            "robot": robot,
            "controller": name,
            "height": h,
            "seed": seed,
            "seconds": min(p["seconds"], at + 1.0),  # to 1 s after the climb
        }
    return None


def record_climb(
    results: Mapping[str, Any],
    video: Path,
    evolved_root: Path | None = None,
    every: int = 2,
    env_kwargs: Mapping[str, Mapping[str, Any]] | None = None,
) -> tuple[dict[str, Any], list[np.ndarray]] | None:
    """Film :func:`climb_to_film`'s episode (``MUJOCO_GL=egl``, rgb_array, imageio) into
    ``video``; returns what was filmed and its frames (every ``every``-th step)."""
    from amos_gym.control import LocomotionPolicy
    from amos_gym.rollout import run_episode

    what = climb_to_film(results)
    if what is None:
        return None
    os.environ.setdefault("MUJOCO_GL", "egl")
    ctrls = controllers(what["robot"], evolved_root, env_kwargs)
    ctrl = next(c for c in ctrls if c.name == what["controller"])
    task = make_task(
        what["robot"],
        ctrl,
        "obstacle",
        what["height"],
        what["seconds"],
        results["conditions"]["sensor_noise"],
    )
    env = task.make_env(render_mode="rgb_array")
    try:
        extra = {"reflexes": ctrl.reflexes} if ctrl.reflexes else {}
        pol = LocomotionPolicy(
            what["robot"],
            pattern="forward",
            params=ctrl.params,
            observation_structure=env.unwrapped.observation_structure,
            **extra,
        )
        frames: list[np.ndarray] = []
        orig = env.render

        def grab() -> np.ndarray:
            frame = orig()
            frames.append(frame[::2, ::2].copy())  # half size: the filmstrip's
            return frame

        env.render = grab  # type: ignore[method-assign]
        trace = run_episode(
            env,
            pol,
            what["seed"],
            options={"terrain_id": terrain_id(what["seed"])},
            video=video,
            video_every=every,
        )
    finally:
        env.close()
    edge = obstacle_far_edge(task.scenario().make_terrain(terrain_id(what["seed"])))
    return {**what, "climbed": climbed(trace, edge), "steps": trace.steps}, frames


# --------------------------------------------------------------------------- CLI
def parse_controller_kwargs(items: Sequence[str]) -> dict[str, dict[str, Any]]:
    """``["reflexes:key=value", ...]`` as {controller: {key: value}} (values read as YAML)."""
    import yaml

    out: dict[str, dict[str, Any]] = {}
    for item in items:
        name, sep, rest = item.partition(":")
        key, eq, value = rest.partition("=")
        if not (sep and eq and name and key):
            raise SystemExit(f"--controller-kwargs: expected NAME:KEY=VALUE, got {item!r}")
        out.setdefault(name, {})[key] = yaml.safe_load(value)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("docs/terrain"), help="results folder")
    ap.add_argument("--quick", action="store_true", help="the short sweep (notebook, tests)")
    ap.add_argument("--robots", nargs="+", choices=ROBOTS, default=list(ROBOTS))
    ap.add_argument("--noise", type=float, default=NOISE, help="sensor noise (0: none)")
    ap.add_argument(
        "--evolved",
        type=Path,
        default=None,
        help="folder of evolve_<robot>/best.json (default: --out)",
    )
    ap.add_argument(
        "--controller-kwargs",
        nargs="*",
        default=[],
        metavar="NAME:KEY=VALUE",
        help="an extra env argument of one controller (VALUE read as YAML), e.g. "
        "reflexes:drive_backbone=true",
    )
    ap.add_argument("--video", type=Path, default=Path("runs/terrain/climb.mp4"))
    ap.add_argument("--no-video", action="store_true", help="skip the climb video and filmstrip")
    args = ap.parse_args(argv)
    profile = QUICK if args.quick else FULL
    command = " ".join(["python -m amos_gym.experiments.terrain", *(argv or sys.argv[1:])])
    evolved_root = args.evolved if args.evolved is not None else args.out
    out: Path = args.out
    extra = parse_controller_kwargs(args.controller_kwargs)
    results = run_sweep(
        profile, args.robots, args.noise, evolved_root, command=command, env_kwargs=extra
    )
    report.speed_falls_figure(results, out / "speed_falls.png")
    results["film"] = None
    if not args.no_video:
        got = record_climb(results, args.video, evolved_root, env_kwargs=extra)
        if got is not None:
            results["film"], frames = got
            report.filmstrip(frames, out / "climb.png", results["film"])
    write_json(out / "results.json", results)
    doc = out / "terrain.md" if args.quick else out.parent / "terrain.md"
    report.write_markdown(results, doc, Path(os.path.relpath(out, doc.parent)).as_posix())
    print(
        f"wrote {out / 'results.json'}, {doc}, {out / 'speed_falls.png'}; sweep "
        f"{results['wall_time']:.0f} s"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
