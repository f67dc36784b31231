"""The paper's module-level claims, reproduced from the implementation (Sects. 3 and 6)."""

from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np
import pytest

from amos_gym.contract import SENSOR_NAMES, leg_layout
from amos_gym.neural import (
    ACTIONS,
    LocomotionController,
    Network,
    ParameterSet,
    Ref,
    SensorDrivenController,
    build_network,
)
from amos_gym.neural.analysis import hysteresis_sweep, period, phase_lead
from amos_gym.neural.np3_train import XNOR_T, shipped_record, train_np3
from amos_gym.neural.preprocessing import add_np1, add_np2, add_np4
from amos_gym.neural.runner import NetworkRunner
from amos_gym.neural.vrn import add_vrn


def run(ctrl: LocomotionController, steps: int, signals=(), skip: int = 100, **kw):
    """Step ``ctrl``; return the motor outputs and named signals after ``skip`` steps."""
    motors, sig = [], {k: [] for k in signals}
    for t in range(steps + skip):
        m = ctrl.step(**kw)
        if t >= skip:
            motors.append(m[0].copy())
            for k in signals:
                sig[k].append(ctrl.signal(k)[0])
    return np.array(motors), {k: np.array(v) for k, v in sig.items()}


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


# -- Motor layer (Sects. 3, 3.4; notes 7 and 8) -------------------------------------------
MOVING = [a for a in ACTIONS if a != "reflex"]


@pytest.mark.parametrize("legs", [4, 6, 8])
def test_ctr_groups_alternate(legs):
    layout = leg_layout(legs)
    for pattern in MOVING:
        c = LocomotionController(legs, pattern=pattern)
        m, _ = run(c, 200)
        ctr = {leg.name: m[:, 3 * k + 1] for k, leg in enumerate(layout)}
        ref = ctr["R1"]
        assert np.ptp(ref) > 0.5, pattern
        for leg in layout:
            r = np.corrcoef(ref, ctr[leg.name])[0, 1]
            assert r == pytest.approx(leg.group, abs=0.05), (pattern, leg.name)


def test_tripod_and_tetrapod_groups():
    assert {leg.name for leg in leg_layout(6) if leg.group == 1} == {"R1", "L2", "R3"}
    assert {leg.name for leg in leg_layout(8) if leg.group == -1} == {"R4", "R2", "L3", "L1"}
    assert {leg.name for leg in leg_layout(4) if leg.group == 1} == {"R1", "L2"}


@pytest.mark.parametrize("legs", [4, 6, 8])
def test_fti_left_right_inverse_in_lateral_and_diagonal_walking(legs):
    """Note 8: the right FTi phase is inverse to the left in lateral and diagonal walking."""
    layout = leg_layout(legs)
    for pattern in ("fdir", "bdir", "lar", "fdil", "bdil", "lal"):
        m, _ = run(LocomotionController(legs, pattern=pattern), 200)
        fti = {leg.name: m[:, 3 * k + 2] for k, leg in enumerate(layout)}
        ref = fti["L1"]
        assert np.ptp(ref) > 0.5
        for leg in layout:
            sign = leg.group * leg.mirror * -1  # L1 has group -1, mirror +1
            r = np.corrcoef(ref, fti[leg.name])[0, 1]
            assert r == pytest.approx(sign, abs=0.05), (pattern, leg.name)
    # forward walking: the FTi joints are held flexed (I2 = 1)
    m, _ = run(LocomotionController(legs, pattern="forward"), 100)
    assert np.all(m[:, 2::3] < -0.95)


def test_lateral_direction_reverses_with_i3():
    """LaR vs LaL: the FTi-CTr phase relation of a leg reverses (Figs. 12-13)."""
    leads = []
    for pattern in ("lar", "lal"):
        m, _ = run(LocomotionController(6, pattern=pattern), 640)
        leads.append(phase_lead(m[:, 11], m[:, 10]))  # FL1 against CL1
    assert abs(leads[0]) == pytest.approx(np.pi / 2, abs=0.4)
    assert np.sign(leads[0]) == -np.sign(leads[1])


