"""The behaviour table: every Table 1 action on a robot, measured in simulation (Sect. 4).

Each action runs for ``settle + seconds`` of simulated time from the ``home`` keyframe in the
flat-ground walking env, driven by :class:`~amos_gym.control.LocomotionPolicy` through
:func:`amos_gym.rollout.run_episode`. After the settling time :mod:`amos_gym.rollout.metrics`
gives the mean heading-frame velocity (vx forward, vy left), the mean yaw rate, the fraction of
time with at least n/2 feet on the ground and the alternation of the two leg groups; for the
reflex, the time to reach the posture. :func:`pattern_run` walks through a sequence of patterns
(Figs. 12-16) and :func:`segment_table` measures each segment.

``python -m amos_gym.experiments.behaviour --markdown > docs/behaviour_table.md`` regenerates
the document.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

from amos_gym.contract import CONTROL_DT
from amos_gym.control import LocomotionPolicy, load_params
from amos_gym.control.policies import ParamsArg
from amos_gym.envs.walk import COMMANDS
from amos_gym.experiments.signals import segments
from amos_gym.neural.analysis import phase_lead
from amos_gym.neural.patterns import ACTIONS, CURVES
from amos_gym.robots import get_robot
from amos_gym.rollout import Trace, run_episode
from amos_gym.rollout import metrics as M

REFLEX_POSTURE_TOL = 0.2  # 10 % of the normalised joint range [-1, 1]
#: Steps per pattern segment of :func:`pattern_run` (6 s at 25 Hz) and the steps skipped at the
#: start of each segment before it is measured (the transition).
SEGMENT_STEPS = 150
SETTLE_STEPS = 25
#: Short labels of the patterns, as in the paper's figures.
LABELS: dict[str, str] = {
    "forward": "F",
    "backward": "B",
    "turn_left": "TL",
    "turn_right": "TR",
    "marching": "M",
    "fdir": "FDiR",
    "bdir": "BDiR",
    "lar": "LaR",
    "fdil": "FDiL",
    "bdil": "BDiL",
    "lal": "LaL",
    "reflex": "Reflex",
    "curve_fl": "FL",
    "curve_fr": "FR",
    "curve_bl": "BL",
    "curve_br": "BR",
}


@dataclass
class BehaviourRow:
    robot: str
    action: str
    vx: float  # cm/s, heading frame
    vy: float  # cm/s
    yaw_rate: float  # deg/s
    support: float  # fraction of time with >= n_legs/2 feet down
    alternation: float  # -corr(feet down in group +1, in group -1); 1 = perfect alternation
    reflex_time: float = float("nan")  # s to reach the note-7 posture (reflex only)
    extra: dict = field(default_factory=dict)

    @property
    def speed(self) -> float:
        return float(np.hypot(self.vx, self.vy))


def walk_env(robot: str, command: str, steps: int, **env_kwargs) -> gym.Env:
    """The flat-ground walking env (never terminated for being upside down), ``steps`` long."""
    return gym.make(
        f"Amos{get_robot(robot).name.upper()}-v0",
        command=command if command in COMMANDS else "marching",
        terminate_when_upside_down=False,
        max_episode_steps=int(steps),
        **env_kwargs,
    )


def reflex_time(tr: Trace, tol: float = REFLEX_POSTURE_TOL) -> float:
    """s from the start until every joint angle is within ``tol`` of the note-7 posture."""
    q = np.asarray(tr.observations["joint_angles"])
    ok = np.all(np.abs(q - get_robot(tr.robot).reflex_activation) <= tol, axis=1)
    return float(tr.t[np.argmax(ok)]) if ok.any() else math.nan


def measure(
    robot: str,
    action: str | None = None,
    inputs: np.ndarray | None = None,
    params: ParamsArg = None,
    seconds: float = 20.0,
    settle: float = 2.0,
    seed: int = 0,
    **env_kwargs,
) -> BehaviourRow:
    """One action (a Table 1 pattern or fixed ``inputs`` I1..I5), measured after ``settle``."""
    spec = get_robot(robot)
    steps = round((settle + seconds) / CONTROL_DT)
    env = walk_env(spec.name, action or "marching", steps, **env_kwargs)
    pattern = None if inputs is not None else action
    pol = LocomotionPolicy(spec.name, pattern=pattern, inputs=inputs, params=load_params(params))
    try:
        tr = run_episode(env, pol, seed)
    finally:
        env.close()
    vx, vy = M.mean_velocity(tr, settle)
    return BehaviourRow(
        robot=spec.name,
        action=action or "inputs",
        vx=100.0 * vx,
        vy=100.0 * vy,
        yaw_rate=math.degrees(M.mean_yaw_rate(tr, settle)),
        support=M.support_fraction(tr, settle),
        alternation=M.group_alternation(tr, settle),
        reflex_time=reflex_time(tr) if action == "reflex" else math.nan,
        extra={"steps": int(np.count_nonzero(tr.t > settle))},
    )


# --------------------------------------------------------------------------- pattern sequences
def _as_segments(patterns: Iterable[str | tuple[str, int]], steps: int) -> list[tuple[str, int]]:
    out = []
    for p in patterns:
        name, n = (p, steps) if isinstance(p, str) else (p[0], int(p[1]))
        if n < 1:
            raise ValueError(f"segment {name!r} needs at least one step, got {n}")
        out.append((name, n))
    if not out:
        raise ValueError("give at least one pattern")
    return out


def pattern_run(
    robot: str,
    patterns: Sequence[str | tuple[str, int]],
    steps: int = SEGMENT_STEPS,
    seed: int = 0,
    params: ParamsArg = None,
    video: str | None = None,
) -> Trace:
    """Walk through ``patterns`` on flat ground with the locomotion network (Figs. 12-16).

    ``patterns``: Table 1 names (``forward``, ``lar``, ...) or Fig. 15 curves (``curve_fl``,
    ...), each for ``steps`` control steps, or ``(name, n_steps)`` pairs. The trace's
    ``labels`` hold the pattern of every step.
    """
    segs = _as_segments(patterns, steps)
    schedule, k = [], 0
    for name, n in segs:
        schedule.append((k, name))
        k += n
    env = walk_env(robot, segs[0][0], k, render_mode="rgb_array" if video else None)
    try:
        pol = LocomotionPolicy(robot, pattern=segs[0][0], params=params)
        return run_episode(env, pol, seed, k, schedule=schedule, video=video)
    finally:
        env.close()


def segment_table(tr: Trace, settle: int = SETTLE_STEPS, leg: str = "L1") -> list[dict]:
    """Per pattern segment of ``tr.labels``, after ``settle`` steps: mean vx, vy (cm/s), yaw rate
    (deg/s), the fewest feet down, the alternation of the two leg groups, the amplitude
    (max - min) of the ``leg``'s TC, CTr, FTi angles and the phase (deg) by which its TC angle
    leads its CTr angle (NaN when either is flat)."""
    i = tr.leg_names.index(leg)
    q_all = np.asarray(tr.observations["joint_angles"])
    rows = []
    for label, s, e in segments(tr.labels):
        s2 = min(s + settle, e - 1)
        t0, t1 = s2 * tr.dt, e * tr.dt  # the steps s2 .. e - 1
        vx, vy = M.mean_velocity(tr, t0, t1)
        q = q_all[s2:e, 3 * i : 3 * i + 3]
        flat = q[:, 0].std() < 1e-3 or q[:, 1].std() < 1e-3
        down = M.feet_down(tr)[s2:e]
        rows.append(
            {
                "pattern": label,
                "label": LABELS.get(label, label),
                "start": s,
                "stop": e,
                "vx": 100.0 * vx,
                "vy": 100.0 * vy,
                "yaw_rate": math.degrees(M.mean_yaw_rate(tr, t0, t1)),
                "min_feet_down": int(down.sum(1).min()),
                "alternation": M.group_alternation(tr, t0, t1),
                "amp_tc": float(np.ptp(q[:, 0])),
                "amp_ctr": float(np.ptp(q[:, 1])),
                "amp_fti": float(np.ptp(q[:, 2])),
                "tc_leads_ctr": math.nan if flat else math.degrees(phase_lead(q[:, 0], q[:, 1])),
            }
        )
    return rows


def format_table(rows: Sequence[dict], keys: Sequence[str] | None = None) -> str:
    """A fixed-width text table of ``rows`` (floats with 2 decimals)."""
    if not rows:
        return ""
    keys = list(keys or rows[0].keys())
    cells = [list(keys)]
    for r in rows:
        cells.append([f"{r[k]:+.2f}" if isinstance(r[k], float) else str(r[k]) for k in keys])
    width = [max(len(c[j]) for c in cells) for j in range(len(keys))]
    return "\n".join("  ".join(c[j].rjust(width[j]) for j in range(len(keys))) for c in cells)


def check(row: BehaviourRow, forward_speed: float) -> list[str]:
    """The issue's direction criteria for one row; returns the failures (empty: pass)."""
    a, vx, vy, w = row.action, row.vx, row.vy, row.yaw_rate
    fails = []

    def need(cond: bool, what: str) -> None:
        if not cond:
            fails.append(f"{a}: {what}")

    half = 3 if get_robot(row.robot).n_legs == 6 else 4
    if a in ("forward", "backward"):
        sign = 1 if a == "forward" else -1
        need(sign * vx >= 3.0, f"vx {vx:.2f} cm/s, need {'+' if sign > 0 else '-'}>= 3")
        need(abs(vy) <= abs(vx) / 2, f"|vy| {abs(vy):.2f} > |vx|/2")
        need(abs(w) <= 3.0, f"|yaw rate| {abs(w):.2f} > 3 deg/s")
    elif a in ("turn_left", "turn_right"):
        sign = 1 if a == "turn_left" else -1
        need(sign * w >= 5.0, f"yaw rate {w:.2f} deg/s, need {'+' if sign > 0 else '-'}>= 5")
        need(row.speed < forward_speed / 3, f"speed {row.speed:.2f} >= forward/3")
    elif a in ("lar", "lal"):
        sign = 1 if a == "lal" else -1
        need(sign * vy >= 1.5, f"vy {vy:.2f} cm/s, need {'+' if sign > 0 else '-'}>= 1.5")
        need(abs(vx) <= abs(vy), f"|vx| {abs(vx):.2f} > |vy|")
        need(abs(w) <= 3.0, f"|yaw rate| {abs(w):.2f} > 3 deg/s")
    elif a in ("fdir", "bdir", "fdil", "bdil"):
        sx = 1 if a[0] == "f" else -1
        sy = 1 if a[-1] == "l" else -1
        need(sx * vx >= 1.0, f"vx {vx:.2f} cm/s with the wrong sign or < 1")
        need(sy * vy >= 1.0, f"vy {vy:.2f} cm/s with the wrong sign or < 1")
        need(abs(w) <= 5.0, f"|yaw rate| {abs(w):.2f} > 5 deg/s")
    elif a == "marching":
        need(row.speed < 1.0, f"speed {row.speed:.2f} >= 1 cm/s")
        need(row.alternation > 0.5, f"feet do not alternate ({row.alternation:.2f})")
    elif a == "reflex":
        need(row.reflex_time <= 1.0, f"posture reached after {row.reflex_time} s (> 1 s)")
        need(row.speed < 1.0, f"speed {row.speed:.2f} >= 1 cm/s while in reflex")
    if a in ("forward", "backward", "turn_left", "turn_right", "marching"):
        need(row.support >= 0.8, f">= {half} feet down only {row.support:.0%} of the time")
    if a != "reflex":
        need(row.alternation > 0.5, f"leg groups do not alternate ({row.alternation:.2f})")
    return fails


