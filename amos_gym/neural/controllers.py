"""Network-level controllers: the locomotion network and the sensor-driven network.

Both step a batch of individuals at once (batch axis first) and return the motor-neuron
outputs of shape ``(batch, n_motors)`` in the order of :func:`amos_gym.neural.legs.motor_names`
(``TR1, CR1, FR1, ..., TL1, CL1, FL1, ...``). They know nothing of robots or environments.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from amos_gym.neural.graph import CompiledNetwork, Network
from amos_gym.neural.legs import leg_layout
from amos_gym.neural.network import MODULATOR, build_network
from amos_gym.neural.params import ParameterSet
from amos_gym.neural.patterns import INPUT_NAMES, check_inputs, pattern_inputs
from amos_gym.neural.preprocessing import SENSOR_NAMES
from amos_gym.neural.runner import NetworkRunner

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


class _NetworkController:
    def __init__(self, net: Network, motors: tuple[str, ...], params: ParamsLike, batch: int):
        if not isinstance(batch, int | np.integer) or batch < 1:
            raise ValueError(f"batch must be a positive integer, got {batch!r}")
        self.batch = int(batch)
        self.network = net
        self.params, values = _param_rows(params, self.batch)
        self.compiled: CompiledNetwork = net.compile(self.params.names, motors)
        self.runner = NetworkRunner(self.compiled, values, self.batch)
        self.motor_names = motors
        self.n_motors = len(motors)
        self._out = self.compiled.output_index
        self._cpg = [self.compiled.index["H1"], self.compiled.index["H2"]]

    def reset(self, seed: int | None = None) -> None:
        """Back to the resting state; with a seed, the CPG starts at a seeded random point
        (uniform in [-0.2, 0.2] per individual), so that episodes differ reproducibly."""
        self.runner.reset()
        if seed is not None:
            rng = np.random.default_rng(seed)
            self.runner.o[:, self._cpg] = rng.uniform(-0.2, 0.2, (self.batch, 2))

    def reset_rows(self, rows: np.ndarray) -> None:
        """Reset only the individuals selected by ``rows`` (e.g. envs whose episode ended)."""
        self.runner.reset_rows(rows)

    def signal(self, name: str) -> np.ndarray:
        """The current output of a named neuron (e.g. ``"H13"``, ``"NP4.o1"``), shape (batch,)."""
        try:
            return self.runner.o[:, self.compiled.index[name]].copy()
        except KeyError:
            raise KeyError(f"no neuron {name!r} in this network") from None

    def _step(self, u: np.ndarray) -> np.ndarray:
        return self.runner.step(u)[:, self._out]


class LocomotionController(_NetworkController):
    """The modular neural locomotion control (paper Sect. 3, Figs. 4, 26, 27).

    Driven by a Table 1 pattern (``pattern="forward"``) or by the inputs I1..I5 directly,
    and by the CPG modulation signal ``modulation`` (o_NP2 of Eqs. 5-7, in [0, 1]).
    Patterns and inputs may be given per individual. ``network`` runs an edited copy of
    ``build_network(legs)`` (structure evolution); it must keep the motor neurons.
    """

    def __init__(
        self,
        legs: int = 6,
        params: ParamsLike = None,
        batch: int = 1,
        pattern: str | Sequence[str] | None = "forward",
        network: Network | None = None,
    ) -> None:
        leg_layout(legs)  # validates the leg count
        net, motors = build_network(legs, sensor_driven=False)
        super().__init__(network or net, motors, params, batch)
        self.legs = legs
        self._u = np.zeros((self.batch, self.compiled.n_inputs))
        self._in = [self.compiled.index[n] for n in INPUT_NAMES]
        self._mod = self.compiled.index[MODULATOR]
        if pattern is not None:
            self.set_pattern(pattern)

    @property
    def inputs(self) -> np.ndarray:
        """The current I1..I5, shape (batch, 5)."""
        return self._u[:, self._in].copy()

    def set_pattern(self, pattern: str | Sequence[str]) -> None:
        if isinstance(pattern, str):
            self.set_inputs(pattern_inputs(pattern))
            return
        names = list(pattern)
        if len(names) != self.batch:
            raise ValueError(f"got {len(names)} patterns for a batch of {self.batch}")
        self.set_inputs(np.stack([pattern_inputs(p) for p in names]))

    def set_inputs(self, inputs: np.ndarray) -> None:
        self._u[:, self._in] = check_inputs(inputs, self.batch)

    def set_modulation(self, modulation: float | np.ndarray) -> None:
        m = np.broadcast_to(np.asarray(modulation, dtype=float), (self.batch,))
        if not np.all(np.isfinite(m)) or np.any((m < 0.0) | (m > 1.0)):
            raise ValueError(f"modulation (o_NP2) must be finite and in [0, 1], got {modulation}")
        self._u[:, self._mod] = m

    def step(
        self,
        inputs: np.ndarray | None = None,
        *,
        pattern: str | Sequence[str] | None = None,
        modulation: float | np.ndarray | None = None,
    ) -> np.ndarray:
        """One 25 Hz update; returns the motor outputs (batch, n_motors) in [-1, 1]."""
        if pattern is not None:
            self.set_pattern(pattern)
        if inputs is not None:
            self.set_inputs(inputs)
        if modulation is not None:
            self.set_modulation(modulation)
        return self._step(self._u)


class SensorDrivenController(_NetworkController):
    """The sensor-driven neural control (paper Sects. 5-6, Fig. 28).

    Sensor readings (all in [0, 1], :data:`SENSOR_NAMES`) pass through NP1..NP4, whose
    outputs set I1..I5 and the CPG modulation. ``step`` takes an array of shape (8,) or
    (batch, 8) in the order of ``SENSOR_NAMES``, or a mapping from those names to values.
    ``network`` runs an edited copy of ``build_network(legs, sensor_driven=True)``.
    """

    sensor_names = SENSOR_NAMES

    def __init__(
        self,
        legs: int = 6,
        params: ParamsLike = None,
        batch: int = 1,
        network: Network | None = None,
    ) -> None:
        leg_layout(legs)
        net, motors = build_network(legs, sensor_driven=True)
        super().__init__(network or net, motors, params, batch)
        self.legs = legs
        self._u = np.zeros((self.batch, self.compiled.n_inputs))
        self._in = np.array([self.compiled.index[n] for n in SENSOR_NAMES])
        if self.compiled.n_inputs != len(SENSOR_NAMES):
            raise RuntimeError("sensor-driven network has unexpected input units")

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
        if not (0.0 <= x.min() and x.max() <= 1.0):  # also false for NaN
            finite = np.isfinite(x)
            if not finite.all():
                bad = [SENSOR_NAMES[j] for j in np.unique(np.argwhere(~finite)[:, 1])]
                raise ValueError(f"sensor readings contain NaN or inf: {bad}")
            bad = [SENSOR_NAMES[j] for j in np.unique(np.argwhere((x < 0) | (x > 1))[:, 1])]
            raise ValueError(f"sensor readings must lie in [0, 1]: {bad}")
        return x

    def step(self, sensors: np.ndarray | Mapping[str, float | np.ndarray]) -> np.ndarray:
        """One 25 Hz update from the sensor readings; returns (batch, n_motors)."""
        self._u[:, self._in] = self._sensor_array(sensors)
        return self._step(self._u)

    def preprocessing(self) -> dict[str, np.ndarray]:
        """The current preprocessing outputs and inputs I1..I5, each of shape (batch,)."""
        keys = ("NP1", "NP2", "NP3.L2", "NP3.R2", "NP3", "NP4.I1", "NP4.I2", "NP4.o1", "NP4.o2")
        return {k: self.signal(k) for k in (*keys, *INPUT_NAMES)}