@pytest.mark.parametrize("legs", [4, 6, 8])
def test_reflex_posture_note7(legs):
    c = LocomotionController(legs, pattern="fdil")
    run(c, 100)
    m, _ = run(c, 50, skip=10, pattern="reflex")
    for k, leg in enumerate(leg_layout(legs)):
        tc, ctr, fti = m[:, 3 * k], m[:, 3 * k + 1], m[:, 3 * k + 2]
        assert np.all(tc > 0.99) if leg.front else np.all(tc < -0.99), leg.name
        assert np.all(ctr > 0.99) and np.all(fti > 0.99), leg.name


def test_marching_has_no_tc_or_fti_swing():
    m, _ = run(LocomotionController(6, pattern="marching"), 200)
    assert np.ptp(m[:, 0::3], axis=0).max() < 1e-9
    assert np.ptp(m[:, 2::3], axis=0).max() < 1e-3
    assert np.ptp(m[:, 1::3], axis=0).min() > 0.5


def test_internal_network_is_the_same_for_every_leg_count():
    nets = {n: LocomotionController(n).network for n in (4, 6, 8)}
    core = {
        n: {k: v for k, v in net.synapses.items() if v.module in ("cpg", "psn", "vrn")}
        for n, net in nets.items()
    }
    assert core[4] == core[6] == core[8]
    assert len(LocomotionController(8).motor_names) == 24
    assert LocomotionController(6).motor_names[:4] == ("TR1", "CR1", "FR1", "TR2")
    assert LocomotionController(6).motor_names[9:12] == ("TL1", "CL1", "FL1")


# -- batching, reproducibility, parameters ------------------------------------------------
def test_batch_agrees_with_single_runs():
    patterns = ["forward", "lal", "turn_left", "bdir", "reflex"]
    ps = ParameterSet()
    rng = np.random.default_rng(3)
    lo, hi = ps.bounds(["cpg", "motor"])
    x = ps.to_vector(["cpg", "motor"]) + rng.normal(0, 0.05, (5, len(lo)))
    rows = ps.stack(np.clip(x, lo, hi), ["cpg", "motor"])
    for params in (None, rows):
        batch = LocomotionController(6, params=params, batch=5, pattern=patterns)
        singles = [
            LocomotionController(6, params=None if params is None else rows[i], pattern=p)
            for i, p in enumerate(patterns)
        ]
        for t in range(150):
            mod = 0.5 if t > 75 else 0.0
            b = batch.step(modulation=mod)
            for i, s in enumerate(singles):
                np.testing.assert_allclose(b[i], s.step(modulation=mod)[0], atol=1e-12, rtol=0)


def test_sensor_driven_batch_agrees_with_single_runs():
    rng = np.random.default_rng(7)
    seq = rng.uniform(0, 1, (120, 4, len(SENSOR_NAMES)))
    batch = SensorDrivenController(6, batch=4)
    singles = [SensorDrivenController(6) for _ in range(4)]
    for t in range(120):
        b = batch.step(seq[t])
        for i, s in enumerate(singles):
            np.testing.assert_allclose(b[i], s.step(seq[t, i])[0], atol=1e-12, rtol=0)


def test_reset_seed_is_reproducible():
    a, b = LocomotionController(6, batch=3), LocomotionController(6, batch=3)

    def roll(c: LocomotionController) -> np.ndarray:
        return np.stack([c.step().copy() for _ in range(20)])

    a.reset(seed=11)
    b.reset(seed=11)
    np.testing.assert_array_equal(roll(a), roll(b))
    b.reset(seed=12)
    a.reset(seed=11)
    assert not np.allclose(roll(a), roll(b))
    a.reset()
    first = roll(a)
    a.reset()
    np.testing.assert_array_equal(first, roll(a))


def test_parameter_vector_roundtrip_and_json(tmp_path):
    ps = ParameterSet()
    x = ps.to_vector(["cpg", "np4"])
    assert len(x) == len(ps.names_of(["cpg", "np4"]))
    q = ps.from_vector(x + 0.01, ["cpg", "np4"])
    assert q["cpg.w11"] == pytest.approx(1.51) and q["psn.w_out"] == ps["psn.w_out"]
    path = tmp_path / "p.json"
    q.to_json(path)
    np.testing.assert_array_equal(ParameterSet.from_json(path).values, q.values)
    lo, hi = ps.bounds()
    assert np.all(lo <= ps.values) and np.all(ps.values <= hi)
    assert ps["cpg.w12"] == 0.4 and ps["np4.w_self"] == 5.4 and ps["vrn.B"] == -2.48285


