"""The controllers: batches, seeds, parameters, bad input, edited networks, clamped outputs
and seeded resets."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.contract import SENSOR_NAMES
from amos_gym.neural import (
    LocomotionController,
    ParameterSet,
    SensorDrivenController,
    build_network,
)
from amos_gym.neural.analysis import period
from amos_gym.neural.runner import NetworkRunner
from tests.neural.helpers import run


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
