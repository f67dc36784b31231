"""Network-level controllers: the locomotion network and the sensor-driven network.

Both step a batch of individuals at once (batch axis first) and return the motor-neuron
outputs of shape ``(batch, n_motors)`` in the order of :func:`amos_gym.contract.motor_names`
(``TR1, CR1, FR1, ..., TL1, CL1, FL1, ...``), one step per control step (``CONTROL_HZ``).
They know nothing of robots or environments.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from amos_gym.contract import SENSOR_NAMES, leg_layout
from amos_gym.neural.backbone import FRONT_IR
from amos_gym.neural.graph import CompiledNetwork, Network, topology_difference
from amos_gym.neural.motor_stage import REFLEX_REACH, MotorStage
from amos_gym.neural.network import MODULATOR, ReflexesArg, build_network, reflex_parts
from amos_gym.neural.params import ParameterSet
from amos_gym.neural.patterns import INPUT_NAMES, check_inputs, pattern_inputs
from amos_gym.neural.reflexes import contact_units
from amos_gym.neural.runner import NetworkRunner

_MIN, _MAX = np.minimum.reduce, np.maximum.reduce

ParamsLike = ParameterSet | np.ndarray | Sequence[ParameterSet] | None


def _param_rows(params: ParamsLike, batch: int) -> tuple[ParameterSet, np.ndarray]:
    """(the ParameterSet of names, values of shape (P,) shared or (batch, P) per individual)."""
    if params is None:
        ps = ParameterSet()
        return ps, ps.values.copy()
    if isinstance(params, ParameterSet):
        return params, params.values.copy()
    if isinstance(params, np.ndarray):
        ps = ParameterSet()
        if params.shape[-1] != len(ps):
            raise ValueError(f"parameter rows must have {len(ps)} columns, got {params.shape}")
        return ps, np.array(params, dtype=float)
    rows = list(params)
    if len(rows) != batch:
        raise ValueError(f"got {len(rows)} parameter sets for a batch of {batch}")
    return rows[0], np.stack([p.values for p in rows])


def _missing(name: str, purpose: str) -> ValueError:
    return ValueError(f"network has no neuron {name!r} (required for {purpose})")


class _NetworkController:
    """Common part of the controllers: one compiled network stepped for a batch of rows.

    ``network`` is one :class:`Network` for every row, or a sequence of ``batch`` networks
    of one topology (see :func:`~amos_gym.neural.graph.topology_difference`) whose weights,
    biases and gains differ: row i runs network i's numbers with row i's parameters.
    ``network`` is then network 0 (its compiled order is the state's), ``networks`` all.
    """

    def __init__(
        self,
        network: Network | Sequence[Network],
        motors: tuple[str, ...],
        params: ParamsLike,
        batch: int,
    ) -> None:
        if not isinstance(batch, int | np.integer) or batch < 1:
            raise ValueError(f"batch must be a positive integer, got {batch!r}")
        self.batch = int(batch)
        nets = [network] if isinstance(network, Network) else list(network)
        if not nets or not all(isinstance(n, Network) for n in nets):
            raise ValueError("network must be a Network or a non-empty sequence of Networks")
        if len(nets) not in (1, self.batch):
            raise ValueError(f"got {len(nets)} networks for a batch of {self.batch}")
        net = nets[0]
        for m in motors:
            if m not in net.neurons:
                raise _missing(m, "the motor outputs")
        for i, other in enumerate(nets[1:], start=1):
            diff = topology_difference(net, other, ("network 0", f"network {i}"))
            if diff is not None:
                raise ValueError(f"the networks must share one topology: {diff}")
        self.network = net
        self.networks: tuple[Network, ...] = tuple(nets)
        self.params, values = _param_rows(params, self.batch)
        self.compiled: CompiledNetwork = net.compile(self.params.names, motors)
        if len(nets) == 1:
            self.runner = NetworkRunner(self.compiled, values, self.batch)
        else:
            if not np.all(np.isfinite(values)):
                raise ValueError("params contain NaN or inf")
            if values.ndim == 2 and values.shape[0] != self.batch:
                raise ValueError(f"params has {values.shape[0]} rows but batch is {self.batch}")
            rows = np.broadcast_to(values, (self.batch, values.shape[-1]))
            per_row = [self.compiled.numbers(rows[i], nets[i]) for i in range(self.batch)]
            w, b, g = (np.stack(x) for x in zip(*per_row, strict=True))
            self.runner = NetworkRunner.from_numbers(self.compiled, w, b, g, self.batch)
        self.motor_names = motors
        self.n_motors = len(motors)
        self._out = self.compiled.output_index
        self._values = values
        self.motor_stage: MotorStage | None = None
        self.ctr_reach: tuple[float, float] = (0.0, 0.0)

    def _motor_stage(self, legs: int, parts: tuple[str, ...], reach) -> None:
        """The reflexes' motor mapping (:mod:`.motor_stage`) for an env of CTr reach ``reach``
        (None: :data:`~amos_gym.neural.motor_stage.REFLEX_REACH` with leg reflexes, else (0,
        0)); none with neither leg reflexes nor a reach (the paper's outputs, bit for bit)."""
        legs_on = any(p in parts for p in ("search", "elevate"))
        if reach is None:
            reach = REFLEX_REACH if legs_on else (0.0, 0.0)
        stage = MotorStage(self.compiled, legs, self.motor_names, self.params, self._values, reach)
        self.ctr_reach = stage.reach
        if legs_on or stage.reach != (0.0, 0.0):
            self.motor_stage = stage

    def index_of(self, name: str, required_for: str | None = None) -> int:
        """Index of the neuron ``name`` in :attr:`compiled` (columns of ``runner.o``).

        A missing neuron raises ValueError (naming ``required_for``, the feature that needs it).
        """
        i = self.compiled.index.get(name)
        if i is None:
            if required_for:
                raise _missing(name, required_for)
            raise ValueError(f"network has no neuron {name!r}")
        return i

    def _rows(self, rows: np.ndarray | Sequence[int] | None) -> np.ndarray:
        """Row indices from a boolean mask of shape (batch,), indices or None (every row)."""
        if rows is None:
            return np.arange(self.batch)
        r = np.asarray(rows)
        if r.dtype == bool:
            if r.shape != (self.batch,):
                raise ValueError(f"a row mask must have shape ({self.batch},), got {r.shape}")
            return np.flatnonzero(r)
        r = r.reshape(-1)
        if r.size and (
            not np.issubdtype(r.dtype, np.integer) or r.min() < -self.batch or r.max() >= self.batch
        ):
            raise ValueError(f"rows must be indices in [0, {self.batch}) or a mask, got {rows!r}")
        return r.astype(np.intp)

    def reset(self, seed: int | None = None) -> None:
        """Back to the resting state; with a seed, the CPG (H1, H2) starts at a seeded random
        point, uniform in [-0.2, 0.2] per row, so that episodes differ reproducibly."""
        if seed is None:
            self.runner.reset()
            return
        cpg = self._cpg_index()
        self.runner.reset()
        rng = np.random.default_rng(seed)
        self.runner.o[:, cpg] = rng.uniform(-0.2, 0.2, (self.batch, 2))

    def reset_rows(
        self, rows: np.ndarray | Sequence[int], seeds: Sequence[int | None] | None = None
    ) -> None:
        """Reset only the rows selected by ``rows`` (a boolean mask or indices; e.g. envs whose
        episode ended). With ``seeds`` (one per selected row, None: the rest state), each row
        starts as a batch-1 controller after ``reset(seed)``."""
        idx = self._rows(rows)
        self.runner.reset_rows(idx)
        if seeds is None:
            return
        seeds = list(seeds)
        if len(seeds) != len(idx):
            raise ValueError(f"got {len(seeds)} seeds for {len(idx)} rows")
        cpg = self._cpg_index() if any(s is not None for s in seeds) else None
        for r, seed in zip(idx, seeds, strict=True):
            if seed is not None:
                start = np.random.default_rng(seed).uniform(-0.2, 0.2, (1, 2))
                self.runner.o[r, cpg] = start[0]

    def _cpg_index(self) -> list[int]:
        return [self.index_of(h, "reset(seed=...)") for h in ("H1", "H2")]

    def signal(self, name: str) -> np.ndarray:
        """The current output of a named neuron (e.g. ``"H13"``, ``"NP4.o1"``), shape (batch,)."""
        return self.runner.o[:, self.index_of(name)].copy()

    def set_outputs(
        self,
        names: Sequence[str],
        values: np.ndarray,
        rows: np.ndarray | Sequence[int] | None = None,
    ) -> None:
        """Overwrite the current outputs of the neurons ``names`` in the selected rows.

        The new outputs feed the next step, as if the neurons had produced them (e.g. to hold
        NP4's state). ``values`` has shape (n_rows, len(names)), or (len(names),) for the same
        values in every selected row; ``rows`` is a boolean mask of shape (batch,), indices, or
        None for every row.
        """
        if isinstance(names, str):
            raise ValueError("names must be a sequence of neuron names, not a string")
        cols = [self.index_of(n) for n in names]
        idx = self._rows(rows)
        v = np.asarray(values, dtype=float)
        if v.shape == (len(cols),):
            v = np.broadcast_to(v, (len(idx), len(cols)))
        if v.shape != (len(idx), len(cols)):
            raise ValueError(
                f"values must have shape ({len(idx)}, {len(cols)}) or ({len(cols)},) for "
                f"{len(idx)} rows and the neurons {list(names)}, got {np.shape(values)}"
            )
        if not np.all(np.isfinite(v)):
            raise ValueError("values contain NaN or inf")
        self.runner.o[np.ix_(idx, cols)] = v

    def _step(self, u: np.ndarray) -> np.ndarray:
        state = self.runner.step(u)
        o = state[:, self._out]
        o = o.copy() if isinstance(self._out, slice) else o
        if self.motor_stage is not None:
            return self.motor_stage(state, o)
        return o


def _unit_rows(x: np.ndarray, batch: int, names: Sequence[str], what: str) -> np.ndarray:
    """A (width,) or (batch, width) array of readings in [0, 1] as (batch, width) floats;
    ValueError for a wrong shape, NaN / inf or a value outside [0, 1] (naming the units)."""
    width = len(names)
    a = np.asarray(x, dtype=float)
    if a.shape == (width,):
        a = np.broadcast_to(a, (batch, width))
    if a.shape != (batch, width):
        raise ValueError(
            f"{what} must have shape ({width},) or ({batch}, {width}) in the order "
            f"{tuple(names)}, got {np.shape(x)}"
        )
    if not np.all(np.isfinite(a)):
        bad = [names[j] for j in np.unique(np.argwhere(~np.isfinite(a))[:, 1])]
        raise ValueError(f"{what} contain NaN or inf: {bad}")
    if np.any((a < 0.0) | (a > 1.0)):
        bad = [names[j] for j in np.unique(np.argwhere((a < 0.0) | (a > 1.0))[:, 1])]
        raise ValueError(f"{what} must lie in [0, 1]: {bad}")
    return a


class _ReflexInputs:
    """The extra input units of a network with reflexes, fed each step from outside: the foot
    contacts ``FC.<leg>`` (leg reflexes, backbone) and, in the locomotion network, the front
    IR ``IR_FR``, ``IR_FL`` (backbone). Each is held until the next one is given; a step
    before the first raises."""

    def __init__(self, net: CompiledNetwork, legs: int, parts: tuple[str, ...], ir: bool) -> None:
        self.contacts = contact_units(legs) if parts else ()
        self.front_ir = FRONT_IR if ir and "backbone" in parts else ()
        ix = net.index
        self._fc = np.array([ix[n] for n in self.contacts if n in ix], dtype=np.intp)
        self._fc_k = np.array([k for k, n in enumerate(self.contacts) if n in ix], dtype=np.intp)
        self._ir = np.array([ix[n] for n in self.front_ir if n in ix], dtype=np.intp)
        self._ir_k = np.array([k for k, n in enumerate(self.front_ir) if n in ix], dtype=np.intp)
        self.have_contacts = not self.contacts
        self.have_ir = not self.front_ir

    @property
    def names(self) -> tuple[str, ...]:
        return (*self.contacts, *self.front_ir)

    def set(self, u: np.ndarray, contacts: np.ndarray | None, front_ir: np.ndarray | None) -> None:
        batch = u.shape[0]
        if contacts is not None:
            if not self.contacts:
                raise ValueError("contacts= needs a network with reflexes (reflexes=...)")
            c = _unit_rows(contacts, batch, self.contacts, "foot contacts")
            u[:, self._fc] = c[:, self._fc_k]
            self.have_contacts = True
        if front_ir is not None:
            if not self.front_ir:
                raise ValueError("front_ir= needs a locomotion network with the backbone control")
            r = _unit_rows(front_ir, batch, self.front_ir, "front IR readings")
            u[:, self._ir] = r[:, self._ir_k]
            self.have_ir = True
        if not self.have_contacts:
            raise ValueError(
                f"the reflexes need the foot contacts: step(..., contacts=(batch, "
                f"{len(self.contacts)})), touch force / robot weight per leg, in [0, 1]"
            )
        if not self.have_ir:
            raise ValueError(
                "the backbone control needs the front IR readings: step(..., front_ir=(batch, "
                "2)), IR_FR and IR_FL in [0, 1]"
            )


class LocomotionController(_NetworkController):
    """The modular neural locomotion control (paper Sect. 3, Figs. 4, 26, 27).

    Driven by a Table 1 pattern (``pattern="forward"``) or by the inputs I1..I5 directly,
    and by the CPG modulation signal ``modulation`` (o_NP2 of Eqs. 5-7, in [0, 1]).
    Patterns and inputs may be given per individual. ``network`` runs an edited copy of
    ``build_network(legs)`` (structure evolution), or one such network per row; it must keep
    the motor neurons. Input units that an edit removed are skipped (nothing reads them).

    ``reflexes`` (False, True or a preset of :data:`~amos_gym.neural.network.REFLEX_PRESETS`)
    adds the leg reflexes and/or the backbone control; :meth:`step` then takes the foot
    contacts (``contacts=``, (batch, n_legs), touch force / robot weight in [0, 1]) and, with
    the backbone, the front IR readings (``front_ir=``, (batch, 2): IR_FR, IR_FL), and the
    outputs end with ``"BJ"``. With reflexes off (the default) nothing changes.

    ``ctr_reach`` (below, above) degrees: the CTr reach of the env the actions are for (its
    option ``ctr_reach``); the motor stage (:mod:`~amos_gym.neural.motor_stage`) keeps the
    paper gait's targets under that map and adds the leg reflexes' range shifts. None: the
    leg reflexes' :data:`~amos_gym.neural.motor_stage.REFLEX_REACH` with them, else (0, 0).
    """

    def __init__(
        self,
        legs: int = 6,
        params: ParamsLike = None,
        batch: int = 1,
        pattern: str | Sequence[str] | None = "forward",
        network: Network | Sequence[Network] | None = None,
        reflexes: ReflexesArg = False,
        ctr_reach: tuple[float, float] | None = None,
    ) -> None:
        leg_layout(legs)  # validates the leg count
        parts = reflex_parts(reflexes)
        net, motors = build_network(legs, sensor_driven=False, reflexes=reflexes)
        super().__init__(net if network is None else network, motors, params, batch)
        self._motor_stage(legs, parts, ctr_reach)
        self.legs = legs
        self.reflexes = parts
        self._u = np.zeros((self.batch, self.compiled.n_inputs))
        self._inputs = np.zeros((self.batch, len(INPUT_NAMES)))
        self._modulation = np.zeros(self.batch)
        self._reflex = _ReflexInputs(self.compiled, legs, parts, ir=True)
        cols = _input_columns(
            self.compiled, (*INPUT_NAMES, MODULATOR, *self._reflex.names), "LocomotionController"
        )
        cols = cols[: len(INPUT_NAMES) + 1]
        have = [(k, c) for k, c in enumerate(cols[:-1]) if c is not None]
        self._in_k = np.array([k for k, _ in have], dtype=np.intp)  # I1..I5 columns present
        self._in = np.array([c for _, c in have], dtype=np.intp)  # and their input units
        self._mod = cols[-1]
        if pattern is not None:
            self.set_pattern(pattern)

    @property
    def inputs(self) -> np.ndarray:
        """The current I1..I5, shape (batch, 5)."""
        return self._inputs.copy()

    def set_pattern(self, pattern: str | Sequence[str]) -> None:
        if isinstance(pattern, str):
            self.set_inputs(pattern_inputs(pattern))
            return
        names = list(pattern)
        if len(names) != self.batch:
            raise ValueError(f"got {len(names)} patterns for a batch of {self.batch}")
        self.set_inputs(np.stack([pattern_inputs(p) for p in names]))

    def set_inputs(self, inputs: np.ndarray) -> None:
        self._inputs[:] = check_inputs(inputs, self.batch)
        self._u[:, self._in] = self._inputs[:, self._in_k]

    def set_modulation(self, modulation: float | np.ndarray) -> None:
        m = np.broadcast_to(np.asarray(modulation, dtype=float), (self.batch,))
        if not np.all(np.isfinite(m)) or np.any((m < 0.0) | (m > 1.0)):
            raise ValueError(f"modulation (o_NP2) must be finite and in [0, 1], got {modulation}")
        self._modulation[:] = m
        if self._mod is not None:
            self._u[:, self._mod] = m

    def step(
        self,
        inputs: np.ndarray | None = None,
        *,
        pattern: str | Sequence[str] | None = None,
        modulation: float | np.ndarray | None = None,
        contacts: np.ndarray | None = None,
        front_ir: np.ndarray | None = None,
    ) -> np.ndarray:
        """One control step (1 / CONTROL_HZ); returns the motor outputs (batch, n_motors).

        With reflexes: ``contacts`` (batch, n_legs) and, with the backbone, ``front_ir``
        (batch, 2), each held until the next is given (see the class docstring)."""
        if pattern is not None:
            self.set_pattern(pattern)
        if inputs is not None:
            self.set_inputs(inputs)
        if modulation is not None:
            self.set_modulation(modulation)
        if self.reflexes or contacts is not None or front_ir is not None:
            self._reflex.set(self._u, contacts, front_ir)
        return self._step(self._u)


def _input_columns(net: CompiledNetwork, names: Sequence[str], who: str) -> list[int | None]:
    """Input-unit index of each name (None: not in the network); other input units and
    non-input neurons of those names are errors, since the controller could not drive them."""
    inputs = set(net.input_names)
    extra = sorted(inputs - set(names))
    if extra:
        raise ValueError(f"{who} cannot drive the network's input units {extra}")
    for n in names:
        if n in net.index and n not in inputs:
            raise ValueError(
                f"{who}: neuron {n!r} must be an input unit, it is {net.transfers[net.index[n]]!r}"
            )
    return [net.index[n] if n in inputs else None for n in names]


#: The preprocessing signals of :meth:`SensorDrivenController.preprocessing` (Fig. 28).
PREPROCESSING_SIGNALS = (
    "NP1",
    "NP2",
    "NP3.L2",
    "NP3.R2",
    "NP3",
    "NP4.I1",
    "NP4.I2",
    "NP4.o1",
    "NP4.o2",
    *INPUT_NAMES,
)


class SensorDrivenController(_NetworkController):
    """The sensor-driven neural control (paper Sects. 5-6, Fig. 28).

    Sensor readings (all in [0, 1], :data:`SENSOR_NAMES`) pass through NP1..NP4, whose
    outputs set I1..I5 and the CPG modulation. ``step`` takes an array of shape (8,) or
    (batch, 8) in the order of ``SENSOR_NAMES``, or a mapping from those names to values.
    ``network`` runs an edited copy of ``build_network(legs, sensor_driven=True)``, or one
    such network per row; sensor units that an edit removed are skipped.

    ``reflexes`` (False, True or a preset of :data:`~amos_gym.neural.network.REFLEX_PRESETS`)
    adds the leg reflexes and/or the backbone control (which reads IR_FR, IR_FL from the
    sensors); :meth:`step` then also takes ``contacts`` (batch, n_legs), touch force / robot
    weight in [0, 1], and with the backbone the outputs end with ``"BJ"``. ``ctr_reach``: as
    for :class:`LocomotionController`.
    """

    sensor_names = SENSOR_NAMES

    def __init__(
        self,
        legs: int = 6,
        params: ParamsLike = None,
        batch: int = 1,
        network: Network | Sequence[Network] | None = None,
        reflexes: ReflexesArg = False,
        ctr_reach: tuple[float, float] | None = None,
    ) -> None:
        leg_layout(legs)
        parts = reflex_parts(reflexes)
        net, motors = build_network(legs, sensor_driven=True, reflexes=reflexes)
        super().__init__(net if network is None else network, motors, params, batch)
        self._motor_stage(legs, parts, ctr_reach)
        self.legs = legs
        self.reflexes = parts
        self._reflex = _ReflexInputs(self.compiled, legs, parts, ir=False)
        names = (*SENSOR_NAMES, *self._reflex.names)
        cols = _input_columns(self.compiled, names, "SensorDrivenController")[: len(SENSOR_NAMES)]
        self._u = np.zeros((self.batch, self.compiled.n_inputs))
        self._in = np.array([c for c in cols if c is not None], dtype=np.intp)
        self._sel = np.array([k for k, c in enumerate(cols) if c is not None], dtype=np.intp)
        # the usual case: the sensor vector is the input block itself
        self._direct = self.compiled.n_inputs == len(SENSOR_NAMES) and np.array_equal(
            self._in, np.arange(len(SENSOR_NAMES))
        )

    def _sensor_array(self, sensors: np.ndarray | Mapping[str, float | np.ndarray]) -> np.ndarray:
        if isinstance(sensors, Mapping):
            unknown = set(sensors) - set(SENSOR_NAMES)
            missing = set(SENSOR_NAMES) - set(sensors)
            if unknown or missing:
                raise ValueError(
                    f"sensor mapping: unknown {sorted(unknown)}, missing {sorted(missing)}; "
                    f"expected {SENSOR_NAMES}"
                )
            shape = (self.batch,)
            cols = [np.broadcast_to(np.asarray(sensors[n], float), shape) for n in SENSOR_NAMES]
            x = np.stack(cols, axis=1)
        else:
            x = np.asarray(sensors, dtype=float)
            if x.shape == (len(SENSOR_NAMES),):
                x = np.broadcast_to(x, (self.batch, len(SENSOR_NAMES)))
            if x.shape != (self.batch, len(SENSOR_NAMES)):
                raise ValueError(
                    f"sensors must have shape ({len(SENSOR_NAMES)},) or "
                    f"({self.batch}, {len(SENSOR_NAMES)}) in the order {SENSOR_NAMES}, "
                    f"got {x.shape}"
                )
        lo, hi = _MIN(x, axis=None), _MAX(x, axis=None)  # (the ufuncs: cheaper than x.min())
        if not (0.0 <= lo and hi <= 1.0):  # also false for NaN
            finite = np.isfinite(x)
            if not finite.all():
                bad = [SENSOR_NAMES[j] for j in np.unique(np.argwhere(~finite)[:, 1])]
                raise ValueError(f"sensor readings contain NaN or inf: {bad}")
            bad = [SENSOR_NAMES[j] for j in np.unique(np.argwhere((x < 0) | (x > 1))[:, 1])]
            raise ValueError(f"sensor readings must lie in [0, 1]: {bad}")
        return x

    def step(
        self,
        sensors: np.ndarray | Mapping[str, float | np.ndarray],
        contacts: np.ndarray | None = None,
    ) -> np.ndarray:
        """One control step (1 / CONTROL_HZ) from the sensor readings (and, with reflexes, the
        foot contacts, held until the next are given); returns (batch, n_motors)."""
        x = self._sensor_array(sensors)
        if self._direct and contacts is None:
            return self._step(x)
        if self.reflexes or contacts is not None:
            self._reflex.set(self._u, contacts, None)
        self._u[:, self._in] = x[:, self._sel]
        return self._step(self._u)

    def preprocessing(self) -> dict[str, np.ndarray]:
        """The current preprocessing outputs and inputs I1..I5 that the network has (all of
        :data:`PREPROCESSING_SIGNALS` unless a structure edit removed some), each (batch,)."""
        o, ix = self.runner.o, self.compiled.index
        return {k: o[:, ix[k]].copy() for k in PREPROCESSING_SIGNALS if k in ix}
