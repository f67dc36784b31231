"""The paper's behaviour figures (Figs. 12-16, 21-25), computed from simulated runs.

Runs (each returns a :class:`~amos_gym.experiments.record.Trace`):

- :func:`pattern_trace`: the locomotion network (``LocomotionPolicy``) on flat ground through a
  sequence of Table 1 patterns or Fig. 15 curves (Sect. 4, Figs. 12-16; AMOS-WD08 in the paper);
- :func:`reflex_trace`: the sensor-driven controller in the reflex env, turned upside down at
  ``flip_step`` and back at ``unflip_step`` (Sect. 7.1, Fig. 21; AMOS-WD06);
- :func:`escape_trace`: the sensor-driven controller in the escape env, the pursuer appearing
  behind at ``attack_step`` (Sect. 7.2, Fig. 22);
- :func:`scene_trace`: the sensor-driven controller walking forward in an empty obstacle env;
  the obstacles of :data:`SCENES` are put down at ``place_step`` relative to the robot
  (Sect. 7.3, Figs. 23-25).

Measurements: :func:`velocities` (heading-frame vx, vy, yaw rate per step), :func:`segment_table`
(per pattern segment: velocities, feet down, TC-CTr phase), :func:`intervals` (when a signal is
on) and :func:`summary` (the numbers each sensor-driven figure is about).

Drawing (matplotlib ``Figure`` objects, no pyplot state): :func:`series` looks a signal up by
name, :func:`plot_panels` stacks named signals, :func:`plot_leg_and_gait` draws the joint angles
of one leg above the gait diagram (Figs. 12-13); :func:`to_png` renders a figure.
"""

from __future__ import annotations

import io
import math
from collections.abc import Iterable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from matplotlib.figure import Figure

from amos_gym.control import LocomotionPolicy, SensorDrivenPolicy
from amos_gym.control.policies import ParamsArg
from amos_gym.envs.walk import COMMANDS
from amos_gym.experiments.reactive_obstacles import SCENES as _RO_SCENES
from amos_gym.experiments.reactive_obstacles import Scene
from amos_gym.experiments.record import Trace, rollout
from amos_gym.robots import make_leg, reflex_posture

#: Steps per pattern segment of :func:`pattern_trace` (6 s at 25 Hz).
SEGMENT_STEPS = 150
#: Steps skipped at the start of each segment before measuring (the transition).
SETTLE_STEPS = 25
#: Foot-contact observation above which a foot counts as down (as in the behaviour table).
CONTACT_ON = 0.05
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

#: Obstacles of the Figs. 23-25 scenes: (pool kind, x, y, yaw) in the robot's heading frame at
#: the moment of placement (x forward, y left), the step of placement and the run length.
#: Figs. 23-25: the obstacles of the measured scenes (``reactive_obstacles.SCENES``), with the
#: paper's timing: put down at ``place_step`` of a run of ``steps``.
SCENES: dict[str, dict[str, Any]] = {
    k: {"obstacles": _RO_SCENES[k]["obstacles"], "place_step": place, "steps": steps}
    for k, place, steps in (("side", 230, 400), ("front_left", 220, 400), ("head_on", 140, 340))
}


# --------------------------------------------------------------------------- runs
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


def pattern_trace(
    robot: str,
    patterns: Sequence[str | tuple[str, int]],
    steps: int = SEGMENT_STEPS,
    seed: int = 0,
    params: ParamsArg = None,
) -> Trace:
    """Walk through ``patterns`` on flat ground with the locomotion network (Figs. 12-16).

    ``patterns``: Table 1 names (``forward``, ``lar``, ...) or Fig. 15 curves (``curve_fl``,
    ...), each run for ``steps`` control steps, or ``(name, n_steps)`` pairs. The trace's
    ``labels`` hold the pattern of every step.
    """
    segs = _as_segments(patterns, steps)
    total = sum(n for _, n in segs)
    first = segs[0][0]
    env = gym.make(
        f"Amos{robot.upper()}-v0",
        command=first if first in COMMANDS else "marching",
        terminate_when_upside_down=False,
        max_episode_steps=total + 1,
    )
    schedule, k = [], 0
    for name, n in segs:
        schedule.append((k, name))
        k += n
    try:
        pol = LocomotionPolicy(robot, pattern=first, params=params)
        return rollout(env, pol, total, seed=seed, schedule=schedule)
    finally:
        env.close()


