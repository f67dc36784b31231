"""The data behind the module figures (paper Figs. 7-10, 18e-f, 20c), computed from the network.

Every function here steps the implementation in :mod:`amos_gym.neural` and returns plain
NumPy arrays and floats; :mod:`amos_gym.figures.neural` draws them. Time is in update steps
of the network, :data:`~amos_gym.contract.CONTROL_HZ` per second.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from amos_gym.contract import CONTROL_HZ
from amos_gym.neural import (
    SENSOR_NAMES,
    CompiledNetwork,
    LocomotionController,
    Network,
    NetworkRunner,
    ParameterSet,
    SensorDrivenController,
)
from amos_gym.neural.analysis import hysteresis_sweep, period, phase_lead
from amos_gym.neural.cpg import add_cpg
from amos_gym.neural.np3_train import XNOR_X
from amos_gym.neural.preprocessing import add_np1, add_np2, add_np4
from amos_gym.neural.vrn import add_vrn

SET_NAMES = tuple("ABCDEFGHIJK")  # the weight sets of Fig. 7
SEGMENT = 50  # Fig. 7: the weights change every 50 time steps
WEIGHTS = ("cpg.w11", "cpg.w22", "cpg.w12", "cpg.w21")
#: Fig. 7 end points: A is the base set of Sect. 3.1, K is Eqs. 5-7 at o_NP2 = 1
SET_A = (1.5, 1.5, 0.4, -0.4)
SET_K = (2.0, 2.0, 1.4, -1.4)


def _run_controller(
    ctrl: LocomotionController,
    steps: int,
    signals: tuple[str, ...],
    skip: int = 0,
    modulation: float | np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """Step ``ctrl``; return each named signal as an array (steps, batch) after ``skip``."""
    out: dict[str, list[np.ndarray]] = {k: [] for k in signals}
    for t in range(skip + steps):
        ctrl.step(modulation=modulation)
        if t >= skip:
            for k in signals:
                out[k].append(ctrl.signal(k))
    return {k: np.array(v) for k, v in out.items()}


def dominant_frequency(x: np.ndarray, rate_hz: float = CONTROL_HZ, pad: int = 8192) -> float:
    """Peak of the Hann-windowed, zero-padded amplitude spectrum, in Hz (0 for a flat or
    too short signal). The project's one FFT frequency estimate."""
    x = np.asarray(x, float) - np.mean(x)
    if len(x) < 8 or x.std() < 1e-3:
        return 0.0
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x)), n=pad))
    k = int(np.argmax(spec[1:])) + 1
    return float(k * rate_hz / pad)


def amplitude_spectrum(
    x: np.ndarray, rate_hz: float = CONTROL_HZ, pad: int = 4096
) -> tuple[np.ndarray, np.ndarray]:
    """(frequencies in Hz, Hann-windowed amplitude spectrum of the mean-free signal)."""
    x = np.asarray(x, float) - np.mean(x)
    w = np.hanning(len(x))
    spec = np.abs(np.fft.rfft(x * w, n=pad)) * 2.0 / w.sum()
    return np.fft.rfftfreq(pad, 1.0 / rate_hz), spec


# -- Fig. 7: frequency sweep A..K and Eqs. 5-7 --------------------------------------------
def weight_sets(n: int = len(SET_NAMES)) -> np.ndarray:
    """The weight sets A..K, shape (n, 4) = (W11, W22, W12, W21), linear from A to K.

    They coincide with Eqs. 5-7 at o_NP2 = 0, 0.1, ..., 1.0.
    """
    s = np.linspace(0.0, 1.0, n)[:, None]
    return np.asarray(SET_A) + s * (np.asarray(SET_K) - np.asarray(SET_A))


def _cpg_network() -> tuple[ParameterSet, CompiledNetwork]:
    ps = ParameterSet()
    net = Network()
    add_cpg(net)
    return ps, net.compile(ps.names, ["H1", "H2"])


