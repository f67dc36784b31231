"""The exported ONNX model, run in onnxruntime beside the NumPy controller for 1,000 steps of
recorded obstacle inputs (tests/export/record_inputs.py), both robots."""

from __future__ import annotations

import json

import numpy as np
import pytest

from amos_gym.export import load
from amos_gym.neural import LocomotionController
from amos_gym.neural.best import load_best
from tests.export.helpers import (
    LEGS,
    SPEED,
    STEPS,
    TOL,
    model_inputs,
    perturbed,
    recorded,
    reference,
    sensor_controller,
)

onnx = pytest.importorskip("onnx")
ort = pytest.importorskip("onnxruntime")

from amos_gym.export.onnx import build_model  # noqa: E402


def run_model(model, x: np.ndarray, rest: np.ndarray, dtype=np.float64):
    """(motor outputs (steps, n_out), states (steps, n_state)) of the model, batch 1."""
    sess = ort.InferenceSession(model.SerializeToString(), providers=["CPUExecutionProvider"])
    state = rest[None].astype(dtype)
    outs, states = [], []
    for row in x:
        out, state = sess.run(None, {"inputs": row[None].astype(dtype), "state": state})
        outs.append(out[0])
        states.append(state[0])
    return np.array(outs, dtype=np.float64), np.array(states, dtype=np.float64)


def _network_arg(params: str, arg: str, tmp_path) -> tuple[str, str | None]:
    if arg == "perturbed":
        path = tmp_path / "perturbed.json"
        perturbed().to_json(path)
        return str(path), "sensor"
    return arg, None


@pytest.mark.parametrize("reflexes", [False, "legs"])
@pytest.mark.parametrize("params", ["paper", "perturbed", "cmaes"])
@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_sensor_driven_model_matches_the_controller(robot, params, reflexes, tmp_path):
    ctrl, arg = sensor_controller(robot, params, reflexes)
    arg, kind = _network_arg(params, arg, tmp_path)
    ex = load(arg, robot=robot, controller=kind, reflexes=reflexes)
    sensors, contacts = recorded(robot)
    x = model_inputs(ex.input_names, sensors, contacts, robot)
    ref, ref_state = reference(ctrl, x, ex.input_names)
    out, state = run_model(build_model(ex), x, ex.rest_state)
    assert out.shape == ref.shape == (STEPS, len(ctrl.motor_names))
    err = np.abs(out - ref).max()
    assert err < TOL, f"max motor error {err:.3g}"
    assert np.abs(state - ref_state).max() < TOL
    assert ref.std(axis=0).max() > 0.1  # the controller walked: the comparison means something


def test_evolved_network_and_locomotion_with_backbone(tmp_path):
    """An ENS3 best.json (an evolved network) and the locomotion network with every reflex
    (foot contacts, front IR, the BJ output) at the Table 1 pattern forward."""
    sensors, contacts = recorded("wd06")
    ctrl, arg = sensor_controller("wd06", "ens3", False)
    ex = load(arg)
    assert ex.n_state == ctrl.compiled.n - ctrl.compiled.n_inputs
    x = model_inputs(ex.input_names, sensors, contacts, "wd06")
    ref, _ = reference(ctrl, x, ex.input_names)
    out, _ = run_model(build_model(ex), x, ex.rest_state)
    assert np.abs(out - ref).max() < TOL

    best = load_best(SPEED)
    ctrl = LocomotionController(6, params=best.params, pattern="forward", reflexes="all")
    ex = load(str(SPEED), pattern="forward", reflexes="all")
    assert ex.input_names == (
        "NP2",
        "FC.R1",
        "FC.R2",
        "FC.R3",
        "FC.L1",
        "FC.L2",
        "FC.L3",
        "IR_FR",
        "IR_FL",
    )
    assert ex.output_names[-1] == "BJ" and set(ex.fixed_inputs) == {"I1", "I2", "I3", "I4", "I5"}
    x = model_inputs(ex.input_names, sensors, contacts, "wd06")
    ref, _ = reference(ctrl, x, ex.input_names)
    out, _ = run_model(build_model(ex), x, ex.rest_state)
    assert np.abs(out - ref).max() < TOL