def reflex_trace(
    robot: str = "wd06",
    flip_step: int = 280,
    unflip_step: int = 420,
    steps: int = 500,
    seed: int = 0,
    params: ParamsArg = None,
) -> Trace:
    """Fig. 21: walk forward, turned upside down at ``flip_step``, back at ``unflip_step``.

    The sensor-driven controller reads UD through NP1 (-> I1, the reflex).
    """
    if not 0 < flip_step < unflip_step:
        raise ValueError(f"need 0 < flip_step < unflip_step, got {flip_step}, {unflip_step}")
    dt = 1.0 / 25.0
    # the env flips at the first step whose time t >= the flip time (t counts from 0)
    t1, hold = (flip_step - 0.5) * dt, (unflip_step - flip_step) * dt
    env = gym.make(
        f"Amos{robot.upper()}Reflex-v0",
        flip_time_range=(t1, t1),
        hold_time_range=(hold, hold),
        max_episode_steps=steps + 1,
    )
    try:
        return rollout(env, SensorDrivenPolicy.from_env(env, params=params), steps, seed=seed)
    finally:
        env.close()


def escape_trace(
    robot: str = "wd06",
    attack_step: int = 230,
    steps: int = 450,
    seed: int = 0,
    params: ParamsArg = None,
    start_gap: float = 0.25,
    approach_speed: float = 0.3,
    approach_time: float = 2.0,
    retreat_time: float = 4.0,
) -> Trace:
    """Fig. 22: walk forward; at ``attack_step`` the pursuer appears ``start_gap`` behind the
    rear IR sensor and closes in at ``approach_speed`` for ``approach_time`` s, then falls back.

    The sensor-driven controller reads IR_RP through NP2 (-> the CPG frequency, escape).
    """
    t0 = (attack_step - 0.5) / 25.0
    env = gym.make(
        f"Amos{robot.upper()}Escape-v0",
        start_time_range=(t0, t0),
        start_gap=start_gap,
        approach_speed=approach_speed,
        approach_time=approach_time,
        retreat_time=retreat_time,
        max_episode_steps=steps + 1,
    )
    try:
        return rollout(env, SensorDrivenPolicy.from_env(env, params=params), steps, seed=seed)
    finally:
        env.close()


class PlaceObstacles(gym.Wrapper):
    """Empties the obstacle env's arena on reset and puts ``obstacles`` down at ``place_step``.

    ``obstacles``: (pool kind, x, y, yaw) in the robot's heading frame at that moment; placed
    through :class:`amos_gym.experiments.reactive_obstacles.Scene` before the physics of the
    step, so the step's observation sees them.
    """

    def __init__(self, env: gym.Env, place_step: int, obstacles: Sequence[tuple]) -> None:
        super().__init__(env)
        self.place_step = int(place_step)
        self.obstacles = [tuple(o) for o in obstacles]
        self._k = 0
        self._scene = None

    def reset(self, **kwargs: Any):
        _, info = self.env.reset(**kwargs)
        self._scene = Scene(self.env)
        obs = self._scene.clear()
        self._k = 0
        return obs, info

    def step(self, action: Any):
        if self._k == self.place_step:
            for kind, x, y, yaw in self.obstacles:
                self._scene.place(kind, x, y, yaw)
        self._k += 1
        return self.env.step(action)


