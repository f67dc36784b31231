"""Shared parts of the export tests: the recorded inputs, the cases, the NumPy reference."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from amos_gym.contract import SENSOR_NAMES
from amos_gym.neural import LocomotionController, ParameterSet, SensorDrivenController
from amos_gym.neural.best import load_best
from tests import REPO

DATA = Path(__file__).parent / "data"
STEPS = 1000
TOL = 1e-5
LEGS = {"wd06": 6, "wd08": 8}
CMAES = REPO / "docs" / "evolution" / "obstacles_cmaes" / "best.json"  # wd06, sensor-driven
ENS3 = REPO / "docs" / "evolution" / "obstacles_ens3" / "best.json"  # wd06, evolved network
SPEED = REPO / "docs" / "evolution" / "speed_wd06" / "best.json"  # wd06, locomotion forward


def recorded(robot: str) -> tuple[np.ndarray, np.ndarray]:
    """(sensors (1000, 8), contacts (1000, n_legs)) of the obstacle episode of ``robot``."""
    d = np.load(DATA / f"{robot}_obstacles.npz")
    return d["sensors"].astype(np.float64), d["contacts"].astype(np.float64)


def perturbed(seed: int = 7, scale: float = 0.1) -> ParameterSet:
    """The paper's parameters, each moved by up to ``scale`` of its range, within bounds."""
    ps = ParameterSet()
    low, high = ps.bounds()
    rng = np.random.default_rng(seed)
    x = ps.values + rng.uniform(-scale, scale, len(ps)) * (high - low)
    out = ps.copy()
    out.values[:] = np.clip(x, low, high)
    return out


def sensor_controller(robot: str, params: str, reflexes) -> tuple[SensorDrivenController, str]:
    """A sensor-driven controller and the ``load`` network argument of the same controller
    (params: "paper", "perturbed" (written to no file: see ``network_arg``), "cmaes")."""
    legs = LEGS[robot]
    if params == "paper":
        return SensorDrivenController(legs, reflexes=reflexes), "paper-sensor"
    if params == "cmaes":
        best = load_best(CMAES)
        return SensorDrivenController(legs, params=best.params, reflexes=reflexes), str(CMAES)
    if params == "ens3":
        best = load_best(ENS3)
        c = SensorDrivenController(legs, params=best.params, network=best.network)
        return c, str(ENS3)
    return SensorDrivenController(legs, params=perturbed(), reflexes=reflexes), "perturbed"


def model_inputs(names: tuple[str, ...], sensors: np.ndarray, contacts: np.ndarray, robot: str):
    """The (steps, n_inputs) model inputs in the exported order ``names``: the sensors, the
    foot contacts ``FC.<leg>``, and for the locomotion network NP2 := IR_FR and the front IR."""
    from amos_gym.contract import leg_layout

    cols = {n: sensors[:, k] for k, n in enumerate(SENSOR_NAMES)}
    for k, leg in enumerate(leg_layout(LEGS[robot])):
        cols[f"FC.{leg.name}"] = contacts[:, k]
    cols["NP2"] = sensors[:, SENSOR_NAMES.index("IR_FR")]
    return np.stack([cols[n] for n in names], axis=1)


def reference(ctrl, x: np.ndarray, names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """The controller's motor outputs (steps, n_outputs) and its states (steps, n_state) for
    the model inputs ``x`` (steps, n_inputs) in the order ``names``."""
    ix = {n: k for k, n in enumerate(names)}
    fc = [k for n, k in ix.items() if n.startswith("FC.")]
    nin = ctrl.compiled.n_inputs
    outs, states = [], []
    for row in x:
        kw = {"contacts": row[fc][None]} if fc else {}
        if isinstance(ctrl, SensorDrivenController):
            sensors = np.zeros(len(SENSOR_NAMES))
            for k, n in enumerate(SENSOR_NAMES):
                if n in ix:
                    sensors[k] = row[ix[n]]
            out = ctrl.step(sensors[None], **kw)
        else:
            assert isinstance(ctrl, LocomotionController)
            if "I1" in ix:
                kw["inputs"] = row[[ix[f"I{k}"] for k in range(1, 6)]][None]
            if "IR_FR" in ix:
                kw["front_ir"] = row[[ix["IR_FR"], ix["IR_FL"]]][None]
            out = ctrl.step(modulation=row[ix["NP2"]], **kw)
        outs.append(out[0].copy())
        states.append(ctrl.runner.o[0, nin:].copy())
    return np.array(outs), np.array(states)