def test_parameters_change_behaviour():
    ps = ParameterSet()
    ps["cpg.w12"], ps["cpg.w21"] = 0.8, -0.8
    fast = period(run(LocomotionController(6, params=ps), 640, ("H1",))[1]["H1"])
    assert fast < 25


# -- bad input ----------------------------------------------------------------------------
def test_bad_input_errors():
    c = LocomotionController(6, batch=2)
    with pytest.raises(ValueError, match="valid patterns: forward"):
        c.step(pattern="sideways")
    with pytest.raises(ValueError, match="shape"):
        c.step(np.zeros(4))
    with pytest.raises(ValueError, match="NaN"):
        c.step(np.array([0, 1, 1, np.nan, -1]))
    with pytest.raises(ValueError, match="I4 out of range"):
        c.step(np.array([0, 1, 1, -2, -1]))
    with pytest.raises(ValueError, match="I1 out of range"):
        c.step(np.array([2, 1, 1, 0, 0]))
    with pytest.raises(ValueError, match="modulation"):
        c.step(modulation=1.5)
    with pytest.raises(ValueError, match="legs must be one of"):
        LocomotionController(5)
    with pytest.raises(ValueError, match="patterns for a batch"):
        c.set_pattern(["forward"])
    s = SensorDrivenController(6)
    with pytest.raises(ValueError, match="shape"):
        s.step(np.zeros(7))
    with pytest.raises(ValueError, match="IR_RP"):
        s.step(np.array([0, np.nan, 0, 0, 0, 0, 0, 0]))
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        s.step(np.full(8, 1.5))
    with pytest.raises(ValueError, match="missing"):
        s.step({"UD": 0.0})
    ps = ParameterSet()
    with pytest.raises(KeyError, match="unknown parameter"):
        ps["cpg.w99"] = 1.0
    with pytest.raises(ValueError, match="finite"):
        ps["cpg.w11"] = float("nan")
    with pytest.raises(ValueError, match="unknown parameter groups"):
        ps.to_vector(["cpgg"])
    with pytest.raises(ValueError, match="unknown parameter names"):
        ParameterSet.from_json('{"format": "amos-gym/params-v1", "values": {"x.y": 1}}')


def test_edited_network_runs_in_the_controller():
    """Structure evolution edits the graph that runs: removing the I2 -> FTi synapses of the
    left legs releases their FTi oscillation in forward walking."""
    net, _ = build_network(6)
    edited = net.copy()
    for leg in ("L1", "L2", "L3"):
        edited.remove_synapse("I2", f"F{leg}")
    m, _ = run(LocomotionController(6, pattern="forward", network=edited), 100)
    fti_left, fti_right = m[:, 11::3], m[:, 2:9:3]
    assert np.ptp(fti_left, axis=0).min() > 0.5
    assert np.all(fti_right < -0.95)
    assert ("I2", "FL1") in net.synapses  # the original is untouched


# -- exact, row-independent stepping ------------------------------------------------------
def _population(n: int, seed: int = 1, spread: float = 0.05) -> np.ndarray:
    """``n`` parameter rows scattered around the defaults, inside the bounds."""
    ps = ParameterSet()
    lo, hi = ps.bounds()
    rng = np.random.default_rng(seed)
    return ps.stack(
        np.clip(ps.to_vector() + rng.normal(0, spread, (n, len(ps))) * (hi - lo), lo, hi)
    )