def scene_trace(
    scene: str,
    robot: str = "wd06",
    place_step: int | None = None,
    steps: int | None = None,
    seed: int = 0,
    params: ParamsArg = None,
) -> Trace:
    """Figs. 23-25: walk forward in an empty arena; the obstacles of ``SCENES[scene]`` are put
    down at ``place_step`` (default: the scene's)."""
    if scene not in SCENES:
        raise ValueError(f"unknown scene {scene!r}; use one of {', '.join(SCENES)}")
    sc = SCENES[scene]
    place_step = sc["place_step"] if place_step is None else int(place_step)
    steps = sc["steps"] if steps is None else int(steps)
    base = gym.make(f"Amos{robot.upper()}Obstacles-v0", arena_seed=0, max_episode_steps=steps + 1)
    env = PlaceObstacles(base, place_step, sc["obstacles"])
    try:
        return rollout(env, SensorDrivenPolicy.from_env(env, params=params), steps, seed=seed)
    finally:
        env.close()


# --------------------------------------------------------------------------- measurements
def velocities(tr: Trace) -> dict[str, np.ndarray]:
    """Per step: heading-frame ``vx`` (forward), ``vy`` (left), ``speed`` (cm/s) and
    ``yaw_rate`` (deg/s, + = left), from the recorded trunk pose (the first step from the
    second's pose, i.e. 0)."""
    p = np.asarray(tr.xy_yaw, dtype=float)
    if len(p) < 2:
        z = np.zeros(len(p))
        return {"vx": z, "vy": z, "speed": z, "yaw_rate": z}
    d = np.diff(p, axis=0, prepend=p[:1])
    dyaw = (d[:, 2] + math.pi) % (2 * math.pi) - math.pi
    yaw = p[:, 2] - 0.5 * dyaw
    c, s = np.cos(yaw), np.sin(yaw)
    vx = 100.0 * (c * d[:, 0] + s * d[:, 1]) / tr.dt
    vy = 100.0 * (c * d[:, 1] - s * d[:, 0]) / tr.dt
    return {"vx": vx, "vy": vy, "speed": np.hypot(vx, vy), "yaw_rate": np.degrees(dyaw / tr.dt)}


def smooth(x: np.ndarray, n: int = 25) -> np.ndarray:
    """Centred moving mean over ``n`` steps (1 s at 25 Hz); the window shrinks at the ends."""
    x = np.asarray(x, dtype=float)
    if n <= 1 or len(x) == 0:
        return x.copy()
    k = np.ones(min(n, len(x)))
    return np.convolve(x, k, "same") / np.convolve(np.ones_like(x), k, "same")


def segments(tr: Trace) -> list[tuple[str, int, int]]:
    """(label, start, stop) of the runs of equal ``labels``."""
    out: list[tuple[str, int, int]] = []
    start = 0
    lab = tr.labels
    for k in range(1, len(lab) + 1):
        if k == len(lab) or lab[k] != lab[start]:
            out.append((lab[start], start, k))
            start = k
    return out


def phase_lead(x: np.ndarray, y: np.ndarray) -> float:
    """Degrees by which ``x`` leads ``y`` at the dominant frequency of ``x`` (in [-180, 180));
    NaN when ``x`` does not oscillate."""
    x = np.asarray(x, dtype=float) - np.mean(x)
    y = np.asarray(y, dtype=float) - np.mean(y)
    if len(x) < 8 or x.std() < 1e-3 or y.std() < 1e-3:
        return math.nan
    w = np.hanning(len(x))
    fx, fy = np.fft.rfft(x * w), np.fft.rfft(y * w)
    k = int(np.argmax(np.abs(fx[1:]))) + 1
    lead = math.degrees(np.angle(fx[k]) - np.angle(fy[k]))
    return float((lead + 180.0) % 360.0 - 180.0)


