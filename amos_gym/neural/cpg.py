"""The CPG: a 2-neuron oscillator H1, H2 (paper Sect. 3.1, Figs. 6-8) and its modulation.

``a1(t+1) = W11 o1 + W12 o2 + B1``, ``a2(t+1) = W22 o2 + W21 o1 + B2``, ``o = tanh(a)``.
With W11 = W22 = 1.5, W12 = 0.4, W21 = -0.4 and B = 0.01 it oscillates near the
Neimark-Sacker bifurcation with a period of about 32 steps (0.8 Hz at 25 Hz); H2 leads H1 by
pi/2. Eqs. 5-7 let a signal m in [0, 1] (o_NP2) raise the frequency:
``W11,22 = 1.5 + 0.5 m``, ``W12 = 0.4 + m``, ``W21 = -0.4 - m``.
"""

from __future__ import annotations

from amos_gym.neural.graph import Network

CPG_INIT = 0.1  # initial output of H1 and H2 (lineage)


def add_cpg(net: Network) -> None:
    net.add_neuron("H1", "tanh", "cpg.b1", "cpg", init=CPG_INIT)
    net.add_neuron("H2", "tanh", "cpg.b2", "cpg", init=CPG_INIT)
    net.connect("H1", "H1", "cpg.w11", "cpg")
    net.connect("H2", "H2", "cpg.w22", "cpg")
    net.connect("H2", "H1", "cpg.w12", "cpg")
    net.connect("H1", "H2", "cpg.w21", "cpg")


def add_cpg_modulation(net: Network, modulator: str) -> None:
    """Eqs. 5-7: the output of ``modulator`` (o_NP2) modulates all four CPG synapses."""
    net.modulate("H1", "H1", modulator, "cpg.mod_w11")
    net.modulate("H2", "H2", modulator, "cpg.mod_w22")
    net.modulate("H2", "H1", modulator, "cpg.mod_w12")
    net.modulate("H1", "H2", modulator, "cpg.mod_w21")
