"""Preprocessing NP1..NP4 (Sect. 6, Figs. 18-20, Table 2)."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.contract import SENSOR_NAMES
from amos_gym.neural import (
    Network,
    ParameterSet,
    SensorDrivenController,
)
from amos_gym.neural.analysis import hysteresis_sweep
from amos_gym.neural.np3_train import XNOR_T, shipped_record, train_np3
from amos_gym.neural.preprocessing import add_np1, add_np2, add_np4
from amos_gym.neural.runner import NetworkRunner


# -- NP1, NP2 (Sect. 6.1, Fig. 18) --------------------------------------------------------
def test_np2_hysteresis():
    r = hysteresis_sweep(add_np2, "IR_RP", "NP2", steps=10_000)
    assert float(r["switch_on"]) == pytest.approx(0.49, abs=0.02)
    assert float(r["switch_off"]) == pytest.approx(0.06, abs=0.015)


def test_np1_hysteresis():
    r = hysteresis_sweep(add_np1, "UD", "NP1", steps=10_000)
    assert float(r["switch_off"]) == pytest.approx(0.26, abs=0.02)
    assert float(r["switch_on"]) > float(r["switch_off"]) + 0.2


# -- NP3 (Sect. 6.2, Table 2) -------------------------------------------------------------
def test_np3_truth_table_in_the_network():
    c = SensorDrivenController(6, batch=4)
    s = np.zeros((4, len(SENSOR_NAMES)))
    li, ri = SENSOR_NAMES.index("IR_L2"), SENSOR_NAMES.index("IR_R2")
    s[:, li] = [1, 1, 0, 0]
    s[:, ri] = [1, 0, 1, 0]
    for _ in range(60):
        c.step(s)
    o = c.signal("NP3")
    assert np.all(np.where(XNOR_T > 0.5, o >= 0.9, o <= 0.1)), o
    assert np.allclose(c.signal("I3"), c.signal("NP3.R2"))  # R2 -> I3 routing
    assert np.allclose(c.signal("I2"), o, atol=0.05)


def test_np3_retraining_reproduces_shipped_weights():
    rec = shipped_record()
    again = train_np3(seed=rec["seed"], lr=rec["learning_rate"], epochs=rec["epochs_requested"])
    assert again["epochs"] == rec["epochs"]
    for k, v in rec["weights"].items():
        assert again["weights"][k] == pytest.approx(v, abs=1e-12)
    assert rec["learning_rate"] == 0.7 and rec["epochs_requested"] == 2000


# -- NP4 (Sect. 6.2, Fig. 20) -------------------------------------------------------------
def _np4_run(left: np.ndarray, right: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ps = ParameterSet()
    net = Network()
    for s in ("IR_FL", "IR_L1", "IR_FR", "IR_R1"):
        net.add_neuron(s, "input")
    add_np4(net)
    c = net.compile(ps.names, ["NP4.o1", "NP4.o2"])
    r = NetworkRunner(c, ps.values)
    o1, o2 = [], []
    for a, b in zip(left, right, strict=True):
        o = r.step(np.array([[a, a, b, b]]))  # both sensors of a side read the same
        o1.append(o[0, c.index["NP4.o1"]])
        o2.append(o[0, c.index["NP4.o2"]])
    return np.array(o1), np.array(o2)


def test_np4_one_side_and_both_sides():
    n = 60
    o1, o2 = _np4_run(np.ones(n), np.zeros(n))
    assert o1[-1] > 0.5 and o2[-1] < -0.5
    o1, o2 = _np4_run(np.zeros(n), np.ones(n))
    assert o2[-1] > 0.5 and o1[-1] < -0.5
    o1, o2 = _np4_run(np.ones(n), np.ones(n))
    assert o1[-1] > 0.5 and o2[-1] > 0.5
    o1, o2 = _np4_run(np.zeros(n), np.zeros(n))
    assert o1[-1] < -0.9 and o2[-1] < -0.9


def test_np4_hysteresis_fig20b():
    """o1 active; I2_NP4 rises: o2 stays negative until the left side goes inactive.

    With o1 = +1 the inhibited o2 keeps a negative fixed point up to I2_NP4 = 0.99, i.e. a
    right-side mean reading of 0.995; the right side here rises to 0.9 (I2_NP4 = 0.8).
    """
    left = np.r_[np.ones(150), np.zeros(100)]
    right = np.r_[np.zeros(50), np.linspace(0, 0.9, 50), np.full(150, 0.9)]
    o1, o2 = _np4_run(left, right)
    assert np.all(o1[10:150] > 0.5)
    assert np.all(o2[:150] < 0.0)
    assert o2[-1] > 0.5 and o1[-1] < -0.5