def dominant_frequency(x: np.ndarray, dt: float) -> float:
    """Hz of the largest non-zero FFT bin of ``x`` (0 when flat)."""
    x = np.asarray(x, dtype=float) - np.mean(x)
    if len(x) < 8 or x.std() < 1e-3:
        return 0.0
    pad = 8 * len(x)
    f = np.abs(np.fft.rfft(x * np.hanning(len(x)), n=pad))
    k = int(np.argmax(f[1:])) + 1
    return float(k / (pad * dt))


def segment_table(tr: Trace, settle: int = SETTLE_STEPS, leg: str = "L1") -> list[dict]:
    """Per pattern segment, after ``settle`` steps: mean vx, vy, yaw rate, the fewest feet down,
    the alternation of the two leg groups, the amplitude (max - min) of the ``leg``'s TC, CTr,
    FTi angles and the phase by which its TC angle leads its CTr angle."""
    from amos_gym.robots import get_robot

    a = tr.arrays()
    v = velocities(tr)
    i = tr.leg_names.index(leg)
    spec = get_robot("wd06" if len(tr.leg_names) == 6 else "wd08")
    groups = np.asarray(spec.groups)
    rows = []
    for label, s, e in segments(tr):
        s2 = min(s + settle, e - 1)
        down = a["contacts"][s2:e] > CONTACT_ON
        ga, gb = down[:, groups > 0].sum(1), down[:, groups < 0].sum(1)
        alt = -float(np.corrcoef(ga, gb)[0, 1]) if ga.std() > 0 and gb.std() > 0 else 0.0
        q = a["joint_angles"][s2:e, 3 * i : 3 * i + 3]
        rows.append(
            {
                "pattern": label,
                "label": LABELS.get(label, label),
                "start": s,
                "stop": e,
                "vx": float(v["vx"][s2:e].mean()),
                "vy": float(v["vy"][s2:e].mean()),
                "yaw_rate": float(v["yaw_rate"][s2:e].mean()),
                "min_feet_down": int(down.sum(1).min()),
                "alternation": alt,
                "amp_tc": float(np.ptp(q[:, 0])),
                "amp_ctr": float(np.ptp(q[:, 1])),
                "amp_fti": float(np.ptp(q[:, 2])),
                "tc_leads_ctr": phase_lead(q[:, 0], q[:, 1]),
            }
        )
    return rows


def format_table(rows: Sequence[dict], keys: Sequence[str] | None = None) -> str:
    """A fixed-width text table of ``rows`` (floats with 2 decimals)."""
    if not rows:
        return ""
    keys = list(keys or rows[0].keys())
    cells = [[k for k in keys]]
    for r in rows:
        cells.append([f"{r[k]:+.2f}" if isinstance(r[k], float) else str(r[k]) for k in keys])
    width = [max(len(c[j]) for c in cells) for j in range(len(keys))]
    return "\n".join("  ".join(c[j].rjust(width[j]) for j in range(len(keys))) for c in cells)


def intervals(x: np.ndarray, threshold: float = 0.5, above: bool = True) -> list[tuple[int, int]]:
    """(first, last + 1) step of every run where ``x > threshold`` (``above``) or ``<``."""
    on = np.asarray(x) > threshold if above else np.asarray(x) < threshold
    edges = np.flatnonzero(np.diff(np.r_[0, on.astype(np.int8), 0]))
    return [(int(s), int(e)) for s, e in zip(edges[::2], edges[1::2], strict=True)]


def _mean(x: np.ndarray) -> float:
    return float(np.mean(x)) if len(x) else math.nan


