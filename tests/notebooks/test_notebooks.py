"""The behaviour notebook (Figs. 12-16, 21-25), the drawing helpers of amos_gym.figures and the
pattern-sequence measurements of amos_gym.experiments.behaviour."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from amos_gym.contract import CONTROL_DT, IR_NAMES, motor_names
from amos_gym.experiments import behaviour as EB
from amos_gym.figures import behaviour as B
from amos_gym.figures import data as D
from amos_gym.figures import plotting as P
from amos_gym.rollout import Trace
from amos_gym.rollout.trace import STEP_INFO

from tests import REPO
NOTEBOOK = REPO / "notebooks" / "02_behaviours.ipynb"


def _synthetic(n: int = 200) -> Trace:
    """A WD06 trace that walks forward at 5 cm/s while turning at 10 deg/s, with TC leading CTr
    by 45 degrees at 0.8 Hz, the tripods alternating every 10 steps, in two labelled halves."""
    legs = ("R1", "R2", "R3", "L1", "L2", "L3")
    motors = tuple(motor_names(6))
    dt = CONTROL_DT
    t = (np.arange(n) + 1) * dt
    yaw = np.radians(30.0 + 10.0 * t)
    ph = 2 * math.pi * 0.8 * t
    q = np.zeros((n, len(motors)))
    q[:, 0::3] = np.sin(ph)[:, None]
    q[:, 1::3] = np.sin(ph - math.pi / 4)[:, None]
    info = {k: np.zeros(n) for k in STEP_INFO}
    info["forward_velocity"][:] = 0.05
    info["yaw_rate"][:] = math.radians(10.0)
    xy = np.cumsum(0.05 * dt * np.stack([np.cos(yaw), np.sin(yaw)], 1), axis=0)
    group = np.array([1, 0, 1, 0, 1, 0])
    contacts = np.array([(group == (k // 10) % 2) for k in range(n)], dtype=float)
    ir = np.zeros((n, len(IR_NAMES)))
    ir[n // 2 :] = 0.9
    return Trace(
        robot="wd06",
        dt=dt,
        mass=4.2,
        gravity=9.81,
        action_names=motors,
        leg_names=legs,
        start_position=np.zeros(3),
        start_yaw=math.radians(30.0),
        position=np.column_stack([xy, np.full(n, 0.1)]),
        yaw=(yaw + math.pi) % (2 * math.pi) - math.pi,
        reward=np.zeros(n),
        info=info,
        foot_contacts=contacts,
        actions=q.copy(),
        observations={"joint_angles": q, "ir": ir, "ud": np.zeros((n, 1))},
        signals={"NP2": ((np.arange(n) >= n // 4) & (np.arange(n) < n // 2)).astype(float)},
        labels=["forward"] * (n // 2) + ["turn_left"] * (n - n // 2),
    )


def test_segment_table_measures_each_pattern():
    tr = _synthetic()
    rows = EB.segment_table(tr, settle=10)
    assert [r["label"] for r in rows] == ["F", "TL"]
    assert [(r["start"], r["stop"]) for r in rows] == [(0, 100), (100, 200)]
    assert rows[0]["vx"] == pytest.approx(5.0) and rows[0]["yaw_rate"] == pytest.approx(10.0)
    assert rows[0]["tc_leads_ctr"] == pytest.approx(45.0, abs=3.0)
    assert rows[0]["min_feet_down"] == 3 and rows[0]["alternation"] > 0.9
    text = EB.format_table(rows, ["label", "vx", "min_feet_down"])
    assert text.splitlines()[0].split() == ["label", "vx", "min_feet_down"]
    assert "+5.00" in text


def test_signal_helpers():
    t = np.arange(250) * CONTROL_DT
    assert D.dominant_frequency(np.sin(2 * np.pi * 0.8 * t)) == pytest.approx(0.8, abs=0.02)
    assert D.dominant_frequency(np.zeros(50)) == 0.0
    sm = B.smooth(np.r_[np.zeros(50), np.ones(50)], 25)
    assert sm[0] == 0.0 and sm[-1] == 1.0 and sm[50] == pytest.approx(13 / 25)


def test_series_and_figures():
    from matplotlib.figure import Figure

    tr = _synthetic()
    y, label = B.series(tr, "angle:CL1")
    assert y.shape == (200,) and label == "CL1 angle"
    assert B.series(tr, "TL1")[1] == "TL1"
    assert B.series(tr, "IR_RP")[0][-1] == pytest.approx(0.9)
    assert B.series(tr, "contact:L2")[0].shape == (200,)
    assert B.series(tr, "NP2")[1].startswith("o_NP2")
    assert np.allclose(B.series(tr, "vx_1s")[0], 5.0)
    assert np.allclose(B.series(tr, "yaw_rate")[0], 10.0)
    with pytest.raises(KeyError, match="unknown signal"):
        B.series(tr, "nope")
    fig = B.plot_panels(tr, [("a", ["IR_FL", "NP2"]), ("b", ["vx"])], marks=[(50, "x")])
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    fig = B.plot_leg_and_gait(tr, "L1")
    assert len(fig.axes) == 4
    png = B.to_png(fig, dpi=40)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5_000
    assert len(P.plot_path(tr, footprints=[(0.1, 0.1, 0.3, 0.05, 0.05)]).axes) == 1
    plane = {"I4": np.linspace(-1, 1, 3), "I5": np.linspace(-1, 1, 3)}
    plane |= {"vx": np.eye(3), "yaw_rate": -np.eye(3)}
    assert len(B.plot_input_plane(plane).axes) == 4  # two maps and their colour bars


def test_pattern_run_follows_its_schedule():
    tr = EB.pattern_run("wd06", [("forward", 80), ("turn_left", 80)])
    assert tr.steps == 160 and tr.labels[0] == "forward" and tr.labels[-1] == "turn_left"
    fwd, tl = EB.segment_table(tr)
    assert fwd["vx"] > 2.0 and tl["yaw_rate"] > 5.0
    with pytest.raises(ValueError, match="at least one step"):
        EB.pattern_run("wd06", [("forward", 0)])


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
