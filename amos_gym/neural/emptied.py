"""Modules emptied to their outputs: the start networks of structure evolution (ENS3).

:func:`empty_modules` keeps only a module's outputs (the neurons that feed another module,
e.g. ``NP4.o1 -> I5``), without inputs, so that evolution grows the module from nothing;
:func:`resting_outputs` gives the outputs that the paper's sensor-driven network holds with
nothing sensed, which an emptied module may keep as its biases so that the robot still walks.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from amos_gym.neural.graph import Network

__all__ = ["empty_modules", "module_outputs", "resting_outputs"]


def empty_modules(
    net: Network, modules: Iterable[str], outputs: Mapping[str, float] | None = None
) -> Network:
    """A copy of ``net`` whose ``modules`` keep only their outputs: the neurons that feed a
    neuron of another module (e.g. NP4.o1 -> I5), with no incoming synapses and bias 0, or,
    with ``outputs`` (name -> value, e.g. :func:`resting_outputs`), the bias whose output is that
    value; every other neuron of those modules goes. ENS3 then grows the modules from
    nothing."""
    modules = [modules] if isinstance(modules, str) else list(modules)
    out = net.copy()
    inside = {n.name for n in out.neurons.values() if n.module in modules}
    keep = {s.pre for s in out.synapses.values() if s.pre in inside and s.post not in inside}
    for name in sorted(inside - keep):
        out.remove_neuron(name)
    for key in [k for k in out.synapses if k[1] in keep]:
        out.remove_synapse(*key)
    for name in keep:
        transfer = out.neurons[name].transfer
        bias = 0.0 if outputs is None else _bias_for(transfer, float(outputs[name]))
        out.set_transfer(name, transfer, bias=bias)
    return out


def module_outputs(net: Network, modules: Iterable[str]) -> list[str]:
    """The neurons of ``modules`` that feed a neuron of another module."""
    modules = [modules] if isinstance(modules, str) else list(modules)
    inside = {n.name for n in net.neurons.values() if n.module in modules}
    return sorted(
        {s.pre for s in net.synapses.values() if s.pre in inside and s.post not in inside}
    )


def _bias_for(transfer: str, value: float) -> float:
    """The bias of a neuron without inputs whose output is ``value``."""
    if transfer == "tanh":
        return float(np.arctanh(np.clip(value, -1 + 1e-12, 1 - 1e-12)))
    if transfer == "sigmoid":
        v = float(np.clip(value, 1e-12, 1 - 1e-12))
        return float(np.log(v / (1 - v)))
    return value


def resting_outputs(
    legs: int, names: Iterable[str], params: Any = None, steps: int = 250
) -> dict[str, float]:
    """The outputs of the neurons ``names`` of the paper's sensor-driven network after ``steps``
    control steps with every sensor at 0 (nothing sensed, upright): what emptied modules hold
    with ``search.empty_outputs: rest``, so that the start network walks as the paper's
    controller does in the open."""
    from amos_gym.neural.controllers import SENSOR_NAMES, SensorDrivenController

    ctrl = SensorDrivenController(legs, params=params)
    zero = np.zeros(len(SENSOR_NAMES))
    for _ in range(steps):
        ctrl.step(zero)
    return {n: float(ctrl.signal(n)[0]) for n in names}
