"""The PSN (Sect. 3.3): the phase switch."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.neural import LocomotionController
from amos_gym.neural.analysis import phase_lead
from tests.neural.helpers import run


# -- PSN (Sect. 3.3) ----------------------------------------------------------------------
def test_psn_switches_phase():
    leads = {}
    for i3 in (0.0, 1.0):
        _, s = run(LocomotionController(6), 640, ("H13", "H14"), inputs=np.array([0, 0, i3, 0, 0]))
        leads[i3] = phase_lead(s["H13"], s["H14"])
        assert 0.3 < np.ptp(s["H13"]) and 0.3 < np.ptp(s["H14"])
    assert abs(leads[0.0]) == pytest.approx(np.pi / 2, abs=0.3)
    assert abs(leads[1.0]) == pytest.approx(np.pi / 2, abs=0.3)
    assert np.sign(leads[0.0]) == -np.sign(leads[1.0])