def _roll(ctrl: SensorDrivenController, seq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Motor outputs and full states of ``ctrl`` fed with ``seq`` (T, batch, 8)."""
    m, o = [], []
    for x in seq:
        m.append(ctrl.step(x))
        o.append(ctrl.runner.o.copy())
    return np.array(m), np.array(o)


def test_row_is_bitwise_independent_of_its_batch():
    """Row 7 of a 64-row population equals the same individual alone (batch 1, per-individual
    rows or shared parameters) and inside a batch of 5, bit for bit, over 500 steps."""
    rows = _population(64)
    seq = np.random.default_rng(2).uniform(0, 1, (500, 64, len(SENSOR_NAMES)))
    m64, o64 = _roll(SensorDrivenController(6, params=rows, batch=64), seq)
    m1, o1 = _roll(SensorDrivenController(6, params=rows[7:8]), seq[:, 7:8])
    assert np.array_equal(m64[:, 7], m1[:, 0]) and np.array_equal(o64[:, 7], o1[:, 0])
    ps7 = ParameterSet().from_vector(rows[7])
    single = SensorDrivenController(6, params=ps7)
    assert single.runner.shared
    ms, os_ = _roll(single, seq[:, 7:8])
    assert np.array_equal(ms, m1) and np.array_equal(os_, o1)
    m5, _ = _roll(SensorDrivenController(6, params=rows[5:10], batch=5), seq[:, 5:10])
    assert np.array_equal(m5[:, 2], m1[:, 0])
    # a shared batch: every row is the single run
    mb, _ = _roll(SensorDrivenController(6, params=ps7, batch=3), np.repeat(seq[:, 7:8], 3, 1))
    assert all(np.array_equal(mb[:, i], ms[:, 0]) for i in range(3))


def _reference(c, p: np.ndarray, seq: np.ndarray) -> np.ndarray:
    """Eqs. 1-7 with a dense weight matrix, one individual: the states over ``seq`` (T, n_in)."""
    w, b, g = c.dense_weights(p), c.biases(p), c.gains(p)
    s = NetworkRunner(c, p).rest_state[0]
    out = []
    for u in seq:
        s[: c.n_inputs] = u
        a = w @ s + b
        for k in range(len(g)):
            a[c.mod_post[k]] += g[k] * s[c.mod_src[k]] * s[c.mod_pre[k]]
        a[: c.n_inputs] = u
        a[c.slices["tanh"]] = np.tanh(a[c.slices["tanh"]])
        a[c.slices["sigmoid"]] = 1.0 / (1.0 + np.exp(-a[c.slices["sigmoid"]]))
        s = a
        out.append(s.copy())
    return np.array(out)


def test_large_fan_in_edit_agrees_with_dense_equations_and_across_rows():
    """A structure edit that gives H1 a fan-in of 11 (and so H1 and H2, the modulated
    neurons, different fan-ins) runs the same arithmetic in every row."""
    net, _ = build_network(6, sensor_driven=True)
    extra = ("NP1", "NP3", "NP4.o1", "NP4.o2", "I2", "I3", "H5", "H13", "TR1")
    for k, pre in enumerate(extra):
        net.connect(pre, "H1", 0.01 * (k + 1))
    rows = _population(8, seed=4, spread=0.02)
    seq = np.random.default_rng(5).uniform(0, 1, (300, 8, len(SENSOR_NAMES)))
    batch = SensorDrivenController(6, params=rows, batch=8, network=net)
    assert max(np.bincount(batch.compiled.syn_post)) >= 9
    mb, ob = _roll(batch, seq)
    m1, o1 = _roll(SensorDrivenController(6, params=rows[3], network=net), seq[:, 3:4])
    assert np.array_equal(mb[:, 3], m1[:, 0]) and np.array_equal(ob[:, 3], o1[:, 0])
    ref = _reference(batch.compiled, rows[3], seq[:100, 3])
    np.testing.assert_allclose(ob[:100, 3], ref, rtol=0, atol=1e-9)


def test_default_network_agrees_with_dense_equations():
    c = SensorDrivenController(6)
    seq = np.random.default_rng(6).uniform(0, 1, (100, 1, len(SENSOR_NAMES)))
    _, o = _roll(c, seq)
    ref = _reference(c.compiled, c.params.values, seq[:, 0])
    np.testing.assert_allclose(o[:, 0], ref, rtol=0, atol=1e-9)


# -- a population of networks of one topology ---------------------------------------------
def _edited(k: int) -> Network:
    """The sensor-driven network with edited numbers (and, for k = 2, a re-inserted synapse:
    the same topology built in another order)."""
    net, _ = build_network(6, sensor_driven=True)
    e = net.copy()
    if k >= 1:
        e.connect("H13", "FL1", Ref("motor.fti_gain", 1.0 + 0.1 * k))  # replaces the weight
        e.neurons["NP2"] = replace(e.neurons["NP2"], bias=Ref("np2.theta", 1.0, 0.05 * k))
    if k == 2:
        w = e.synapses[("H1", "H2")].weight
        e.remove_synapse("H1", "H2")  # drops its modulation too
        e.connect("H1", "H2", w)
        e.modulate("H1", "H2", "NP2", Ref("cpg.mod_w21", 0.9))
        e.modulations.reverse()
    return e


def test_population_of_networks_equals_single_runs():
    nets = [_edited(k) for k in range(3)]
    rows = _population(3, seed=8, spread=0.02)
    seq = np.random.default_rng(9).uniform(0, 1, (300, 3, len(SENSOR_NAMES)))
    pop = SensorDrivenController(6, params=rows, batch=3, network=nets)
    mb, ob = _roll(pop, seq)
    for i, net in enumerate(nets):
        one = SensorDrivenController(6, params=rows[i], network=net)
        m1, o1 = _roll(one, seq[:, i : i + 1])
        assert np.array_equal(mb[:, i], m1[:, 0]), i
        cols = [one.compiled.index[k] for k in pop.compiled.names]  # states by neuron name
        assert np.array_equal(ob[:, i], o1[:, 0][:, cols]), i
    assert not np.array_equal(mb[:, 0], mb[:, 1])  # the edits matter
    # shared parameters, locomotion controller
    loc = [_edited_locomotion(k) for k in range(3)]
    b = LocomotionController(6, batch=3, network=loc, pattern="lal")
    singles = [LocomotionController(6, network=n, pattern="lal") for n in loc]
    for t in range(200):
        out = b.step(modulation=0.4 if t > 100 else 0.0)
        for i, s in enumerate(singles):
            assert np.array_equal(out[i], s.step(modulation=0.4 if t > 100 else 0.0)[0])


def _edited_locomotion(k: int) -> Network:
    net, _ = build_network(6)
    net.connect("H2", "H1", Ref("cpg.w12", 1.0, 0.05 * k))
    return net


def test_population_topology_mismatch_names_the_difference():
    base = _edited(0)
    other = base.copy()
    other.remove_synapse("I2", "FL1")
    with pytest.raises(
        ValueError, match=r"synapse 'I2' -> 'FL1' is in network 0 but not in network 1"
    ):
        SensorDrivenController(6, batch=2, network=[base, other])
    other = base.copy()
    other.set_transfer("NP4.I1", "tanh")
    with pytest.raises(ValueError, match=r"neuron 'NP4.I1' is 'linear' in network 0"):
        SensorDrivenController(6, batch=2, network=[base, other])
    other = base.copy()
    other.modulations.pop()
    with pytest.raises(ValueError, match="modulation of 'H1' -> 'H2' by 'NP2'"):
        SensorDrivenController(6, batch=2, network=[base, other])
    with pytest.raises(ValueError, match="3 networks for a batch of 2"):
        SensorDrivenController(6, batch=2, network=[base] * 3)


# -- neurons that a structure edit may remove ---------------------------------------------
def test_missing_neurons_give_clear_errors_only_where_needed():
    net, _ = build_network(6, sensor_driven=True)
    cut = net.copy()
    cut.remove_neuron("NP3")
    c = SensorDrivenController(6, network=cut)
    c.step(np.full(len(SENSOR_NAMES), 0.2))
    pre = c.preprocessing()
    assert "NP3" not in pre and "NP4.o1" in pre and "I1" in pre
    with pytest.raises(ValueError, match=r"network has no neuron 'NP3'"):
        c.signal("NP3")
    nocpg = net.copy()
    nocpg.remove_neuron("H1")
    c = SensorDrivenController(6, network=nocpg)
    c.reset()  # the rest state needs no CPG
    c.step(np.zeros(len(SENSOR_NAMES)))
    with pytest.raises(ValueError, match=r"no neuron 'H1' \(required for reset\(seed"):
        c.reset(seed=1)
    nomotor = net.copy()
    nomotor.remove_neuron("TR1")
    with pytest.raises(ValueError, match=r"no neuron 'TR1' \(required for the motor outputs\)"):
        SensorDrivenController(6, network=nomotor)
    # an input unit that an edit removed is skipped; an extra one cannot be driven
    loc, _ = build_network(6)
    loc.remove_neuron("I3")
    m = LocomotionController(6, network=loc, pattern="lal")
    assert m.inputs.shape == (1, 5) and np.all(np.isfinite(m.step()))
    loc.add_neuron("X", "input")
    with pytest.raises(ValueError, match=r"cannot drive the network's input units \['X'\]"):
        LocomotionController(6, network=loc)


# -- clamping outputs, seeded resets ------------------------------------------------------
def test_set_outputs_feeds_the_next_step():
    seq = np.random.default_rng(3).uniform(0, 1, (40, 3, len(SENSOR_NAMES)))
    a, b = SensorDrivenController(6, batch=3), SensorDrivenController(6, batch=3)
    for x in seq[:20]:
        a.step(x)
        b.step(x)
    a.set_outputs(["NP4.o1", "NP4.o2"], np.array([[1.0, -1.0]]), np.array([False, True, False]))
    i1, i2 = b.compiled.index["NP4.o1"], b.compiled.index["NP4.o2"]
    b.runner.o[1, [i1, i2]] = [1.0, -1.0]
    assert a.signal("NP4.o1")[1] == 1.0 and a.signal("NP4.o2")[0] == b.signal("NP4.o2")[0]
    for x in seq[20:]:
        assert np.array_equal(a.step(x), b.step(x))
    a.set_outputs(["H1"], np.array([0.5]))  # one value for every row
    assert np.all(a.signal("H1") == 0.5)
    with pytest.raises(ValueError, match="'NP9'"):
        a.set_outputs(["NP9"], np.zeros((3, 1)))
    with pytest.raises(ValueError, match="shape"):
        a.set_outputs(["H1", "H2"], np.zeros((2, 2)), [0])
    with pytest.raises(ValueError, match="NaN"):
        a.set_outputs(["H1"], np.array([np.nan]))
    with pytest.raises(ValueError, match="rows"):
        a.set_outputs(["H1"], np.zeros((1, 1)), [3])


def test_reset_rows_with_seeds_matches_single_seeded_resets():
    b = LocomotionController(6, batch=4, pattern="forward")
    for _ in range(30):
        b.step()
    b.reset_rows(np.array([1, 3]), seeds=[5, None])
    s5 = LocomotionController(6)
    s5.reset(seed=5)
    rest = LocomotionController(6)
    np.testing.assert_array_equal(b.runner.o[1], s5.runner.o[0])
    np.testing.assert_array_equal(b.runner.o[3], rest.runner.o[0])
    for _ in range(50):
        out = b.step()
        assert np.array_equal(out[1], s5.step()[0]) and np.array_equal(out[3], rest.step()[0])
    with pytest.raises(ValueError, match="seeds"):
        b.reset_rows([0, 1], seeds=[1])


def test_policy_reset_accepts_a_seed():
    from amos_gym.control import LocomotionPolicy, SensorDrivenPolicy

    for pol in (SensorDrivenPolicy("wd06"), LocomotionPolicy("wd08")):
        ref = type(pol.controller)(pol.robot.n_legs)
        ref.reset(seed=7)
        pol.reset(seed=7)
        np.testing.assert_array_equal(pol.controller.runner.o, ref.runner.o)
        pol.reset()
        np.testing.assert_array_equal(pol.controller.runner.o, pol.controller.runner.rest_state)


def test_network_without_synapses_steps() -> None:
    """An empty module (structure evolution starts from one) compiles and steps."""
    from amos_gym.neural.graph import Network

    net = Network()
    net.add_neuron("a", "input")
    net.add_neuron("b", "sigmoid", 0.5)
    r = NetworkRunner(net.compile([], ["b"]), np.zeros(0), 2)
    out = r.step(np.ones((2, 1)))
    np.testing.assert_allclose(out[:, 1], 1.0 / (1.0 + np.exp(-0.5)))


def test_out_of_bounds_parameter_file_warns_with_name_and_bounds() -> None:
    text = ParameterSet().to_json().replace('"cpg.w11": 1.5', '"cpg.w11": 99')
    with pytest.warns(UserWarning, match=r"cpg\.w11 = 99 \(bounds \[1, 2\.5\]\)"):
        ps = ParameterSet.from_json(text)
    assert ps["cpg.w11"] == 99
    assert ParameterSet().out_of_bounds() == []  # the paper's values lie inside