def behaviour_table(
    robot: str, params: ParamsArg = None, actions: tuple[str, ...] = ACTIONS, **kw
) -> list[BehaviourRow]:
    return [measure(robot, a, params=params, **kw) for a in actions]


def curve_rows(robot: str, params: ParamsArg = None, **kw) -> list[BehaviourRow]:
    """Fig. 15's curve-walking settings."""
    return [measure(robot, c, inputs=np.array(v), params=params, **kw) for c, v in CURVES.items()]


def to_markdown(rows: list[BehaviourRow]) -> str:
    fwd = next((r.vx for r in rows if r.action == "forward"), float("nan"))
    head = (
        "| action | vx (cm/s) | vy (cm/s) | yaw rate (deg/s) | >= n/2 feet down | "
        "group alternation | reflex (s) | criteria |\n|---|---:|---:|---:|---:|---:|---:|---|"
    )
    lines = [head]
    for r in rows:
        fails = check(r, fwd) if r.action in ACTIONS else []
        verdict = "pass" if not fails else "FAIL: " + "; ".join(f.split(": ", 1)[1] for f in fails)
        if r.action not in ACTIONS:
            verdict = "(Fig. 15)"
        rt = "" if np.isnan(r.reflex_time) else f"{r.reflex_time:.2f}"
        lines.append(
            f"| {r.action} | {r.vx:+.2f} | {r.vy:+.2f} | {r.yaw_rate:+.2f} | {r.support:.0%} | "
            f"{r.alternation:.2f} | {rt} | {verdict} |"
        )
    return "\n".join(lines) + "\n"


def input_plane(
    robot: str, n: int = 9, params: ParamsArg = None, seconds: float = 8.0, settle: float = 2.0
) -> dict[str, np.ndarray]:
    """Fig. 11: the (I4, I5) plane on an n x n grid (I1 = 0, I2 = 1, I3 = 1).

    Returns the grid values and, per cell, vx, vy (cm/s) and the yaw rate (deg/s).
    """
    vals = np.linspace(-1.0, 1.0, n)
    out = {k: np.zeros((n, n)) for k in ("vx", "vy", "yaw_rate")}
    for i, i4 in enumerate(vals):
        for j, i5 in enumerate(vals):
            r = measure(
                robot,
                inputs=np.array([0, 1, 1, i4, i5]),
                params=params,
                seconds=seconds,
                settle=settle,
            )
            out["vx"][i, j], out["vy"][i, j], out["yaw_rate"][i, j] = r.vx, r.vy, r.yaw_rate
    out["I4"] = vals
    out["I5"] = vals
    return out
