"""Drawings of simulated runs: the behaviour figures (Figs. 11-16, 21-25).

Every function draws a :class:`~amos_gym.rollout.Trace` (or measured data) that an experiment
produced; nothing here runs the simulation or measures. The runs come from
:func:`amos_gym.experiments.behaviour.pattern_run` (Figs. 12-16),
:func:`~amos_gym.experiments.reactive_reflex.reflex_trial` (Fig. 21),
:func:`~amos_gym.experiments.reactive_escape.escape_trial` (Fig. 22) and
:func:`~amos_gym.experiments.reactive_scenes.scene_trial` (Figs. 23-25); see
``notebooks/02_behaviours.ipynb``.

:func:`series` looks a signal of a trace up by name, :func:`plot_panels` stacks named signals,
:func:`plot_leg_and_gait` draws one leg's joint angles above the gait diagram (Figs. 12-13),
:func:`plot_input_plane` the (I4, I5) plane (Fig. 11); :func:`to_png` renders a figure.
Matplotlib ``Figure`` objects, no pyplot state.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from amos_gym.contract import CONTROL_HZ, IR_NAMES
from amos_gym.experiments.behaviour import LABELS
from amos_gym.experiments.signals import intervals, segments
from amos_gym.rollout import Trace
from amos_gym.rollout.metrics import feet_down

STEPS_AXIS = f"time (steps, {CONTROL_HZ:g} Hz)"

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


def smooth(x: np.ndarray, n: int) -> np.ndarray:
    """Centred moving mean over ``n`` steps; the window shrinks at the ends."""
    x = np.asarray(x, dtype=float)
    if n <= 1 or len(x) == 0:
        return x.copy()
    k = np.ones(min(n, len(x)))
    return np.convolve(x, k, "same") / np.convolve(np.ones_like(x), k, "same")


def velocities(tr: Trace) -> dict[str, np.ndarray]:
    """Per step, from the env's step info: heading-frame ``vx`` (forward), ``vy`` (left),
    ``speed`` (cm/s) and ``yaw_rate`` (deg/s, + = left)."""
    vx = 100.0 * np.asarray(tr.info["forward_velocity"])
    vy = 100.0 * np.asarray(tr.info["lateral_velocity"])
    return {
        "vx": vx,
        "vy": vy,
        "speed": np.hypot(vx, vy),
        "yaw_rate": np.degrees(np.asarray(tr.info["yaw_rate"])),
    }


def series(tr: Trace, key: str) -> tuple[np.ndarray, str]:
    """A signal of ``tr`` by name and its legend label.

    Names: a motor (``TL1``: its motor-neuron output), ``angle:TL1`` (the joint angle sensor),
    ``contact:L1`` (foot contact), ``IR_FL`` (IR reading), ``UD``, a preprocessing signal
    (``NP1``, ``NP2``, ``NP3``, ``NP3.L2``, ``NP4.I1``, ``NP4.o1``, ..., ``I1``..``I5``) or a
    velocity (``vx``, ``vy``, ``speed``, ``yaw_rate``; cm/s, deg/s; with ``_1s``: the 1-s moving
    mean).
    """
    names = list(tr.action_names)
    if key.startswith("angle:"):
        m = key.split(":", 1)[1]
        return np.asarray(tr.observations["joint_angles"])[:, names.index(m)], f"{m} angle"
    if key.startswith("contact:"):
        leg = key.split(":", 1)[1]
        return np.asarray(tr.foot_contacts)[:, tr.leg_names.index(leg)], f"foot contact {leg}"
    if key.startswith("IR_") and key[3:] in IR_NAMES:
        return np.asarray(tr.observations["ir"])[:, IR_NAMES.index(key[3:])], f"raw {key}"
    if key == "UD":
        return np.asarray(tr.observations["ud"])[:, 0], "raw UD"
    base = key.removesuffix("_1s")
    if base in ("vx", "vy", "speed", "yaw_rate"):
        y = velocities(tr)[base]
        return (smooth(y, round(1.0 / tr.dt)) if base != key else y), _SIGNAL_LABELS[key]
    if key in names:
        return np.asarray(tr.actions)[:, names.index(key)], key
    if key in tr.signals:
        return np.asarray(tr.signals[key]), _SIGNAL_LABELS.get(key, key)
    raise KeyError(f"unknown signal {key!r} (see amos_gym.figures.behaviour.series)")


def _shade(ax: Any, tr: Trace, t: np.ndarray, text: bool) -> None:
    for k, (label, s, _e) in enumerate(segments(tr.labels)):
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
                    t[k], 1.02, name, transform=ax.get_xaxis_transform(), fontsize=8,
                    color="tab:red",
                )  # fmt: skip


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
    t = np.arange(tr.steps) if steps_axis else tr.t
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
    axes[-1].set_xlabel(STEPS_AXIS if steps_axis else "time (s)")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def plot_leg_and_gait(tr: Trace, leg: str = "L1", title: str = "") -> Figure:
    """Figs. 12-13: (a) the TC, CTr and FTi angle sensor signals of ``leg`` (and, dashed, their
    motor-neuron outputs), (b) the gait diagram (stance phases in gray), segments marked."""
    side, idx = leg[0], leg[1:]
    fig = Figure(figsize=(9, 6.2))
    axes = fig.subplots(4, 1, sharex=True, gridspec_kw={"height_ratios": [1, 1, 1, 1.6]})
    t = np.arange(tr.steps)
    for k, (ax, j) in enumerate(zip(axes[:3], "TCF", strict=True)):
        m = f"{j}{side}{idx}"
        y, label = series(tr, f"angle:{m}")
        ax.plot(t, y, color="k", lw=1.0, label=label)
        ax.plot(t, series(tr, m)[0], color="tab:blue", lw=0.8, ls="--", label=f"{m} motor neuron")
        ax.set_ylim(-1.15, 1.15)
        ax.set_ylabel("Amp.", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(loc="upper right", fontsize=7, ncol=2)
        _shade(ax, tr, t, text=k == 0)
    ax = axes[3]
    down = feet_down(tr)
    for j in range(len(tr.leg_names)):
        runs = intervals(down[:, j], 0.5)
        ax.broken_barh([(s, e - s) for s, e in runs], (j - 0.4, 0.8), color="0.45")
    ax.set_yticks(range(len(tr.leg_names)), tr.leg_names, fontsize=7)
    ax.set_ylim(-0.6, len(tr.leg_names) - 0.4)
    ax.invert_yaxis()
    ax.set_ylabel("stance (gray)", fontsize=8)
    ax.set_xlabel(STEPS_AXIS)
    _shade(ax, tr, t, text=False)
    fig.suptitle(title or f"(a) joint angle signals of leg {leg}; (b) gait diagram", fontsize=10)
    fig.tight_layout()
    return fig


def plot_input_plane(plane: dict[str, np.ndarray], title: str = "") -> Figure:
    """Fig. 11 analogue: forward speed and yaw rate over the (I4, I5) plane
    (:func:`amos_gym.experiments.behaviour.input_plane`)."""
    fig = Figure(figsize=(11, 4.8))
    axes = fig.subplots(1, 2)
    ext = (plane["I5"][0], plane["I5"][-1], plane["I4"][0], plane["I4"][-1])
    for ax, key, label, cmap in (
        (axes[0], "vx", "forward speed vx (cm/s)", "RdBu_r"),
        (axes[1], "yaw_rate", "yaw rate (deg/s, + = left)", "PuOr_r"),
    ):
        z = plane[key]
        lim = float(np.abs(z).max()) or 1.0
        im = ax.imshow(z, origin="lower", extent=ext, cmap=cmap, vmin=-lim, vmax=lim)
        ax.plot([-1, 1], [-1, 1], "k--", lw=0.8)
        ax.set_xlabel("I5 (right VRN)")
        ax.set_ylabel("I4 (left VRN)")
        ax.set_title(label)
        fig.colorbar(im, ax=ax, shrink=0.85)
    fig.suptitle(title or "Fig. 11: the (I4, I5) input plane (I1 = 0, I2 = 1, I3 = 1)")
    fig.tight_layout()
    return fig


def to_png(fig: Figure, dpi: int = 80) -> bytes:
    """The figure as PNG bytes (for ``IPython.display.Image`` or a file)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()
