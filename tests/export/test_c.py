"""The exported C step, compiled with the system's C compiler and called through ctypes beside
the NumPy controller for 1,000 steps of recorded obstacle inputs, both robots."""

from __future__ import annotations

import ctypes
import shutil
import subprocess

import numpy as np
import pytest

from amos_gym.export import load
from amos_gym.export.c import write_c
from amos_gym.neural import LocomotionController
from tests.export.helpers import (
    STEPS,
    TOL,
    model_inputs,
    perturbed,
    recorded,
    reference,
    sensor_controller,
)

CC = shutil.which("cc")
pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler (cc)")
FLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-pedantic", "-Werror"]


class CStep:
    """The compiled ``amos_step`` / ``amos_reset`` of an exported controller."""

    def __init__(self, ex, tmp_path, name: str = "ctrl") -> None:
        src, header = write_c(ex, tmp_path / f"{name}.c")
        assert header.exists() and f'#include "{header.name}"' in src.read_text()
        so = tmp_path / f"lib{name}.so"
        subprocess.run(
            [CC, *FLAGS, "-shared", "-fPIC", "-o", str(so), str(src), "-lm"],
            check=True,
            capture_output=True,
            text=True,
        )
        lib = ctypes.CDLL(str(so))
        ptr = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")
        lib.amos_step.argtypes, lib.amos_step.restype = [ptr, ptr, ptr], None
        lib.amos_reset.argtypes, lib.amos_reset.restype = [ptr], None
        self.lib, self.ex = lib, ex
        self.names = lambda sym, n: [s.decode() for s in (ctypes.c_char_p * n).in_dll(lib, sym)]

    def run(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        state = np.zeros(self.ex.n_state)
        self.lib.amos_reset(state)
        out = np.zeros(self.ex.n_outputs)
        outs, states = [], []
        for row in np.ascontiguousarray(x, dtype=np.float64):
            self.lib.amos_step(row, state, out)
            outs.append(out.copy())
            states.append(state.copy())
        return np.array(outs), np.array(states)


@pytest.mark.parametrize(
    ("robot", "params", "reflexes"),
    [
        ("wd06", "paper", False),
        ("wd06", "cmaes", "legs"),
        ("wd08", "paper", "legs"),
        ("wd08", "perturbed", False),
    ],
)
def test_c_step_matches_the_controller(robot, params, reflexes, tmp_path):
    ctrl, arg = sensor_controller(robot, params, reflexes)
    kind = None
    if arg == "perturbed":
        arg, kind = str(tmp_path / "perturbed.json"), "sensor"
        perturbed().to_json(arg)
    ex = load(arg, robot=robot, controller=kind, reflexes=reflexes)
    c = CStep(ex, tmp_path)
    assert c.names("amos_input_names", ex.n_inputs) == list(ex.input_names)
    assert c.names("amos_output_names", ex.n_outputs) == list(ctrl.motor_names)
    sensors, contacts = recorded(robot)
    x = model_inputs(ex.input_names, sensors, contacts, robot)
    ref, ref_state = reference(ctrl, x, ex.input_names)
    out, state = c.run(x)
    assert out.shape == (STEPS, len(ctrl.motor_names))
    err = np.abs(out - ref).max()
    assert err < TOL, f"max motor error {err:.3g}"
    assert np.abs(state - ref_state).max() < TOL
    rest = np.zeros(ex.n_state)
    c.lib.amos_reset(rest)
    np.testing.assert_array_equal(rest, ctrl.runner.rest_state[0, ctrl.compiled.n_inputs :])


def test_c_locomotion_with_backbone_and_fixed_pattern(tmp_path):
    sensors, contacts = recorded("wd06")
    ex = load("paper", pattern="forward", reflexes="all")
    ctrl = LocomotionController(6, pattern="forward", reflexes="all")
    x = model_inputs(ex.input_names, sensors, contacts, "wd06")
    ref, _ = reference(ctrl, x, ex.input_names)
    out, _ = CStep(ex, tmp_path).run(x)
    assert np.abs(out - ref).max() < TOL


def test_c_header_documents_the_interface(tmp_path):
    ex = load("paper-sensor", reflexes="legs")
    _, header = write_c(ex, tmp_path / "amos.c")
    text = header.read_text()
    assert f"#define AMOS_N_INPUTS {ex.n_inputs}" in text
    assert f"#define AMOS_N_STATE {ex.n_state}" in text
    assert "#define AMOS_STEP_HZ 25" in text
    assert "void amos_step(const amos_real *in, amos_real *state, amos_real *out);" in text
    for k, name in enumerate(ex.input_names):
        assert f" {k:3d}  {name}\n" in text
    for k, name in enumerate(ex.output_names):
        assert f" {k:3d}  {name}\n" in text
    assert "#include" not in text  # the header needs nothing
    source = (tmp_path / "amos.c").read_text()
    includes = [line for line in source.splitlines() if line.startswith("#include")]
    assert includes == ["#include <math.h>", '#include "amos.h"']