def summary(tr: Trace, kind: str) -> dict[str, float]:
    """The numbers of a sensor-driven figure; ``kind`` is ``reflex``, ``escape`` or a scene.

    - ``reflex`` (Fig. 21): the steps where UD rises / o_NP1 > 0.5 starts and ends, the forward
      speed before and after, the largest |motor output - posture| while the reflex is on.
    - ``escape`` (Fig. 22): the step IR_RP first reads > 0.05, o_NP2 > 0.5 on / off, the mean
      speed before, during and after, the peak 1-s mean speed, and the TL1 frequency before and
      during.
    - ``side`` (Fig. 23): o_NP3 < 0.5 on / off and vx, vy, yaw rate during it.
    - ``front_left`` (Fig. 24): the turn (o1_NP4 > 0 > o2_NP4) and the o_NP3 windows, the yaw rate
      during the turn and vx, vy during the FDiR.
    - ``head_on`` (Fig. 25): the backward window (both NP4 outputs > 0) and the turn after it,
      vx during the backward walk and the yaw rate during the turn.

    Velocities are in cm/s and deg/s and are taken 3 steps after the signal (motor lag).
    """
    a = tr.arrays()
    v = velocities(tr)
    n = len(a["t"])
    lag = 3
    out: dict[str, float] = {}

    def window(prefix: str, iv: list[tuple[int, int]]) -> tuple[int, int] | None:
        if not iv:
            out[f"{prefix}_on"] = out[f"{prefix}_off"] = math.nan
            return None
        s, e = iv[0][0], iv[-1][1]
        out[f"{prefix}_on"], out[f"{prefix}_off"] = float(s), float(e)
        return s, e

    def vel(prefix: str, w: tuple[int, int] | None, keys: Sequence[str]) -> None:
        for key in keys:
            out[f"{prefix}_{key}"] = (
                _mean(v[key][min(w[0] + lag, n) : min(w[1] + lag, n)]) if w else math.nan
            )

    if kind == "reflex":
        ud_up = intervals(a["ud"], 0.5)
        out["ud_up"] = float(ud_up[0][0]) if ud_up else math.nan
        w = window("np1", intervals(a["NP1"], 0.5))
        first = w[0] if w else n
        out["vx_before"] = _mean(v["vx"][25:first])
        out["vx_after"] = _mean(v["vx"][w[1] + 25 :]) if w else math.nan
        posture = reflex_posture([make_leg(n) for n in tr.leg_names])
        if w:
            held = a["actions"][w[0] + lag : w[1]]
            out["posture_error"] = float(np.abs(held - posture).max()) if len(held) else math.nan
        else:
            out["posture_error"] = math.nan
    elif kind == "escape":
        rp = intervals(a["ir"][:, tr.ir_names.index("RP")], 0.05)
        out["rp_seen"] = float(rp[0][0]) if rp else math.nan
        w = window("np2", intervals(a["NP2"], 0.5))
        first = w[0] if w else n
        sp = v["vx"]
        out["vx_before"] = _mean(sp[25:first])
        out["vx_during"] = _mean(sp[w[0] + lag : w[1] + lag]) if w else math.nan
        out["vx_after"] = _mean(sp[w[1] + 50 :]) if w else math.nan
        out["vx_peak_1s"] = float(smooth(sp)[12:-12].max())
        tl1 = a["actions"][:, tr.motor_names.index("TL1")]
        out["freq_before"] = dominant_frequency(tl1[25:first], tr.dt)
        out["freq_during"] = dominant_frequency(tl1[w[0] : w[1]], tr.dt) if w else math.nan
    elif kind == "side":
        w = window("fdir", intervals(a["NP3"], 0.5, above=False))
        vel("fdir", w, ("vx", "vy", "yaw_rate"))
        out["vx_after"] = _mean(v["vx"][w[1] + 25 :]) if w else math.nan
    elif kind in ("front_left", "head_on"):
        o1, o2 = a["NP4.o1"], a["NP4.o2"]
        if kind == "front_left":
            w = window("turn", intervals((o1 > 0) & (o2 < 0), 0.5))
            vel("turn", w, ("yaw_rate",))
            w = window("fdir", intervals(a["NP3"], 0.5, above=False))
            vel("fdir", w, ("vx", "vy"))
        else:
            w = window("backward", intervals((o1 > 0) & (o2 > 0), 0.5))
            vel("backward", w, ("vx",))
            one = (o1 > 0) != (o2 > 0)
            if w:
                one[: w[1]] = False
            t = window("turn", intervals(one, 0.5))
            vel("turn", t, ("yaw_rate",))
            out["turn_right"] = float(bool(t) and float(np.mean(o1[t[0] : t[1]] > 0)) > 0.5)
    else:
        raise ValueError(f"unknown kind {kind!r}; use reflex, escape or one of {', '.join(SCENES)}")
    return out


