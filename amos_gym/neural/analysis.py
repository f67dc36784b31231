"""Signal analysis for the module-level claims: period, phase lead, hysteresis sweeps."""

from __future__ import annotations

import numpy as np

from amos_gym.contract import CONTROL_HZ
from amos_gym.neural.graph import Network
from amos_gym.neural.params import ParameterSet
from amos_gym.neural.runner import NetworkRunner


def period(x: np.ndarray) -> float:
    """Mean period (in steps) from the upward zero crossings of a zero-mean-ised signal."""
    x = np.asarray(x, dtype=float) - np.mean(x)
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    if len(up) < 2:
        return float("inf")
    # sub-step crossing times by linear interpolation
    t = up + (-x[up]) / (x[up + 1] - x[up])
    return float(np.mean(np.diff(t)))


def phase_lead(a: np.ndarray, b: np.ndarray) -> float:
    """Phase by which ``a`` leads ``b`` at b's dominant frequency, in (-pi, pi]."""
    a = np.asarray(a, float) - np.mean(a)
    b = np.asarray(b, float) - np.mean(b)
    w = np.hanning(len(a))
    fa, fb = np.fft.rfft(a * w), np.fft.rfft(b * w)
    k = int(np.argmax(np.abs(fb[1:]))) + 1
    return float(np.angle(fa[k] / fb[k]))


def frequency_hz(x: np.ndarray, rate_hz: float = CONTROL_HZ) -> float:
    """Frequency (Hz) of a signal sampled once per control step."""
    return rate_hz / period(x)


def hysteresis_sweep(
    build,
    source: str,
    unit: str,
    params: ParameterSet | None = None,
    steps: int = 5000,
    points: int = 501,
) -> dict[str, np.ndarray]:
    """Quasi-static up-and-down sweep of an input in [0, 1].

    ``build(net)`` adds the unit under test to a network that has the input unit ``source``.
    Each of ``points`` input values is held for ``steps // points`` steps (at least 10), so
    the neuron settles at every value. Returns the input and the settled output for the up
    and the down half-sweep, and the switching points (output crossing 0.5 for logistic,
    0 for tanh units).
    """
    params = params or ParameterSet()
    net = Network()
    net.add_neuron(source, "input")
    build(net)
    c = net.compile(params.names, [unit])
    r = NetworkRunner(c, params.values)
    hold = max(10, steps // points)
    v_up = np.linspace(0.0, 1.0, points)
    out = {}
    u = np.zeros((1, c.n_inputs))
    k = c.index[unit]
    level = 0.5 if c.transfers[k] == "sigmoid" else 0.0
    for name, vs in (("up", v_up), ("down", v_up[::-1])):
        ys = np.empty(points)
        for i, v in enumerate(vs):
            u[0, c.index[source]] = v
            for _ in range(hold):
                o = r.step(u)
            ys[i] = o[0, k]
        out[f"v_{name}"], out[f"o_{name}"] = vs, ys
    on = np.flatnonzero(out["o_up"] > level)
    off = np.flatnonzero(out["o_down"] < level)
    out["switch_on"] = np.array(out["v_up"][on[0]] if len(on) else np.nan)
    out["switch_off"] = np.array(out["v_down"][off[0]] if len(off) else np.nan)
    return out
