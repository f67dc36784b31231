"""Drawings of the paper's module figures (Figs. 7-10, 18e-f, 20c) from the implementation.

Each ``figNN`` function computes its data with :mod:`amos_gym.figures.data` (or takes it)
and returns a :class:`matplotlib.figure.Figure`; :func:`draw_all` writes them as PNG files.
No pyplot and no backend switch: figures render through Agg when saved.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from matplotlib import rc_context
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from amos_gym.contract import CONTROL_HZ
from amos_gym.figures import data as D

STYLE = {
    "font.size": 9,
    "axes.titlesize": 9.5,
    "axes.titleweight": "bold",
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "legend.framealpha": 0.9,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.grid": True,
    "grid.alpha": 0.25,
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.4,
    "savefig.dpi": 150,
    "figure.dpi": 100,
}
C1, C2 = "#1f4e9c", "#c0392b"  # H1-like and H2-like colours
GREY = "0.45"
TIME = f"Time [steps] ({CONTROL_HZ:g} Hz)"


@contextmanager
def _style() -> Iterator[None]:
    with rc_context(STYLE):
        yield


def _figure(w: float, h: float) -> Figure:
    return Figure(figsize=(w, h), layout="constrained")


def _panel(ax: Axes, label: str, title: str) -> None:
    ax.set_title(f"({label}) {title}", loc="left")


# -- Fig. 7 -------------------------------------------------------------------------------
def fig07(d: D.FrequencySweep | None = None) -> Figure:
    """Fig. 7: weights A..K every 50 steps, H1, its spectra, frequency against o_NP2."""
    d = d or D.fig07_data()
    with _style():
        fig = _figure(12.0, 7.6)
        fig.suptitle(
            "Fig. 7  Frequency of the 2-neuron CPG: weight sets A to K (every 50 steps) "
            "and Eqs. 5-7",
            fontweight="bold",
        )
        left, right = fig.subfigures(1, 2, width_ratios=(1.45, 1.0), wspace=0.02)
        gs = left.add_gridspec(4, 1, height_ratios=(1, 1, 1, 1.5))
        ax_w = [left.add_subplot(gs[i]) for i in range(3)]
        ax_h = left.add_subplot(gs[3], sharex=ax_w[0])
        for a in ax_w[1:]:
            a.sharex(ax_w[0])
        ax_e, ax_f = right.subplots(2, 1)
        bounds = np.arange(0, len(d.t) + 1, D.SEGMENT)
        panels = (
            ("a", "W11 = W22", d.weights[:, 0], "k"),
            ("b", "W12", d.weights[:, 2], C1),
            ("c", "W21", d.weights[:, 3], C2),
        )
        for ax, (lab, name, w, col) in zip(ax_w, panels, strict=True):
            ax.step(d.t, w, where="post", color=col)
            ax.set_ylabel(name)
            _panel(ax, lab, f"{name} over time")
            ax.tick_params(labelbottom=False)
            lo, hi = w.min(), w.max()
            pad = 0.3 if lab == "a" else 0.12
            ax.set_ylim(lo - 0.12 * (hi - lo), hi + pad * (hi - lo))
        for k, name in enumerate(D.SET_NAMES):
            ax_w[0].annotate(
                name, (bounds[k] + D.SEGMENT / 2, d.sets[k, 0]), xytext=(0, 3),
                textcoords="offset points", ha="center", va="bottom", fontsize=8,
                fontweight="bold",
            )  # fmt: skip
        ax_h.plot(d.t, d.h1, color=C1, lw=1.0)
        ax_h.set_ylabel("Amp. (H1)")
        ax_h.set_xlabel(TIME)
        ax_h.set_ylim(-1.15, 1.15)
        _panel(ax_h, "d", "Output H1: low (A) to high (K) frequency")
        for ax in (*ax_w, ax_h):
            for b in bounds[1:-1]:
                ax.axvline(b, color=GREY, lw=0.5, ls=":")
            ax.set_xlim(0, bounds[-1])

        cmap = _cmap()
        n = len(D.SET_NAMES)
        ax_e.fill_between(
            d.spec_freq, d.sweep_spectrum / d.sweep_spectrum.max(), color="0.85",
            label="whole sweep A-K (d)", lw=0,
        )  # fmt: skip
        for j, name in enumerate(D.SET_NAMES):
            s = d.set_spectra[j] / d.set_spectra[j].max()
            col = cmap(j / (n - 1))
            ax_e.plot(d.spec_freq, s, color=col, lw=1.0)
            ax_e.annotate(
                name, (d.set_freq_hz[j], 1.02), ha="center", va="bottom", fontsize=7.5,
                color=col, fontweight="bold",
            )  # fmt: skip
        ax_e.set_xlim(0, 3.5)
        ax_e.set_ylim(0, 1.12)
        ax_e.set_xlabel("Frequency [Hz]")
        ax_e.set_ylabel("Normalised |FFT(H1)|")
        _panel(ax_e, "e", "Spectrum of H1, steady state of each set")
        ax_e.legend(loc="upper right", bbox_to_anchor=(1.0, 0.9))

        ax_f.plot(d.o_np2, d.mod_freq_hz, color="k", lw=1.2, label="Eqs. 5-7 (o_NP2)")
        o_sets = np.linspace(0.0, 1.0, n)
        ax_f.scatter(o_sets, d.set_freq_hz, c=[cmap(j / (n - 1)) for j in range(n)], s=28,
                     zorder=3, label="sets A..K")  # fmt: skip
        for j in (0, 5, n - 1):
            ax_f.annotate(
                f"{D.SET_NAMES[j]}: {d.set_freq_hz[j]:.2f} Hz ({d.set_period[j]:.1f} steps)",
                (o_sets[j], d.set_freq_hz[j]), xytext=(-8, 2) if j == n - 1 else (7, -6),
                textcoords="offset points", fontsize=7.5, ha="right" if j == n - 1 else "left",
            )  # fmt: skip
        ratio = d.mod_freq_hz[-1] / d.mod_freq_hz[0]
        ax_f.set_xlabel("o_NP2")
        ax_f.set_ylabel("Frequency of H1 [Hz]")
        ax_f.set_xlim(-0.03, 1.03)
        _panel(ax_f, "f", f"Frequency vs o_NP2 (x{ratio:.2f} at o_NP2 = 1)")
        ax_f.legend(loc="lower right")
    return fig


def _cmap() -> Callable[[float], tuple[float, float, float, float]]:
    from matplotlib import colormaps

    return colormaps["viridis"].resampled(256)


# -- Fig. 8 -------------------------------------------------------------------------------
def fig08(d: dict | None = None, window: tuple[int, int] = (0, 200)) -> Figure:
    """Fig. 8: (a) H1 and H2 over time, (b) the phase space (quasi-periodic attractor)."""
    d = d or D.cpg_outputs()
    a, b = window
    with _style():
        fig = _figure(11.0, 4.0)
        fig.suptitle(
            "Fig. 8  Neural oscillator (B1 = B2 = 0.01, W11 = W22 = 1.5, W12 = 0.4, W21 = -0.4)",
            fontweight="bold",
        )
        gs = fig.add_gridspec(1, 2, width_ratios=(2.1, 1.0))
        ax, ph = fig.add_subplot(gs[0]), fig.add_subplot(gs[1])
        t = d["t"][a:b]
        ax.plot(t, d["h1"][a:b], color=C1, label="H1")
        ax.plot(t, d["h2"][a:b], color=C2, ls="--", label="H2")
        ax.set_xlabel(TIME)
        ax.set_ylabel("Amp.")
        ax.set_xlim(a, b)
        ax.set_ylim(-1.1, 1.25)
        _panel(
            ax, "a",
            f"Outputs: period {d['period']:.1f} steps = {d['freq_hz']:.3f} Hz, "
            f"H2 leads H1 by {d['lead_rad']:.2f} rad",
        )  # fmt: skip
        ax.legend(loc="upper right", ncol=2)
        k = 10
        ph.plot(d["h1"][:k], d["h2"][:k], ".-", color="0.6", ms=3, lw=0.6,
                label=f"first {k} steps")  # fmt: skip
        ph.plot(d["h1"][k:], d["h2"][k:], ".", color="k", ms=2.0, label="attractor")
        ph.plot(d["h1"][0], d["h2"][0], "o", mfc="none", color=C2, ms=4, label="step 1")
        ph.set_xlabel("H1")
        ph.set_ylabel("H2")
        ph.set_aspect("equal")
        ph.set_xticks([-1, -0.5, 0, 0.5, 1])
        ph.set_yticks([-1, -0.5, 0, 0.5, 1])
        ph.set_xlim(-1.1, 1.1)
        ph.set_ylim(-1.1, 1.1)
        _panel(ph, "b", "Phase space H1-H2")
        ph.legend(loc="center left", bbox_to_anchor=(0.1, 0.5), fontsize=7)
    return fig


# -- Fig. 9 -------------------------------------------------------------------------------
def fig09(d: dict | None = None, surface: dict | None = None, amp: dict | None = None) -> Figure:
    """Fig. 9: (b) VRN output for y = +1 / -1, (c) the x*y surface, (d) graded amplitude."""
    d = d or D.vrn_outputs()
    surface = surface or D.vrn_surface()
    amp = amp or D.vrn_amplitude()
    with _style():
        fig = _figure(13.0, 4.0)
        fig.suptitle(
            "Fig. 9  Velocity regulating network (A = 1.7246, C = -1.7246, B = -2.48285)",
            fontweight="bold",
        )
        gs = fig.add_gridspec(1, 3, width_ratios=(1.8, 1.0, 1.05))
        ax, sf, am = (fig.add_subplot(gs[i]) for i in range(3))
        t = d["t"]
        ax.plot(t, d["x"][:, 0], color=GREY, lw=0.9, ls=":", label="x (from H14)")
        for j, (yv, ls) in enumerate(zip(d["y"], ("-", "--"), strict=True)):
            ax.plot(t, d["out"][:, j], color=C1 if yv > 0 else C2, ls=ls,
                    label=f"output, y = {yv:+.0f}")  # fmt: skip
        ax.set_xlabel(TIME)
        ax.set_ylabel("Amp.")
        ax.set_xlim(t[0], t[-1])
        ax.set_ylim(-1.0, 1.25)
        _panel(ax, "b", "VRN output (left, VRN_L.out): y = +1 solid, y = -1 dashed")
        ax.legend(loc="upper right", ncol=3)

        lv = np.linspace(-0.8, 0.8, 17)
        m = sf.contourf(surface["x"], surface["y"], surface["out"], levels=lv, cmap="RdBu_r",
                        extend="both")  # fmt: skip
        cs = sf.contour(surface["x"], surface["y"], surface["out"], levels=lv[::2], colors="k",
                        linewidths=0.4)  # fmt: skip
        sf.clabel(cs, fontsize=6, fmt="%.1f")
        fig.colorbar(m, ax=sf, label="VRN output", shrink=0.9, ticks=[-0.8, -0.4, 0, 0.4, 0.8])
        sf.set_xlabel("input x (periodic signal)")
        sf.set_ylabel("input y (I4)")
        sf.set_aspect("equal")
        sf.grid(False)
        _panel(sf, "c", "Static output ~ x * y")

        ya = amp["y"]
        am.plot(ya, amp["vrn_ptp"] / amp["vrn_ptp"].max(), color=C1, label="VRN output")
        am.plot(ya, amp["tc_ptp"] / amp["tc_ptp"].max(), color=C2, ls="--", label="TC motor (TL1)")
        r = D.vrn_amplitude_ratio(0.3)
        for v in (-0.3, 0.3):
            am.axvline(v, color=GREY, lw=0.6, ls=":")
        am.set_xlabel("y = I4 = I5")
        am.set_ylabel("Peak-to-peak / max")
        am.set_xlim(-1, 1)
        am.set_xticks([-1, -0.5, 0, 0.5, 1])
        am.set_ylim(0, 1.08)
        _panel(am, "d", "Graded amplitude")
        am.legend(loc="upper center", title=f"|y| = 0.3: VRN {r['vrn']:.2f}, TC {r['tc']:.2f}",
                  title_fontsize=7.5, fontsize=7.5)  # fmt: skip
    return fig


# -- Fig. 10 ------------------------------------------------------------------------------
def fig10(d: dict | None = None) -> Figure:
    """Fig. 10b-c: PSN outputs H13 and H14 for I3 = 0 and I3 = 1."""
    d = d or D.psn_outputs()
    with _style():
        fig = _figure(11.0, 5.2)
        fig.suptitle("Fig. 10  Phase switching network: outputs H13, H14", fontweight="bold")
        axes = fig.subplots(2, 1, sharex=True)
        t = d["t"]
        for j, (ax, lab) in enumerate(zip(axes, "bc", strict=True)):
            src13, src14 = ("H2", "H1") if j == 0 else ("H1", "H2")
            ax.plot(t, d["H13"][:, j], color=C1, label="H13")
            ax.plot(t, d["H14"][:, j], color=C2, ls="--", label="H14")
            ax.plot(t, 0.5 * d[src13][:, j], color=C1, lw=0.7, alpha=0.45,
                    label=f"{src13} (x0.5, source of H13)")  # fmt: skip
            ax.set_ylabel("Amp.")
            ax.set_xlim(t[0], t[-1])
            ax.set_ylim(-0.75, 0.85)
            _panel(
                ax, lab,
                f"I3 = {d['i3'][j]:.0f}: H13 follows {src13}, H14 follows {src14}; "
                f"H13 leads H14 by {d['lead_h13_h14'][j]:+.2f} rad",
            )  # fmt: skip
            ax.legend(loc="upper right", ncol=3)
        axes[-1].set_xlabel(TIME)
    return fig


# -- Figs. 18e-f --------------------------------------------------------------------------
def _loop(ax: Axes, r: dict, name: str, src: str, level: float = 0.5) -> None:
    ax.plot(r["v_up"], r["o_up"], color=C1, label="input increasing")
    ax.plot(r["v_down"], r["o_down"], color=C2, ls="--", label="input decreasing")
    on, off = float(r["switch_on"]), float(r["switch_off"])
    ax.axvline(on, color=C1, lw=0.7, ls=":")
    ax.axvline(off, color=C2, lw=0.7, ls=":")
    ax.plot([on], [level], "^", color=C1, ms=7, label=f"switch on at {on:.3f}")
    ax.plot([off], [level], "v", color=C2, ms=7, label=f"switch off at {off:.3f}")
    arrow = {"arrowstyle": "-|>", "color": GREY, "lw": 1.0}
    ax.annotate("", (0.2, 0.06), (0.08, 0.06), arrowprops={**arrow, "color": C1})
    ax.annotate("", (0.8, 0.94), (0.92, 0.94), arrowprops={**arrow, "color": C2})
    ax.set_xlabel(f"Input V ({src})")
    ax.set_ylabel(f"Output o_{name}")
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.05, 1.08)
    ax.legend(loc="center right", bbox_to_anchor=(1.0, 0.55))


def fig18(d: dict | None = None) -> Figure:
    """Figs. 18e-f: hysteresis of NP1 (UD) and NP2 (IR_RP), quasi-static up/down sweeps."""
    d = d or D.np_hysteresis()
    with _style():
        fig = _figure(10.0, 4.0)
        fig.suptitle("Fig. 18  Hysteresis of the recurrent preprocessing units (Eqs. 3-4)",
                     fontweight="bold")  # fmt: skip
        ax1, ax2 = fig.subplots(1, 2)
        _loop(ax1, d["NP1"], "NP1", "raw UD")
        _panel(ax1, "e", "NP1: w = 7.2, theta = -6, C = 6")
        _loop(ax2, d["NP2"], "NP2", "raw IR_RP")
        _panel(ax2, "f", "NP2: w = 8.6, theta = -6, C = 6")
    return fig


# -- Fig. 20c -----------------------------------------------------------------------------
def fig20(d: dict | None = None) -> Figure:
    """Fig. 20c: o2_NP4 against I2_NP4, one panel per fixed I1_NP4 (hysteresis domains)."""
    d = d or D.np4_hysteresis()
    n = len(d["i1"])
    with _style():
        fig = _figure(2.55 * n, 3.5)
        fig.suptitle("Fig. 20c  NP4 (minimal recurrent controller): hysteresis domains of "
                     "I2_NP4 for o2_NP4 with I1_NP4 fixed", fontweight="bold")  # fmt: skip
        axes = fig.subplots(1, n, sharey=True)
        for j, ax in enumerate(axes):
            on, off = d["switch_on"][j], d["switch_off"][j]
            if np.isfinite(on) and np.isfinite(off):
                ax.axvspan(off, on, color="#f3e5ab", alpha=0.6, lw=0, label="hysteresis domain")
            ax.plot(d["i2"], d["o1_up"][:, j], color="#27ae60", lw=1.3, ls=":", label="o1_NP4 (up)")
            ax.plot(d["i2"], d["o2_up"][:, j], color=C1, label="o2_NP4, I2 increasing")
            ax.plot(d["i2"], d["o2_down"][:, j], color=C2, ls="--", label="o2_NP4, I2 decreasing")
            ax.plot([on], [0.0], "^", color=C1, ms=6)
            ax.plot([off], [0.0], "v", color=C2, ms=6)
            ax.text(0.5, 0.04, f"on {on:+.3f}\noff {off:+.3f}", transform=ax.transAxes,
                    ha="center", va="bottom", fontsize=7.5,
                    bbox={"fc": "white", "ec": "0.8", "lw": 0.5})  # fmt: skip
            ax.set_title(f"I1_NP4 = {d['i1'][j]:+.1f}", loc="center")
            ax.set_xlim(-1.05, 1.05)
            ax.set_ylim(-1.15, 1.15)
            ax.set_xticks([-1, -0.5, 0, 0.5, 1])
            ax.set_xlabel("I2_NP4")
        axes[0].set_ylabel("Output (o2_NP4, o1_NP4)")
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncol=len(labels))
    return fig


# -- all ----------------------------------------------------------------------------------
FIGURES: dict[str, Callable[[], Figure]] = {
    "fig07_frequency.png": fig07,
    "fig08_cpg.png": fig08,
    "fig09_vrn.png": fig09,
    "fig10_psn.png": fig10,
    "fig18ef_hysteresis.png": fig18,
    "fig20c_np4_hysteresis.png": fig20,
}


def save(fig: Figure, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with _style():
        fig.savefig(path)
    return path


def draw_all(out_dir: str | Path) -> list[Path]:
    """Compute and write every module figure as a PNG in ``out_dir``; return the paths."""
    out = Path(out_dir)
    return [save(make(), out / name) for name, make in FIGURES.items()]
