"""The neural controller of the paper: additive discrete-time neurons, batch-first, one update
per control step (:data:`amos_gym.contract.CONTROL_HZ`, 25 Hz).

Modules (each adds named parts to one :class:`~amos_gym.neural.graph.Network`):
``cpg`` (H1, H2; Sect. 3.1, Eqs. 5-7), ``psn`` (H3..H14; Sect. 3.3), ``vrn`` (Sect. 3.2),
``motor`` (TR/CR/FR, TL/CL/FL; Sect. 3.4), ``preprocessing`` (NP1..NP4; Sect. 6).
The leg layout, the sensor names and the rate are in :mod:`amos_gym.contract`. NumPy only:
no Gymnasium, MuJoCo or Matplotlib.
"""

from amos_gym.neural.controllers import LocomotionController, SensorDrivenController
from amos_gym.neural.graph import CompiledNetwork, Network, Ref, topology_difference
from amos_gym.neural.network import build_network
from amos_gym.neural.params import Parameter, ParameterSet, default_parameters
from amos_gym.neural.patterns import ACTIONS, CURVES, INPUT_NAMES, PATTERNS, pattern_inputs
from amos_gym.neural.preprocessing import SENSOR_NAMES
from amos_gym.neural.runner import NetworkRunner

__all__ = [
    "ACTIONS",
    "CURVES",
    "INPUT_NAMES",
    "PATTERNS",
    "SENSOR_NAMES",
    "CompiledNetwork",
    "LocomotionController",
    "Network",
    "NetworkRunner",
    "Parameter",
    "ParameterSet",
    "Ref",
    "SensorDrivenController",
    "build_network",
    "default_parameters",
    "pattern_inputs",
    "topology_difference",
]
