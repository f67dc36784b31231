"""Figures of ``amos demo`` and ``amos run``: a sensor-driven run's signals (compare Figs.
21-25) and the trunk path from above. They draw a :class:`~amos_gym.rollout.Trace` and return
matplotlib ``Figure`` objects; :func:`save` writes one as a PNG."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from matplotlib.transforms import Affine2D

from amos_gym.figures.behaviour import series
from amos_gym.rollout import Trace

Footprint = tuple[float, float, float, float, float]  # x, y, yaw, half_x, half_y


def save(fig: Figure, path: str | Path, dpi: int = 110) -> Path:
    """Write ``fig`` as a PNG at ``path`` (folders created); returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    return path


#: Panels of :func:`plot_sensor_driven`: (ylabel, [(signal, style)]), signals as in ``series``.
SENSOR_PANELS: tuple[tuple[str, tuple[tuple[str, str], ...]], ...] = (
    ("raw IR", (("IR_FL", "-"), ("IR_L1", "-"), ("IR_FR", "-"), ("IR_R1", "-"))),
    ("NP4", (("NP4.I1", "-"), ("NP4.o1", "--"), ("NP4.I2", "-"), ("NP4.o2", "--"))),
    ("NP3", (("IR_L2", "-"), ("IR_R2", "-"), ("NP3", "--"), ("NP3.R2", ":"))),
    ("NP1, NP2", (("IR_RP", "-"), ("NP2", "--"), ("UD", "-"), ("NP1", "--"))),
    ("TC motors", (("TL1", "-"), ("TR1", "-"))),
    ("CTr, FTi", (("CL1", "-"), ("FL1", "-"))),
)


def plot_sensor_driven(tr: Trace, title: str = "") -> Figure:
    """Figs. 21-25 style: raw sensors, preprocessing outputs and the left front leg's motors."""
    fig = Figure(figsize=(10, 11))
    axes = fig.subplots(len(SENSOR_PANELS), 1, sharex=True)
    t = tr.t
    for k, (ax, (ylabel, keys)) in enumerate(zip(axes, SENSOR_PANELS, strict=True)):
        for key, ls in keys:
            y, label = series(tr, key)
            ax.plot(t, y, lw=1.4 if ls != "-" else 0.9, ls=ls, label=label)
        ax.set_ylabel(ylabel)
        ax.legend(loc="upper left", fontsize=7, ncol=4, framealpha=0.8)
        ax.set_ylim((-0.05, 1.35) if k in (0, 3) else (-1.15, 1.6))
    axes[0].set_title(title or "sensor-driven control (compare Figs. 21-25)")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return fig


def plot_path(
    tr: Trace, title: str = "trunk path", footprints: Sequence[Footprint] | None = None
) -> Figure:
    """The trunk path from above (reset position included), over the obstacles' footprints."""
    xy = tr.xy
    fig = Figure(figsize=(6, 6))
    ax = fig.subplots()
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
    fig.tight_layout()
    return fig
