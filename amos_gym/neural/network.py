"""The whole controller as one network (paper Figs. 26-28)."""

from __future__ import annotations

from amos_gym.neural.cpg import add_cpg, add_cpg_modulation
from amos_gym.neural.graph import Network
from amos_gym.neural.motor import add_motor_layer
from amos_gym.neural.patterns import INPUT_NAMES
from amos_gym.neural.preprocessing import add_preprocessing, route_preprocessing
from amos_gym.neural.psn import add_psn
from amos_gym.neural.vrn import add_vrn

#: name of the CPG modulator: the NP2 neuron, or an input unit in the locomotion network
MODULATOR = "NP2"


def build_network(legs: int, sensor_driven: bool = False) -> tuple[Network, tuple[str, ...]]:
    """Build the locomotion network (Figs. 26/27) or the sensor-driven one (Fig. 28).

    Returns the network and its motor-neuron names in output order. In the locomotion
    network I1..I5 and the modulation signal ``NP2`` (o_NP2, in [0, 1]) are input units; in
    the sensor-driven network the sensors are, and NP1..NP4 feed I1..I5.
    """
    net = Network()
    for name in INPUT_NAMES:
        net.add_neuron(name, "input", 0.0, "inputs")
    if sensor_driven:
        add_preprocessing(net)
    else:
        net.add_neuron(MODULATOR, "input", 0.0, "inputs")
    add_cpg(net)
    add_cpg_modulation(net, MODULATOR)
    add_psn(net)
    add_vrn(net, "L")
    add_vrn(net, "R")
    motors = add_motor_layer(net, legs)
    if sensor_driven:
        route_preprocessing(net)
    return net, motors