@dataclass
class FrequencySweep:
    """Fig. 7: the weight sweep A..K and the frequency against o_NP2 (Eqs. 5-7)."""

    t: np.ndarray  # (T,) time steps of the sweep
    weights: np.ndarray  # (T, 4): W11, W22, W12, W21 in force at each step
    h1: np.ndarray  # (T,) H1 during the sweep
    h2: np.ndarray  # (T,)
    sets: np.ndarray  # (11, 4) the weight sets A..K
    set_freq_hz: np.ndarray  # (11,) steady-state frequency of each set
    set_period: np.ndarray  # (11,) steady-state period in steps
    set_amplitude: np.ndarray  # (11,) steady-state max |H1|
    spec_freq: np.ndarray  # (F,) frequency axis of the spectra, Hz
    set_spectra: np.ndarray  # (11, F) steady-state amplitude spectrum of H1 for each set
    sweep_spectrum: np.ndarray  # (F,) spectrum of H1 over the whole sweep
    o_np2: np.ndarray  # (M,) modulation values
    mod_freq_hz: np.ndarray  # (M,) frequency of H1 under Eqs. 5-7 (LocomotionController)


def cpg_weight_sweep(segment: int = SEGMENT, lead_in: int = 100) -> dict[str, np.ndarray]:
    """Step a CPG-only network (H1, H2) through the weight sets A..K, ``segment`` steps each.

    The weights are edited in a :class:`ParameterSet` per segment and the network is
    recompiled; the runner state carries over, so the trajectory is continuous. ``lead_in``
    steps with set A come first (the oscillation grows from the initial 0.1); they are not
    returned. Returns ``t``, ``weights`` (T, 4), ``h1``, ``h2``.
    """
    ps, c = _cpg_network()
    sets = weight_sets()
    state = None
    ws, h1, h2 = [], [], []
    u = np.zeros((1, c.n_inputs))
    schedule = [(sets[0], lead_in)] + [(w, segment) for w in sets]
    for w, n in schedule:
        p = ps.copy()
        for name, v in zip(WEIGHTS, w, strict=True):
            p[name] = v
        r = NetworkRunner(c, p.values)
        if state is not None:
            r.reset(state)
        for _ in range(n):
            o = r.step(u)
            ws.append(w)
            h1.append(o[0, c.index["H1"]])
            h2.append(o[0, c.index["H2"]])
        state = r.o.copy()
    k = lead_in
    return {
        "t": np.arange(len(h1) - k),
        "weights": np.array(ws[k:]),
        "h1": np.array(h1[k:]),
        "h2": np.array(h2[k:]),
    }


def modulated_sweep(segment: int = SEGMENT, lead_in: int = 100) -> np.ndarray:
    """H1 of the full LocomotionController with o_NP2 = 0, 0.1, ..., 1 per segment (Eqs. 5-7).

    The same schedule as :func:`cpg_weight_sweep`; the two agree to rounding.
    """
    ctrl = LocomotionController(6)
    levels = [0.0] * lead_in + [m for m in np.linspace(0, 1, 11) for _ in range(segment)]
    h1 = []
    for m in levels:
        ctrl.step(modulation=m)
        h1.append(ctrl.signal("H1")[0])
    return np.array(h1[lead_in:])


