"""Sensor preprocessing NP1..NP4 (paper Sect. 6, Figs. 18-20) as parts of the network.

- NP1 (upside-down detector UD -> I1) and NP2 (rear IR_RP -> CPG modulation), Eqs. 3-4:
  one logistic neuron with a super-critical self-connection,
  ``a(t+1) = w sigmoid(a(t)) + theta + C V``: a hysteresis element.
- NP3 (middle-leg IR_L2, IR_R2 -> I2, I3): an XNOR network (Table 2) whose two input neurons
  are hysteresis elements like NP2, two hidden and one output neuron, all logistic; weights
  trained by backpropagation (:mod:`amos_gym.neural.np3_train`). o_NP3 -> I2 (lateral walking
  when exactly one side sees an obstacle), the R2 hysteresis output -> I3 (its direction).
- NP4 (front IR FL, L1, FR, R1 -> I5, I4): the minimal recurrent controller, two tanh
  neurons with self-connections and mutual inhibition, fed with the mean of each side's two
  readings mapped to [-1, 1] (``(2 FL - 1 + 2 L1 - 1) / 2``, -1 = no obstacle).
"""

from __future__ import annotations

from amos_gym.contract import SENSOR_NAMES
from amos_gym.neural.graph import Network

__all__ = ["ROUTING", "SENSOR_NAMES", "add_preprocessing", "route_preprocessing"]


def add_hysteresis(net: Network, name: str, source: str, prefix: str, module: str) -> None:
    """One hysteresis neuron (Eq. 3) with parameters ``{prefix}.w/.theta/.c`` or hyst_*."""
    keys = ("w", "theta", "c") if prefix in ("np1", "np2") else ("hyst_w", "hyst_theta", "hyst_c")
    net.add_neuron(name, "sigmoid", f"{prefix}.{keys[1]}", module, init=0.0)
    net.connect(name, name, f"{prefix}.{keys[0]}", module)
    net.connect(source, name, f"{prefix}.{keys[2]}", module)


def add_np1(net: Network, source: str = "UD") -> None:
    add_hysteresis(net, "NP1", source, "np1", "np1")


def add_np2(net: Network, source: str = "IR_RP") -> None:
    add_hysteresis(net, "NP2", source, "np2", "np2")


def add_np3(net: Network, left: str = "IR_L2", right: str = "IR_R2") -> None:
    m = "np3"
    add_hysteresis(net, "NP3.L2", left, "np3", m)
    add_hysteresis(net, "NP3.R2", right, "np3", m)
    for h in ("h1", "h2"):
        net.add_neuron(f"NP3.{h}", "sigmoid", f"np3.b_{h}", m)
        net.connect("NP3.L2", f"NP3.{h}", f"np3.w_{h}_l2", m)
        net.connect("NP3.R2", f"NP3.{h}", f"np3.w_{h}_r2", m)
    net.add_neuron("NP3", "sigmoid", "np3.b_o", m)
    net.connect("NP3.h1", "NP3", "np3.w_o_h1", m)
    net.connect("NP3.h2", "NP3", "np3.w_o_h2", m)


def add_np4(
    net: Network,
    left: tuple[str, str] = ("IR_FL", "IR_L1"),
    right: tuple[str, str] = ("IR_FR", "IR_R1"),
) -> None:
    m = "np4"
    for k, pair in (("I1", left), ("I2", right)):
        # mean of the two readings mapped to [-1, 1]: ((2 a - 1) + (2 b - 1)) / 2 = a + b - 1
        net.add_neuron(f"NP4.{k}", "linear", -1.0, m)
        for s in pair:
            net.connect(s, f"NP4.{k}", 1.0, m)
    for o, k in (("o1", "I1"), ("o2", "I2")):
        net.add_neuron(f"NP4.{o}", "tanh", "np4.bias", m, init=-1.0)
        net.connect(f"NP4.{k}", f"NP4.{o}", "np4.w_in", m)
        net.connect(f"NP4.{o}", f"NP4.{o}", "np4.w_self", m)
    net.connect("NP4.o2", "NP4.o1", "np4.w_mutual", m)
    net.connect("NP4.o1", "NP4.o2", "np4.w_mutual", m)


#: Fig. 28: the preprocessing outputs that drive the input neurons of the locomotion network
ROUTING = {"I1": "NP1", "I2": "NP3", "I3": "NP3.R2", "I4": "NP4.o2", "I5": "NP4.o1"}


def add_preprocessing(net: Network) -> None:
    """Add the sensor input units and NP1..NP4 (NP2 is the CPG modulator, Eqs. 5-7)."""
    for s in SENSOR_NAMES:
        net.add_neuron(s, "input", 0.0, "sensors")
    add_np1(net)
    add_np2(net)
    add_np3(net)
    add_np4(net)


def route_preprocessing(net: Network) -> None:
    """Fig. 28: turn I1..I5 into linear buffers fed by the preprocessing outputs."""
    for i, src in ROUTING.items():
        net.set_transfer(i, "linear")
        net.connect(src, i, 1.0, "inputs")
