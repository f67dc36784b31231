"""The exported interface of a controller, taken from its compiled network.

An :class:`ExportedController` holds everything that one control step of a
:class:`~amos_gym.neural.controllers.LocomotionController` or
:class:`~amos_gym.neural.controllers.SensorDrivenController` (batch 1, one network) computes,
as plain numbers, so that the ONNX (:mod:`.onnx`) and the C (:mod:`.c`) writers need nothing
else:

- ``inputs``: the network's input units in compiled order (``CompiledNetwork.input_names``),
  less those fixed by a Table 1 pattern (I1..I5 of the locomotion network with ``pattern=``):
  the sensors (``SENSOR_NAMES``) of the sensor-driven network, or I1..I5 and the CPG
  modulation ``NP2`` of the locomotion network, then the foot contacts ``FC.<leg>`` with leg
  reflexes or the backbone, and the front IR ``IR_FR``, ``IR_FL`` of the locomotion network
  with the backbone;
- ``state``: the outputs of the computed (non-input) neurons, in compiled order; the rest
  state (the controller's ``reset()``) is :attr:`ExportedController.rest_state`;
- ``outputs``: the motor neurons (``amos_gym.contract.motor_names``, then ``BJ`` with the
  backbone), after the reflexes' motor stage (:mod:`amos_gym.neural.motor_stage`) when the
  controller has one.

One step (1 / ``CONTROL_HZ`` s): ``o = [inputs, state]``; for every computed neuron ``i``,
``a_i = sum_j W_ij o_j + B_i + sum_k g_k o_mk o_pk`` (the synapses, the bias, the modulated
synapses, Eqs. 1-7), ``state'_i = f_i(a_i)`` (linear, tanh or the logistic sigmoid); the
motor outputs are read from ``state'`` (and mapped by the motor stage).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from amos_gym.contract import CONTROL_DT, CONTROL_HZ
from amos_gym.neural.controllers import LocomotionController, SensorDrivenController
from amos_gym.neural.patterns import INPUT_NAMES

#: The format name of the exported models' metadata.
FORMAT = "amos-gym/exported-controller"
FORMAT_VERSION = 1


@dataclass(frozen=True)
class StageLeg:
    """One leg of the motor stage: motor columns, reflex units (state index or -1), gains."""

    t: int
    c: int
    f: int
    sr: int
    er: int
    k_ctr: float  # k_CTr * f_front (the searching reflex's CTr gain)
    front: float  # f_front


@dataclass(frozen=True)
class MotorStageNumbers:
    """The affine map and blend of :class:`~amos_gym.neural.motor_stage.MotorStage`."""

    c_mid: float
    c_half: float
    f_mid: float
    f_half: float
    x_mid: float
    x_half: float
    search_ctr: float
    search_fti: float
    elev_ctr: float
    elev_fti: float
    elev_tc: float
    legs: tuple[StageLeg, ...]


@dataclass(frozen=True)
class ExportedController:
    """One control step of a controller as numbers (see the module docstring)."""

    robot: str
    controller: str  # "sensor" or "locomotion"
    reflexes: tuple[str, ...]
    pattern: str | None
    source: str
    unit_names: tuple[str, ...]  # every neuron, compiled order: input units, then the state
    n_units_in: int  # the network's input units
    input_names: tuple[str, ...]  # the model's inputs (input units not fixed)
    fixed_inputs: dict[str, float]  # input units held at a constant (a pattern's I1..I5)
    output_names: tuple[str, ...]
    transfers: tuple[str, ...]  # of the state's neurons: "linear", "tanh" or "sigmoid"
    #: per state neuron: its synapses (index into o = [input units, state], weight), ordered
    #: by the name of the presynaptic neuron (the runner's order)
    synapses: tuple[tuple[tuple[int, float], ...], ...]
    bias: np.ndarray  # (n_state,)
    #: per state neuron: its modulated synapses (modulator index, pre index into o, gain)
    modulations: tuple[tuple[tuple[int, int, float], ...], ...]
    output_index: np.ndarray  # state index of each motor neuron
    stage: MotorStageNumbers | None
    ctr_reach: tuple[float, float]
    rest_state: np.ndarray  # (n_state,)
    meta: dict[str, Any] = field(default_factory=dict)

    # -- sizes and names -----------------------------------------------------------------
    @property
    def state_names(self) -> tuple[str, ...]:
        return self.unit_names[self.n_units_in :]

    @property
    def n_inputs(self) -> int:
        return len(self.input_names)

    @property
    def n_state(self) -> int:
        return len(self.unit_names) - self.n_units_in

    @property
    def n_outputs(self) -> int:
        return len(self.output_names)

    @property
    def step_hz(self) -> int:
        return CONTROL_HZ

    def input_unit_index(self) -> np.ndarray:
        """The input unit (index into ``o``) of each model input."""
        ix = {n: i for i, n in enumerate(self.unit_names)}
        return np.array([ix[n] for n in self.input_names], dtype=np.intp)

    # -- dense forms (ONNX) --------------------------------------------------------------
    def dense_weights(self) -> np.ndarray:
        """``W[post, pre]`` of shape (n_state, n_units): post over the state, pre over ``o``."""
        w = np.zeros((self.n_state, len(self.unit_names)))
        for i, syn in enumerate(self.synapses):
            for j, v in syn:
                w[i, j] = v
        return w

    def modulation_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(modulator index, pre index, gain, post state index), one entry per modulation."""
        rows = [(m, p, g, i) for i, mods in enumerate(self.modulations) for m, p, g in mods]
        if not rows:
            e = np.zeros(0, dtype=np.intp)
            return e, e, np.zeros(0), e
        m, p, g, i = zip(*rows, strict=True)
        return (
            np.array(m, dtype=np.intp),
            np.array(p, dtype=np.intp),
            np.array(g),
            np.array(i, dtype=np.intp),
        )

    def blocks(self) -> list[tuple[str, int, int]]:
        """The state's transfer blocks (transfer, start, stop), in order (contiguous)."""
        out: list[tuple[str, int, int]] = []
        for k, t in enumerate(self.transfers):
            if out and out[-1][0] == t:
                out[-1] = (t, out[-1][1], k + 1)
            else:
                out.append((t, k, k + 1))
        return out

    # -- a reference step (NumPy, the exported arithmetic) -------------------------------
    def step(self, x: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One step of the exported arithmetic for (batch, n_inputs) inputs and (batch,
        n_state) states: (motor outputs, next state). For checks; the controllers' own
        runner is the reference."""
        x, state = np.atleast_2d(x), np.atleast_2d(state)
        u = np.zeros((x.shape[0], self.n_units_in))
        u[:, self.input_unit_index()] = x
        ix = {n: i for i, n in enumerate(self.unit_names)}
        for n, v in self.fixed_inputs.items():
            u[:, ix[n]] = v
        o = np.concatenate([u, state], axis=1)
        a = o @ self.dense_weights().T + self.bias
        m, p, g, post = self.modulation_arrays()
        np.add.at(a.T, post, (g * o[:, m] * o[:, p]).T)
        nxt = np.empty_like(a)
        for t, lo, hi in self.blocks():
            v = a[:, lo:hi]
            if t == "tanh":
                v = np.tanh(v)
            elif t == "sigmoid":
                v = 1.0 / (1.0 + np.exp(-v))
            nxt[:, lo:hi] = v
        out = nxt[:, self.output_index].copy()
        if self.stage is not None:
            s = self.stage
            for leg in s.legs:
                qc = s.c_mid + s.c_half * out[:, leg.c]
                qf = s.f_mid + s.f_half * out[:, leg.f]
                if leg.sr >= 0:
                    qc = qc - leg.k_ctr * s.search_ctr * nxt[:, leg.sr]
                    qf = qf + leg.front * s.search_fti * nxt[:, leg.sr]
                if leg.er >= 0:
                    e = nxt[:, leg.er]
                    qc = qc + e * (s.x_mid + s.x_half * s.elev_ctr - qc)
                    qf = qf + e * (s.f_mid + s.f_half * s.elev_fti - qf)
                    out[:, leg.t] = out[:, leg.t] + e * s.elev_tc
                out[:, leg.c] = (qc - s.x_mid) / s.x_half
                out[:, leg.f] = (qf - s.f_mid) / s.f_half
        return out, nxt

    # -- metadata ------------------------------------------------------------------------
    def metadata(self, dtype: str) -> dict[str, str]:
        """The interface as string pairs (ONNX ``metadata_props``; the C header's comment)."""
        return {
            "format": FORMAT,
            "format_version": str(FORMAT_VERSION),
            "robot": self.robot,
            "controller": self.controller,
            "source": self.source,
            "pattern": self.pattern or "",
            "reflexes": ",".join(self.reflexes) or "off",
            "ctr_reach": json.dumps(list(self.ctr_reach)),
            "dtype": dtype,
            "step_hz": str(CONTROL_HZ),
            "step_s": repr(CONTROL_DT),
            "inputs": json.dumps(list(self.input_names)),
            "input_range": "every input in [0, 1] (I4, I5: [-1, 1]); not checked by the model",
            "fixed_inputs": json.dumps(self.fixed_inputs),
            "outputs": json.dumps(list(self.output_names)),
            "state_size": str(self.n_state),
            "state": json.dumps(list(self.state_names)),
            "rest_state": json.dumps([float(v) for v in self.rest_state]),
            "meta": json.dumps(self.meta, default=str),
        }


def from_controller(
    ctrl: LocomotionController | SensorDrivenController,
    robot: str,
    pattern: str | None = None,
    source: str = "",
    meta: dict[str, Any] | None = None,
) -> ExportedController:
    """The exported interface and numbers of a batch-1 controller with one network.

    ``pattern`` (locomotion only) fixes I1..I5 at the Table 1 pattern's values (which
    ``ctrl`` must hold); without it they are model inputs.
    """
    if ctrl.batch != 1 or len(ctrl.networks) != 1:
        raise ValueError("export needs a controller of batch 1 with one network")
    net = ctrl.compiled
    values = np.asarray(ctrl._values, dtype=float)
    if values.ndim != 1:
        raise ValueError("export needs one shared parameter row")
    w, b, g = net.numbers(values)
    nin, n = net.n_inputs, net.n
    locomotion = isinstance(ctrl, LocomotionController)
    fixed: dict[str, float] = {}
    if pattern is not None:
        if not locomotion:
            raise ValueError("a pattern fixes I1..I5 of the locomotion network only")
        inputs = ctrl.inputs[0]
        for k, name in enumerate(INPUT_NAMES):
            if name in net.input_names:
                fixed[name] = float(inputs[k])
    input_names = tuple(u for u in net.input_names if u not in fixed)
    syn: list[list[tuple[int, float]]] = [[] for _ in range(n - nin)]
    for k, post in enumerate(net.syn_post.tolist()):  # compiled order: by post, then pre name
        syn[post - nin].append((int(net.syn_pre[k]), float(w[k])))
    mods: list[list[tuple[int, int, float]]] = [[] for _ in range(n - nin)]
    for k, post in enumerate(net.mod_post.tolist()):  # by (post, modulator, pre)
        mods[post - nin].append((int(net.mod_src[k]), int(net.mod_pre[k]), float(g[k])))
    out_idx = np.arange(n)[net.output_index] - nin
    stage = None
    ms = ctrl.motor_stage
    if ms is not None:
        legs = tuple(
            StageLeg(
                t,
                c,
                f,
                -1 if sr is None else sr - nin,
                -1 if er is None else er - nin,
                float(k),
                float(front),
            )
            for t, c, f, sr, er, k, front in ms.legs
        )
        p = {k.split(".", 1)[1]: float(np.asarray(v)) for k, v in ms._p.items()}
        stage = MotorStageNumbers(
            ms.c_mid, ms.c_half, ms.f_mid, ms.f_half, ms.x_mid, ms.x_half, legs=legs, **p
        )
    rest = ctrl.runner.rest_state[0]
    return ExportedController(
        robot=robot,
        controller="locomotion" if locomotion else "sensor",
        reflexes=tuple(ctrl.reflexes),
        pattern=pattern,
        source=source,
        unit_names=tuple(net.names),
        n_units_in=nin,
        input_names=input_names,
        fixed_inputs=fixed,
        output_names=tuple(ctrl.motor_names),
        transfers=tuple(net.transfers[nin:]),
        synapses=tuple(tuple(s) for s in syn),
        bias=np.asarray(b[nin:], dtype=float).copy(),
        modulations=tuple(tuple(m) for m in mods),
        output_index=out_idx.astype(np.intp),
        stage=stage,
        ctr_reach=tuple(ctrl.ctr_reach),
        rest_state=rest[nin:].copy(),
        meta=dict(meta or {}),
    )


#: The built-in networks of ``amos export NETWORK``.
BUILTIN = {"paper": "locomotion", "paper-sensor": "sensor"}
CONTROLLERS = ("sensor", "locomotion")


class ExportError(ValueError):
    """A bad export request; the message names what was wrong."""


def load(
    network: str,
    robot: str | None = None,
    controller: str | None = None,
    pattern: str | None = None,
    reflexes: bool | str = False,
    ctr_reach: tuple[float, float] | None = None,
) -> ExportedController:
    """The :class:`ExportedController` of ``network``: ``paper`` (the locomotion network),
    ``paper-sensor`` (the sensor-driven one), a params-v1 file (the paper's network with its
    values; ``controller`` says which network) or a ``best.json`` (its values and, when the
    structure evolved, its network; ``meta.task.controller`` says which network: ``sensor``
    or a pattern of the locomotion network). ``robot``: ``wd06`` / ``wd08`` (default: the
    best.json's robot, else wd06). Raises :class:`ExportError` naming what was wrong."""
    from pathlib import Path

    from amos_gym.neural.best import is_best_file, load_best
    from amos_gym.neural.network import REFLEX_PRESETS
    from amos_gym.neural.params import ParameterSet
    from amos_gym.robots import ROBOTS, get_robot

    if robot is not None and robot not in ROBOTS:
        raise ExportError(f"unknown robot {robot!r}; valid robots: {', '.join(ROBOTS)}")
    if controller is not None and controller not in CONTROLLERS:
        raise ExportError(
            f"unknown controller {controller!r}; valid controllers: {', '.join(CONTROLLERS)}"
        )
    if not (reflexes is True or reflexes is False or reflexes in REFLEX_PRESETS):
        raise ExportError(f"unknown reflexes {reflexes!r}; valid: {', '.join(REFLEX_PRESETS)}")
    params, net, meta, file_robot, file_kind = None, None, {}, None, None
    if network in BUILTIN:
        kind = BUILTIN[network]
        if controller is not None and controller != kind:
            raise ExportError(
                f"network {network!r} is the {kind} controller; --controller {controller} "
                f"contradicts it"
            )
        source = network
    else:
        path = Path(network)
        if not path.is_file():
            raise ExportError(
                f"network {network!r} is neither {' nor '.join(map(repr, BUILTIN))} nor a file"
            )
        source = str(path)
        try:
            if is_best_file(path):
                best = load_best(path)
                params, net, meta, file_robot = best.params, best.network, best.meta, best.robot
                task = meta.get("task") or {}
                c = task.get("controller") if isinstance(task, dict) else None
                if c is not None:
                    file_kind = "sensor" if c == "sensor" else "locomotion"
                    if file_kind == "locomotion" and pattern is None:
                        meta = {**meta, "task_pattern": c}
            else:
                params = ParameterSet.from_json(path)
        except (OSError, ValueError, KeyError) as e:
            raise ExportError(f"{network}: {e}") from None
        if file_kind is not None and controller is not None and controller != file_kind:
            raise ExportError(
                f"{network} holds a {file_kind} controller (meta.task.controller); "
                f"--controller {controller} contradicts it"
            )
        kind = controller or file_kind
        if kind is None:
            raise ExportError(
                f"{network} does not say which network its values are for: give --controller "
                f"({' or '.join(CONTROLLERS)})"
            )
    if file_robot is not None and robot is not None and robot != file_robot:
        if net is not None:
            raise ExportError(f"{network} holds a network of {file_robot}, not of {robot}")
    robot = robot or file_robot or "wd06"
    legs = get_robot(robot).n_legs
    if pattern is not None and kind != "locomotion":
        raise ExportError(
            f"--pattern fixes I1..I5 of the locomotion network; {source} is the sensor-driven one"
        )
    try:
        if kind == "sensor":
            ctrl = SensorDrivenController(
                legs, params=params, network=net, reflexes=reflexes, ctr_reach=ctr_reach
            )
        else:
            ctrl = LocomotionController(
                legs,
                params=params,
                pattern=pattern,
                network=net,
                reflexes=reflexes,
                ctr_reach=ctr_reach,
            )
    except (ValueError, KeyError) as e:
        raise ExportError(f"{source} as the {kind} controller of {robot}: {e}") from None
    return from_controller(ctrl, robot, pattern=pattern, source=source, meta=meta)