def frequency_vs_modulation(
    o_np2: np.ndarray | None = None, steps: int = 512, skip: int = 200
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Steady-state H1 of the LocomotionController for each o_NP2 (a batch, one per value).

    Returns (o_NP2, H1 traces (steps, M), periods in steps (M,)).
    """
    m = np.linspace(0.0, 1.0, 21) if o_np2 is None else np.asarray(o_np2, float)
    ctrl = LocomotionController(6, batch=len(m))
    h1 = _run_controller(ctrl, steps, ("H1",), skip=skip, modulation=m)["H1"]
    periods = np.array([period(h1[:, j]) for j in range(len(m))])
    return m, h1, periods


def fig07_data(segment: int = SEGMENT) -> FrequencySweep:
    """Everything Fig. 7 draws: the A..K sweep, per-set spectra and frequency vs o_NP2."""
    sweep = cpg_weight_sweep(segment)
    sets = weight_sets()
    # steady state of each set: A..K are Eqs. 5-7 at o_NP2 = 0, 0.1, ..., 1.0
    _, h1_sets, per_sets = frequency_vs_modulation(np.linspace(0.0, 1.0, len(sets)))
    f, _ = amplitude_spectrum(h1_sets[:, 0])
    spectra = np.stack([amplitude_spectrum(h1_sets[:, j])[1] for j in range(len(sets))])
    m, _, per_mod = frequency_vs_modulation()
    return FrequencySweep(
        t=sweep["t"],
        weights=sweep["weights"],
        h1=sweep["h1"],
        h2=sweep["h2"],
        sets=sets,
        set_freq_hz=CONTROL_HZ / per_sets,
        set_period=per_sets,
        set_amplitude=np.abs(h1_sets).max(axis=0),
        spec_freq=f,
        set_spectra=spectra,
        sweep_spectrum=amplitude_spectrum(sweep["h1"])[1],
        o_np2=m,
        mod_freq_hz=CONTROL_HZ / per_mod,
    )


# -- Fig. 8: the CPG outputs and the quasi-periodic attractor -----------------------------
def cpg_outputs(steps: int = 640, skip: int = 0) -> dict[str, np.ndarray | float]:
    """Fig. 8: H1, H2 of the base CPG (Sect. 3.1) from the start; period, frequency, lead.

    The period and the phase lead of H2 over H1 are measured after a 100-step transient.
    """
    s = _run_controller(LocomotionController(6), steps, ("H1", "H2"), skip=skip)
    h1, h2 = s["H1"][:, 0], s["H2"][:, 0]
    per = period(h1[100:])
    return {
        "t": np.arange(skip, skip + steps),
        "h1": h1,
        "h2": h2,
        "period": per,
        "freq_hz": CONTROL_HZ / per,
        "lead_rad": phase_lead(h2[100:], h1[100:]),
        "amplitude": float(np.abs(h1[100:]).max()),
    }


# -- Fig. 9: the VRN ----------------------------------------------------------------------
def vrn_outputs(y: tuple[float, ...] = (1.0, -1.0), steps: int = 200, skip: int = 100) -> dict:
    """Fig. 9b: VRN_L.out driven by the periodic x (from H14) for each y = I4 (I5 = I4)."""
    ctrl = LocomotionController(6, batch=len(y), pattern=None)
    rows = np.array([[0.0, 1.0, 1.0, v, v] for v in y])
    ctrl.set_inputs(rows)
    s = _run_controller(ctrl, steps, ("VRN_L.x", "VRN_L.y", "VRN_L.out"), skip=skip)
    return {"t": np.arange(steps), "y": np.asarray(y), "x": s["VRN_L.x"], "out": s["VRN_L.out"]}


def vrn_amplitude(y: np.ndarray | None = None, steps: int = 160, skip: int = 100) -> dict:
    """Peak-to-peak of VRN_L.out and of the TC motor TL1 against y = I4 = I5 (graded steering).

    Uses the forward settings I2 = I3 = 1 (Table 1) with I4 = I5 = y.
    """
    y = np.linspace(-1.0, 1.0, 41) if y is None else np.asarray(y, float)
    ctrl = LocomotionController(6, batch=len(y), pattern=None)
    ctrl.set_inputs(np.stack([np.zeros_like(y), np.ones_like(y), np.ones_like(y), y, y], 1))
    tl1 = ctrl.motor_names.index("TL1")
    out, tc = [], []
    for t in range(skip + steps):
        m = ctrl.step()
        if t >= skip:
            out.append(ctrl.signal("VRN_L.out"))
            tc.append(m[:, tl1].copy())
    return {"y": y, "vrn_ptp": np.ptp(out, axis=0), "tc_ptp": np.ptp(tc, axis=0)}


def vrn_amplitude_ratio(level: float = 0.3) -> dict[str, float]:
    """Amplitude at |y| = ``level`` over that at |y| = 1, for the VRN output and TL1."""
    a = vrn_amplitude(np.array([-1.0, -level]))
    return {
        "vrn": float(a["vrn_ptp"][1] / a["vrn_ptp"][0]),
        "tc": float(a["tc_ptp"][1] / a["tc_ptp"][0]),
    }


def vrn_surface(n: int = 41, settle: int = 5) -> dict[str, np.ndarray]:
    """Fig. 9: the static VRN output over input X (the periodic signal) and Y (I4), a grid.

    A small network with input units X, Y and one VRN (x = tanh(1.75 X), y = Y).
    """
    ps = ParameterSet()
    net = Network()
    net.add_neuron("X", "input")
    net.add_neuron("Y", "input")
    add_vrn(net, "L", x_src="X", y_src="Y")
    c = net.compile(ps.names, ["VRN_L.out"])
    v = np.linspace(-1.0, 1.0, n)
    xx, yy = np.meshgrid(v, v)
    r = NetworkRunner(c, ps.values, batch=xx.size)
    u = np.zeros((xx.size, c.n_inputs))
    u[:, c.index["X"]] = xx.ravel()
    u[:, c.index["Y"]] = yy.ravel()
    for _ in range(settle):
        o = r.step(u)
    return {"x": xx, "y": yy, "out": o[:, c.index["VRN_L.out"]].reshape(xx.shape).copy()}


# -- Fig. 10: the PSN ---------------------------------------------------------------------
def psn_outputs(steps: int = 200, skip: int = 100) -> dict:
    """Fig. 10b-c: H13, H14 (and H1, H2) for I3 = 0 and I3 = 1; leads of H13 over H14."""
    ctrl = LocomotionController(6, batch=2, pattern=None)
    ctrl.set_inputs(np.array([[0, 0, 0.0, 0, 0], [0, 0, 1.0, 0, 0]]))
    s = _run_controller(ctrl, steps + 440, ("H1", "H2", "H13", "H14"), skip=skip)
    lead = [phase_lead(s["H13"][:, j], s["H14"][:, j]) for j in range(2)]
    return {
        "t": np.arange(steps),
        "i3": np.array([0.0, 1.0]),
        **{k: v[:steps] for k, v in s.items()},
        "lead_h13_h14": np.array(lead),
    }


# -- Figs. 18e-f: NP1 and NP2 hysteresis --------------------------------------------------
def np_hysteresis(steps: int = 20_000, points: int = 1001) -> dict[str, dict[str, np.ndarray]]:
    """Figs. 18e-f: quasi-static up/down sweeps of NP1 (UD) and NP2 (IR_RP), Eqs. 3-4."""
    return {
        "NP1": hysteresis_sweep(add_np1, "UD", "NP1", steps=steps, points=points),
        "NP2": hysteresis_sweep(add_np2, "IR_RP", "NP2", steps=steps, points=points),
    }


# -- Fig. 20c: NP4 hysteresis domains -----------------------------------------------------
def np4_hysteresis(
    i1_values: tuple[float, ...] = (-1.0, -0.5, 0.0, 0.5, 1.0),
    points: int = 401,
    hold: int = 20,
    settle: int = 100,
) -> dict[str, np.ndarray]:
    """Fig. 20c: o2_NP4 against I2_NP4 for fixed I1_NP4, quasi-static up and down sweeps.

    A network of the four front IR input units and NP4. Both left sensors read
    (I1 + 1) / 2 and both right sensors the same value r, so I2_NP4 = 2 r - 1. Each fixed
    I1 is one individual of a batch; the network first settles at I2 = -1 (no obstacle on
    the right). Returns I2 (points,), o1/o2 for the up and the down sweep (points, n_I1),
    and the switching points of o2 (crossing 0) for each I1 (NaN where it does not switch).
    """
    ps = ParameterSet()
    net = Network()
    names = ("IR_FL", "IR_L1", "IR_FR", "IR_R1")
    for s in names:
        net.add_neuron(s, "input")
    add_np4(net)
    c = net.compile(ps.names, ["NP4.o1", "NP4.o2"])
    i1 = np.asarray(i1_values, float)
    r = NetworkRunner(c, ps.values, batch=len(i1))
    u = np.zeros((len(i1), c.n_inputs))
    left, right = [c.index[s] for s in names[:2]], [c.index[s] for s in names[2:]]
    u[:, left] = ((i1 + 1.0) / 2.0)[:, None]
    k1, k2 = c.index["NP4.o1"], c.index["NP4.o2"]
    reading = np.linspace(0.0, 1.0, points)

    def sweep(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        o1, o2 = [], []
        for v in values:
            u[:, right] = v
            for _ in range(hold):
                o = r.step(u)
            o1.append(o[:, k1].copy())
            o2.append(o[:, k2].copy())
        return np.array(o1), np.array(o2)

    u[:, right] = 0.0
    for _ in range(settle):
        r.step(u)
    o1_up, o2_up = sweep(reading)
    o1_dn, o2_dn = sweep(reading[::-1])
    i2 = 2.0 * reading - 1.0

    def first(mask: np.ndarray, axis_values: np.ndarray) -> np.ndarray:
        idx = np.argmax(mask, axis=0)
        return np.where(mask.any(axis=0), axis_values[idx], np.nan)

    return {
        "i1": i1,
        "i2": i2,
        "o1_up": o1_up,
        "o2_up": o2_up,
        "o1_down": o1_dn[::-1],
        "o2_down": o2_dn[::-1],
        "switch_on": first(o2_up > 0.0, i2),
        "switch_off": first(o2_dn < 0.0, i2[::-1]),
    }


# -- NP3 truth table (Table 2) and the key numbers ----------------------------------------
def np3_truth_table(steps: int = 60) -> np.ndarray:
    """Table 2 in the sensor-driven network: rows (IR_L2, IR_R2, o_NP3) after ``steps``."""
    ctrl = SensorDrivenController(6, batch=len(XNOR_X))
    s = np.zeros((len(XNOR_X), len(SENSOR_NAMES)))
    s[:, SENSOR_NAMES.index("IR_L2")] = XNOR_X[:, 0]
    s[:, SENSOR_NAMES.index("IR_R2")] = XNOR_X[:, 1]
    for _ in range(steps):
        ctrl.step(s)
    return np.column_stack([XNOR_X, ctrl.signal("NP3")])


def key_numbers() -> dict[str, float]:
    """The module-level numbers the paper states (Sects. 3.1-3.3, 6.1), measured here."""
    cpg = cpg_outputs()
    _, _, per = frequency_vs_modulation(np.array([0.0, 1.0]))
    vrn = vrn_amplitude_ratio(0.3)
    hyst = np_hysteresis()
    psn = psn_outputs()
    return {
        "cpg_period_steps": float(cpg["period"]),
        "cpg_freq_hz": float(cpg["freq_hz"]),
        "h2_lead_rad": float(cpg["lead_rad"]),
        "escape_freq_hz": float(CONTROL_HZ / per[1]),
        "escape_freq_ratio": float(per[0] / per[1]),
        "vrn_ratio_y0.3": vrn["vrn"],
        "tc_ratio_y0.3": vrn["tc"],
        "psn_lead_i3_0_rad": float(psn["lead_h13_h14"][0]),
        "psn_lead_i3_1_rad": float(psn["lead_h13_h14"][1]),
        "np1_switch_on": float(hyst["NP1"]["switch_on"]),
        "np1_switch_off": float(hyst["NP1"]["switch_off"]),
        "np2_switch_on": float(hyst["NP2"]["switch_on"]),
        "np2_switch_off": float(hyst["NP2"]["switch_off"]),
    }
