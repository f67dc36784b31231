"""The VRN (Sect. 3.2): multiplication, sign flips, graded TC amplitude."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from amos_gym.neural import (
    LocomotionController,
    Network,
    ParameterSet,
)
from amos_gym.neural.analysis import phase_lead
from amos_gym.neural.runner import NetworkRunner
from amos_gym.neural.vrn import add_vrn
from tests.neural.helpers import run


# -- VRN (Sect. 3.2) ----------------------------------------------------------------------
def _vrn_out(x_in: float, y_in: float) -> float:
    ps = ParameterSet()
    net = Network()
    net.add_neuron("X", "input")
    net.add_neuron("Y", "input")
    add_vrn(net, "L", x_src="X", y_src="Y")
    c = net.compile(ps.names, ["VRN_L.out"])
    r = NetworkRunner(c, ps.values)
    for _ in range(10):
        o = r.step(np.array([[x_in, y_in]]))
    return float(o[0, c.index["VRN_L.out"]])


def test_vrn_multiplies():
    for v in (-1.0, -0.4, 0.5, 1.0):
        assert _vrn_out(0.0, v) == pytest.approx(0.0, abs=1e-12)
        assert _vrn_out(v, 0.0) == pytest.approx(0.0, abs=1e-12)
    assert _vrn_out(0.5, 1.0) == pytest.approx(-_vrn_out(0.5, -1.0), abs=1e-12)
    assert _vrn_out(0.5, 1.0) > 0 > _vrn_out(-0.5, 1.0)
    ys = [0.1, 0.3, 0.6, 1.0]
    outs = [_vrn_out(0.5, y) for y in ys]
    assert all(a < b for a, b in itertools.pairwise(outs))  # graded in |y|


def test_vrn_sign_flip_is_antiphase():
    """Fig. 9b: y = +1 and y = -1 give signals 180 degrees apart at the TC joints."""
    fwd, _ = run(LocomotionController(6, pattern="forward"), 320)
    bwd, _ = run(LocomotionController(6, pattern="backward"), 320)
    tr1 = 0  # TR1
    assert abs(phase_lead(fwd[:, tr1], bwd[:, tr1])) == pytest.approx(np.pi, abs=0.3)


def test_tc_amplitude_is_graded_for_curve_walking():
    """Figs. 11, 15: TC peak-to-peak at |y| = 0.3 is at most half of that at |y| = 1."""

    def ptp(i4: float) -> float:
        m, _ = run(LocomotionController(6), 320, inputs=np.array([0, 1, 1, i4, i4]))
        return float(np.ptp(m[:, 9]))  # TL1

    full, low, mid = ptp(-1.0), ptp(-0.3), ptp(-0.8)
    assert low <= 0.5 * full
    assert low < mid <= full + 1e-9