def test_locomotion_inputs_without_a_pattern_wd08():
    sensors, contacts = recorded("wd08")
    ex = load("paper", robot="wd08", reflexes="legs")
    assert ex.input_names[:6] == ("I1", "I2", "I3", "I4", "I5", "NP2")
    ctrl = LocomotionController(8, pattern=None, reflexes="legs")
    x = model_inputs(ex.input_names[5:], sensors, contacts, "wd08")
    x = np.c_[np.tile([0.0, 1.0, 1.0, -1.0, -1.0], (STEPS, 1)), x]  # forward, as inputs
    ref, _ = reference(ctrl, x, ex.input_names)
    out, _ = run_model(build_model(ex), x, ex.rest_state)
    assert np.abs(out - ref).max() < TOL


def test_batch_axis():
    """Rows of a batch are independent: a batch of 3 gives each row's batch-1 result."""
    ex = load("paper-sensor", reflexes="legs")
    sess = ort.InferenceSession(build_model(ex).SerializeToString())
    sensors, contacts = recorded("wd06")
    x = model_inputs(ex.input_names, sensors, contacts, "wd06")[:3]
    state = np.tile(ex.rest_state, (3, 1))
    out, nxt = sess.run(None, {"inputs": x, "state": state})
    assert out.shape == (3, ex.n_outputs) and nxt.shape == (3, ex.n_state)
    for i in range(3):
        o1, s1 = sess.run(None, {"inputs": x[i : i + 1], "state": state[i : i + 1]})
        np.testing.assert_allclose(out[i], o1[0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(nxt[i], s1[0], rtol=0, atol=1e-12)


def test_metadata_is_the_compiled_interface():
    ctrl, _ = sensor_controller("wd08", "paper", "legs")
    ex = load("paper-sensor", robot="wd08", reflexes="legs")
    model = build_model(ex)
    meta = {p.key: p.value for p in model.metadata_props}
    net = ctrl.compiled
    assert json.loads(meta["inputs"]) == list(net.input_names)
    assert json.loads(meta["inputs"])[-LEGS["wd08"] :] == [
        f"FC.{s}{i}" for s in "RL" for i in range(1, 5)
    ]
    assert json.loads(meta["outputs"]) == list(ctrl.motor_names)
    assert json.loads(meta["state"]) == list(net.names[net.n_inputs :])
    assert int(meta["state_size"]) == net.n - net.n_inputs
    assert meta["step_hz"] == "25" and meta["dtype"] == "float64"
    np.testing.assert_array_equal(json.loads(meta["rest_state"]), ex.rest_state)
    shapes = {
        v.name: [d.dim_param or d.dim_value for d in v.type.tensor_type.shape.dim]
        for v in (*model.graph.input, *model.graph.output)
    }
    assert shapes == {
        "inputs": ["batch", len(net.input_names)],
        "state": ["batch", ex.n_state],
        "motors": ["batch", len(ctrl.motor_names)],
        "next_state": ["batch", ex.n_state],
    }


@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_float32_drift(robot):
    """float32: the motor outputs and the state stay within 1e-3 of float64 over 1,000 steps,
    and NP4's hysteresis (NP4.o1, NP4.o2) switches at the same steps (docs/export.md)."""
    ctrl, _ = sensor_controller(robot, "paper", "legs")
    ex = load("paper-sensor", robot=robot, reflexes="legs")
    sensors, contacts = recorded(robot)
    x = model_inputs(ex.input_names, sensors, contacts, robot)
    ref, ref_state = reference(ctrl, x, ex.input_names)
    out, state = run_model(build_model(ex, float32=True), x, ex.rest_state, np.float32)
    assert np.abs(out - ref).max() < 1e-3
    assert np.abs(state - ref_state).max() < 1e-3
    for unit in ("NP4.o1", "NP4.o2"):
        k = ex.state_names.index(unit)
        assert np.array_equal(state[:, k] > 0, ref_state[:, k] > 0), unit
        assert 0 < (ref_state[:, k] > 0).mean() < 1, f"{unit} never switched"