# --------------------------------------------------------------------------- drawing
_SIGNAL_LABELS = {
    "NP1": "o_NP1 -> I1",
    "NP2": "o_NP2 -> CPG",
    "NP3": "o_NP3 -> I2",
    "NP3.L2": "I_NP3_L2",
    "NP3.R2": "I_NP3_R2 -> I3",
    "NP4.I1": "I1_NP4 (left mean)",
    "NP4.I2": "I2_NP4 (right mean)",
    "NP4.o1": "o1_NP4 -> I5",
    "NP4.o2": "o2_NP4 -> I4",
    "UD": "raw UD",
    "vx": "vx (cm/s)",
    "vy": "vy (cm/s)",
    "speed": "speed (cm/s)",
    "yaw_rate": "yaw rate (deg/s)",
    "vx_1s": "vx, 1-s mean (cm/s)",
    "vy_1s": "vy, 1-s mean (cm/s)",
    "speed_1s": "speed, 1-s mean (cm/s)",
    "yaw_rate_1s": "yaw rate, 1-s mean (deg/s)",
}


def series(tr: Trace, key: str) -> tuple[np.ndarray, str]:
    """A signal of ``tr`` by name and its legend label.

    Names: a motor (``TL1``: its motor-neuron output), ``angle:TL1`` (the joint angle sensor),
    ``contact:L1`` (foot contact), ``IR_FL`` (raw IR), ``UD``, a preprocessing signal (``NP1``,
    ``NP2``, ``NP3``, ``NP3.L2``, ``NP4.I1``, ``NP4.o1``, ..., ``I1``..``I5``) or a velocity
    (``vx``, ``vy``, ``speed``, ``yaw_rate``; cm/s, deg/s; with ``_1s``: the 1-s moving mean).
    """
    a = tr.arrays()
    if key.startswith("angle:"):
        m = key.split(":", 1)[1]
        return a["joint_angles"][:, tr.motor_names.index(m)], f"{m} angle"
    if key.startswith("contact:"):
        leg = key.split(":", 1)[1]
        return a["contacts"][:, tr.leg_names.index(leg)], f"foot contact {leg}"
    if key.startswith("IR_"):
        return a["ir"][:, tr.ir_names.index(key[3:])], f"raw {key}"
    if key == "UD":
        return a["ud"], "raw UD"
    base = key[:-3] if key.endswith("_1s") else key
    if base in ("vx", "vy", "speed", "yaw_rate"):
        y = velocities(tr)[base]
        return (smooth(y) if base != key else y), _SIGNAL_LABELS[key]
    if key in tr.motor_names:
        return a["actions"][:, tr.motor_names.index(key)], key
    if key in a:
        return a[key], _SIGNAL_LABELS.get(key, key)
    raise KeyError(f"unknown signal {key!r} (see amos_gym.figures.behaviour.series)")


def _shade(ax: Any, tr: Trace, t: np.ndarray, text: bool) -> None:
    for k, (label, s, _e) in enumerate(segments(tr)):
        if not label:
            continue
        if k:
            ax.axvline(t[s], color="0.5", lw=0.8, ls=":")
        if text:
            ax.text(
                t[s], 1.02, LABELS.get(label, label), transform=ax.get_xaxis_transform(), fontsize=8
            )


def _mark(ax: Any, t: np.ndarray, marks: Sequence[tuple[int, str]], text: bool) -> None:
    for k, name in marks:
        if 0 <= k < len(t):
            ax.axvline(t[k], color="tab:red", lw=0.8, ls="--")
            if text:
                ax.text(
                    t[k],
                    1.02,
                    name,
                    transform=ax.get_xaxis_transform(),
                    fontsize=8,
                    color="tab:red",
                )


