"""Figures of simulated runs: joint signals and gait diagrams (Figs. 12-16), sensor-driven
runs (Figs. 21-25). Matplotlib with the Agg backend; every function writes one PNG."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from amos_gym.experiments.record import Trace


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(plt, fig, path: str | Path) -> Path:
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _segments(ax, t: np.ndarray, labels: list[str]) -> None:
    """Shade and name the pattern segments of a run."""
    if not labels or not any(labels):
        return
    start = 0
    for k in range(1, len(labels) + 1):
        if k == len(labels) or labels[k] != labels[start]:
            ax.axvline(t[start], color="0.6", lw=0.8, ls=":")
            ax.text(t[start], 1.02, labels[start], transform=ax.get_xaxis_transform(), fontsize=8)
            start = k


def plot_leg_and_gait(tr: Trace, path: str | Path, leg: str = "L1", title: str = "") -> Path:
    """Figs. 12-13: (a) TC, CTr, FTi angle signals of one leg, (b) the gait diagram."""
    plt = _plt()
    a = tr.arrays()
    t = a["t"]
    i = tr.leg_names.index(leg)
    side, idx = leg[0], leg[1:]
    names = (f"T{side}{idx}", f"C{side}{idx}", f"F{side}{idx}")
    fig, axes = plt.subplots(
        4, 1, figsize=(10, 7.5), sharex=True, gridspec_kw={"height_ratios": [1, 1, 1, 1.6]}
    )
    for k, (ax, name) in enumerate(zip(axes[:3], names, strict=True)):
        ax.plot(t, a["joint_angles"][:, 3 * i + k], color="k", lw=1.0, label=f"{name} angle")
        ax.plot(
            t,
            a["actions"][:, 3 * i + k],
            color="tab:blue",
            lw=0.8,
            ls="--",
            label=f"{name} motor neuron",
        )
        ax.set_ylim(-1.15, 1.15)
        ax.set_ylabel("Amp.")
        ax.legend(loc="upper right", fontsize=7, ncol=2)
        _segments(ax, t, tr.labels) if k == 0 else None
    ax = axes[3]
    down = a["contacts"] > 0.05
    for j in range(len(tr.leg_names)):
        on = down[:, j]
        edges = np.flatnonzero(np.diff(np.r_[0, on.astype(int), 0]))
        for s, e in zip(edges[::2], edges[1::2], strict=True):
            ax.broken_barh([(t[s], t[min(e, len(t) - 1)] - t[s])], (j - 0.4, 0.8), color="0.45")
    ax.set_yticks(range(len(tr.leg_names)), tr.leg_names)
    ax.set_ylim(-0.6, len(tr.leg_names) - 0.4)
    ax.invert_yaxis()
    ax.set_ylabel("stance (gray)")
    ax.set_xlabel("time (s)")
    axes[0].set_title(title or f"(a) joint signals of leg {leg}; (b) gait diagram", pad=16)
    return _save(plt, fig, path)


def plot_sensor_driven(tr: Trace, path: str | Path, title: str = "") -> Path:
    """Figs. 21-25: raw sensors, preprocessing outputs, and the left front leg's motors."""
    plt = _plt()
    a = tr.arrays()
    t = a["t"]
    ir = {n: a["ir"][:, k] for k, n in enumerate(tr.ir_names)}
    fig, axes = plt.subplots(6, 1, figsize=(10, 11), sharex=True)
    ax = axes[0]
    for n in ("FL", "L1", "FR", "R1"):
        ax.plot(t, ir[n], lw=0.9, label=f"IR_{n}")
    ax.set_ylabel("raw IR")
    ax.set_title(title or "sensor-driven control (compare Figs. 21-25)")
    ax = axes[1]
    ax.plot(t, a["NP4.I1"], color="tab:blue", lw=0.8, label="I1_NP4 (left mean)")
    ax.plot(t, a["NP4.o1"], color="tab:blue", lw=1.4, ls="--", label="o1_NP4 -> I5")
    ax.plot(t, a["NP4.I2"], color="tab:red", lw=0.8, label="I2_NP4 (right mean)")
    ax.plot(t, a["NP4.o2"], color="tab:red", lw=1.4, ls="--", label="o2_NP4 -> I4")
    ax.set_ylabel("NP4")
    ax = axes[2]
    ax.plot(t, ir["L2"], color="tab:green", lw=0.8, label="raw IR_L2")
    ax.plot(t, ir["R2"], color="tab:purple", lw=0.8, label="raw IR_R2")
    ax.plot(t, a["NP3"], color="k", lw=1.4, ls="--", label="o_NP3 -> I2")
    ax.plot(t, a["NP3.R2"], color="tab:purple", lw=1.2, ls=":", label="I_NP3_R2 -> I3")
    ax.set_ylabel("NP3")
    ax = axes[3]
    ax.plot(t, ir["RP"], color="tab:orange", lw=0.8, label="raw IR_RP")
    ax.plot(t, a["NP2"], color="tab:orange", lw=1.4, ls="--", label="o_NP2 (CPG)")
    ax.plot(t, a["ud"], color="tab:brown", lw=0.8, label="raw UD")
    ax.plot(t, a["NP1"], color="tab:brown", lw=1.4, ls="--", label="o_NP1 -> I1")
    ax.set_ylabel("NP1, NP2")
    mi = {n: k for k, n in enumerate(tr.motor_names)}
    ax = axes[4]
    for n in ("TL1", "TR1"):
        ax.plot(t, a["actions"][:, mi[n]], lw=0.9, label=n)
    ax.set_ylabel("TC motors")
    ax = axes[5]
    for n in ("CL1", "FL1"):
        ax.plot(t, a["actions"][:, mi[n]], lw=0.9, label=n)
    ax.set_ylabel("CTr, FTi")
    ax.set_xlabel("time (s)")
    for k, ax in enumerate(axes):
        ax.legend(loc="upper left", fontsize=7, ncol=4, framealpha=0.8)
        ax.set_ylim((-0.05, 1.35) if k in (0, 3) else (-1.15, 1.6))
    return _save(plt, fig, path)


def plot_path(
    tr: Trace,
    path: str | Path,
    title: str = "trunk path",
    footprints: list[tuple[float, float, float, float, float]] | None = None,
) -> Path:
    """The trunk path from above, over the obstacles' (x, y, yaw, half_x, half_y)."""
    plt = _plt()
    from matplotlib.patches import Rectangle
    from matplotlib.transforms import Affine2D

    xy = np.asarray(tr.xy_yaw)[:, :2]
    fig, ax = plt.subplots(figsize=(6, 6))
    for x, y, yaw, hx, hy in footprints or []:
        box = Rectangle((-hx, -hy), 2 * hx, 2 * hy, color="0.6")
        box.set_transform(Affine2D().rotate(yaw).translate(x, y) + ax.transData)
        ax.add_patch(box)
    ax.plot(xy[:, 0], xy[:, 1], "k-", lw=1)
    ax.plot(*xy[0], "go", label="start")
    ax.plot(*xy[-1], "rs", label="end")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.legend()
    return _save(plt, fig, path)
