"""The behaviour notebook (Figs. 12-16, 21-25) and the helpers of amos_gym.figures.behaviour."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from amos_gym.experiments.record import Trace
from amos_gym.figures import behaviour as B

REPO = Path(__file__).resolve().parents[1]
NOTEBOOK = REPO / "notebooks" / "02_behaviours.ipynb"


def _synthetic(n: int = 200, legs: int = 6) -> Trace:
    """A trace that walks forward along a 30-degree heading at 5 cm/s while turning at
    10 deg/s, with TC leading CTr by 45 degrees at 0.8 Hz, in two labelled halves."""
    names = ["R1", "R2", "R3", "L1", "L2", "L3"][:legs]
    motors = tuple(f"{j}{leg}" for leg in names for j in "TCF")
    dt = 0.04
    tr = Trace(motors, tuple(names), ("FR", "FL", "R1", "L1", "R2", "L2", "RP"), dt)
    x = y = 0.0
    for k in range(n):
        yaw = math.radians(30.0 + 10.0 * k * dt)
        x += 0.05 * dt * math.cos(yaw)
        y += 0.05 * dt * math.sin(yaw)
        ph = 2 * math.pi * 0.8 * k * dt
        q = np.zeros(len(motors))
        q[0::3] = math.sin(ph)
        q[1::3] = math.sin(ph - math.pi / 4)
        tr.joint_angles.append(q)
        tr.actions.append(q.copy())
        tr.contacts.append((np.arange(legs) % 2 == (k // 10) % 2).astype(float))
        tr.ir.append(np.full(7, 0.9 if k >= n // 2 else 0.0))
        tr.ud.append(0.0)
        tr.xy_yaw.append((x, y, (yaw + math.pi) % (2 * math.pi) - math.pi))
        tr.labels.append("forward" if k < n // 2 else "turn_left")
        tr.signals.setdefault("NP2", []).append(1.0 if n // 4 <= k < n // 2 else 0.0)
    return tr


def test_velocities_segments_and_table():
    tr = _synthetic()
    v = B.velocities(tr)
    assert np.allclose(v["vx"][1:], 5.0, atol=1e-2)
    assert np.allclose(v["vy"][1:], 0.0, atol=0.05)  # mid-step heading
    assert np.allclose(v["yaw_rate"][1:], 10.0, atol=1e-6)  # across the +-180 deg wrap too
    assert B.segments(tr) == [("forward", 0, 100), ("turn_left", 100, 200)]
    rows = B.segment_table(tr, settle=10)
    assert [r["label"] for r in rows] == ["F", "TL"]
    assert rows[0]["vx"] == pytest.approx(5.0, abs=0.02)
    assert rows[0]["tc_leads_ctr"] == pytest.approx(45.0, abs=3.0)
    assert rows[0]["min_feet_down"] == 3 and rows[0]["alternation"] > 0.9
    text = B.format_table(rows, ["label", "vx", "min_feet_down"])
    assert text.splitlines()[0].split() == ["label", "vx", "min_feet_down"]
    assert "+5.00" in text


def test_signal_helpers():
    assert B.intervals(np.array([0, 1, 1, 0, 1]), 0.5) == [(1, 3), (4, 5)]
    assert B.intervals(np.array([1.0, 0.2, 0.1]), 0.5, above=False) == [(1, 3)]
    t = np.arange(250) * 0.04
    assert B.dominant_frequency(np.sin(2 * np.pi * 0.8 * t), 0.04) == pytest.approx(0.8, abs=0.02)
    assert B.dominant_frequency(np.zeros(50), 0.04) == 0.0
    sm = B.smooth(np.r_[np.zeros(50), np.ones(50)], 25)
    assert sm[0] == 0.0 and sm[-1] == 1.0 and sm[50] == pytest.approx(13 / 25)
    lead = B.phase_lead(np.sin(2 * np.pi * 0.8 * t), np.sin(2 * np.pi * 0.8 * t - 2.0))
    assert lead == pytest.approx(math.degrees(2.0), abs=3.0)
    assert math.isnan(B.phase_lead(np.zeros(50), np.ones(50)))


def test_series_and_figures():
    from matplotlib.figure import Figure

    tr = _synthetic()
    y, label = B.series(tr, "angle:CL1")
    assert y.shape == (200,) and label == "CL1 angle"
    assert B.series(tr, "TL1")[1] == "TL1"
    assert B.series(tr, "IR_RP")[0][-1] == pytest.approx(0.9)
    assert B.series(tr, "contact:L2")[0].shape == (200,)
    assert B.series(tr, "NP2")[1].startswith("o_NP2")
    assert np.allclose(B.series(tr, "vx_1s")[0][30:-30], 5.0, atol=0.05)
    with pytest.raises(KeyError, match="unknown signal"):
        B.series(tr, "nope")
    fig = B.plot_panels(tr, [("a", ["IR_FL", "NP2"]), ("b", ["vx"])], marks=[(50, "x")])
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    fig = B.plot_leg_and_gait(tr, "L1")
    assert len(fig.axes) == 4
    png = B.to_png(fig, dpi=40)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5_000


def test_pattern_trace_and_scene_wrapper():
    tr = B.pattern_trace("wd06", [("forward", 80), ("turn_left", 80)])
    assert len(tr.actions) == 160 and tr.labels[0] == "forward" and tr.labels[-1] == "turn_left"
    fwd, tl = B.segment_table(tr)
    assert fwd["vx"] > 2.0 and tl["yaw_rate"] > 5.0
    with pytest.raises(ValueError, match="at least one step"):
        B.pattern_trace("wd06", [("forward", 0)])
    # the side scene puts a wall beside the left middle leg: IR_L2 reads it at once
    tr = B.scene_trace("side", place_step=5, steps=12)
    ir_l2 = B.series(tr, "IR_L2")[0]
    assert ir_l2[:5].max() < 0.05 and ir_l2[6:].max() > 0.5
    assert set(B.summary(tr, "side")) >= {"fdir_on", "fdir_vy"}
    with pytest.raises(ValueError, match="unknown scene"):
        B.scene_trace("nowhere")
    with pytest.raises(ValueError, match="unknown kind"):
        B.summary(tr, "nowhere")


def test_behaviour_notebook_is_clean_and_runs(run_notebook):
    code, text = run_notebook(NOTEBOOK)
    for needle in (
        "o_NP1 > 0.5 on steps",
        "o_NP2 > 0.5 on steps",
        "FDiR",
        "backward",
        "notebook run time",
    ):
        assert needle in text, needle
    images = [o for c in code for o in c.outputs if "image/png" in o.get("data", {})]
    assert len(images) == 10  # Figs. 12-16 and 21-25