Panel = tuple[str, Sequence[str]]


def plot_panels(
    tr: Trace,
    panels: Sequence[Panel],
    title: str = "",
    marks: Sequence[tuple[int, str]] = (),
    steps_axis: bool = True,
    height: float = 1.35,
) -> Figure:
    """One row per panel ``(ylabel, [signal names])`` (see :func:`series`); the first signal of a
    panel is drawn solid, the next ones dashed, as in the paper's before / after preprocessing
    plots. Pattern segments are marked from ``tr.labels``; ``marks`` adds (step, text) lines.
    The x axis counts control steps (as the paper's figures) or seconds."""
    fig = Figure(figsize=(9, 0.6 + height * len(panels)))
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    n = len(tr.actions)
    t = np.arange(n) if steps_axis else np.arange(n) * tr.dt
    styles = ("-", "--", ":", "-.")
    for r, (ax, (ylabel, keys)) in enumerate(zip(axes, panels, strict=True)):
        lo, hi = math.inf, -math.inf
        for j, key in enumerate(keys):
            y, label = series(tr, key)
            ax.plot(t, y, lw=1.0, ls=styles[j % len(styles)], label=label)
            lo, hi = min(lo, float(np.min(y))), max(hi, float(np.max(y)))
        if lo >= -1.001 and hi <= 1.001:  # activations: a fixed scale, as in the paper
            ax.set_ylim((-0.05, 1.15) if lo >= -0.001 else (-1.15, 1.15))
        ax.set_ylabel(ylabel, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(loc="upper right", fontsize=7, ncol=4, framealpha=0.8)
        _shade(ax, tr, t, text=r == 0)
        _mark(ax, t, marks, text=r == 0)
    axes[-1].set_xlabel("time (steps, 25 Hz)" if steps_axis else "time (s)")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def plot_leg_and_gait(tr: Trace, leg: str = "L1", title: str = "") -> Figure:
    """Figs. 12-13: (a) the TC, CTr and FTi angle sensor signals of ``leg``, (b) the gait
    diagram (stance phases in gray), pattern segments marked."""
    side, idx = leg[0], leg[1:]
    fig = Figure(figsize=(9, 6.2))
    axes = fig.subplots(4, 1, sharex=True, gridspec_kw={"height_ratios": [1, 1, 1, 1.6]})
    n = len(tr.actions)
    t = np.arange(n)
    for k, (ax, j) in enumerate(zip(axes[:3], "TCF", strict=True)):
        y, label = series(tr, f"angle:{j}{side}{idx}")
        ax.plot(t, y, color="k", lw=1.0, label=label)
        ax.set_ylim(-1.15, 1.15)
        ax.set_ylabel("Amp.", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(loc="upper right", fontsize=7)
        _shade(ax, tr, t, text=k == 0)
    ax = axes[3]
    down = tr.arrays()["contacts"] > CONTACT_ON
    for j in range(len(tr.leg_names)):
        runs = intervals(down[:, j], 0.5)
        ax.broken_barh([(s, e - s) for s, e in runs], (j - 0.4, 0.8), color="0.45")
    ax.set_yticks(range(len(tr.leg_names)), tr.leg_names, fontsize=7)
    ax.set_ylim(-0.6, len(tr.leg_names) - 0.4)
    ax.invert_yaxis()
    ax.set_ylabel("stance (gray)", fontsize=8)
    ax.set_xlabel("time (steps, 25 Hz)")
    _shade(ax, tr, t, text=False)
    fig.suptitle(title or f"(a) joint angle signals of leg {leg}; (b) gait diagram", fontsize=10)
    fig.tight_layout()
    return fig


def to_png(fig: Figure, dpi: int = 80) -> bytes:
    """The figure as PNG bytes (for ``IPython.display.Image`` or a file)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()
