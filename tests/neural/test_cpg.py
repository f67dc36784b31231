"""The CPG (Sect. 3.1): period, phase and the escape modulation."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.neural import LocomotionController
from amos_gym.neural.analysis import period, phase_lead
from tests.neural.helpers import run


# -- CPG (Sect. 3.1) ----------------------------------------------------------------------
def test_cpg_period_and_phase():
    _, s = run(LocomotionController(6), 640, ("H1", "H2"))
    assert 31.0 <= period(s["H1"]) <= 33.0
    assert 31.0 <= period(s["H2"]) <= 33.0
    assert phase_lead(s["H2"], s["H1"]) == pytest.approx(np.pi / 2, abs=0.3)
    assert 0.85 < s["H1"].max() < 1.0  # amplitude about +-0.93


def test_escape_modulation_raises_frequency():
    base = period(run(LocomotionController(6), 640, ("H1",))[1]["H1"])
    fast = period(run(LocomotionController(6), 640, ("H1",), modulation=1.0)[1]["H1"])
    assert base / fast >= 2.5
    half = period(run(LocomotionController(6), 640, ("H1",), modulation=0.5)[1]["H1"])
    assert fast < half < base  # graded (Fig. 7)
