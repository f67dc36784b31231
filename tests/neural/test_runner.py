"""The network runner: exact, row-independent stepping; populations of networks; removed neurons."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from amos_gym.contract import SENSOR_NAMES
from amos_gym.neural import (
    LocomotionController,
    Network,
    ParameterSet,
    Ref,
    SensorDrivenController,
    build_network,
)
from amos_gym.neural.runner import NetworkRunner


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
