"""The phase switching network H3..H14 (paper Sect. 3.3, Fig. 10), tanh neurons.

I3 selects which CPG output reaches H13 and which reaches H14: H3 (on when I3 = 0, through its
bias) inhibits H5 and H7, H4 (on when I3 = 1) inhibits H6 and H8. H9..H12 shift the inhibited
neurons' -1 to 0, and H13 = tanh(3 (H9 + H10) - 1.35), H14 = tanh(3 (H11 + H12) - 1.35).
With I3 = 0, H13 follows H2 and H14 follows H1; I3 = 1 swaps them. H14 drives the CTr joints
and the VRN x inputs, H13 the FTi joints.
"""

from __future__ import annotations

from amos_gym.neural.graph import Network

#: hidden neuron -> (CPG source, inhibitor)
_GATES = {"H5": ("H1", "H3"), "H6": ("H2", "H4"), "H7": ("H2", "H3"), "H8": ("H1", "H4")}


def add_psn(net: Network, i3: str = "I3") -> None:
    m = "psn"
    net.add_neuron("H3", "tanh", "psn.b_h3", m)
    net.add_neuron("H4", "tanh", "psn.b_h4", m)
    net.connect(i3, "H3", "psn.w_h3_i3", m)
    net.connect(i3, "H4", "psn.w_h4_i3", m)
    for h, (src, inhibitor) in _GATES.items():
        net.add_neuron(h, "tanh", 0.0, m)
        net.connect(src, h, "psn.w_in", m)
        net.connect(inhibitor, h, "psn.w_inhib", m)
    for k, h in enumerate(("H9", "H10", "H11", "H12")):
        net.add_neuron(h, "tanh", "psn.b_shift", m)
        net.connect(f"H{5 + k}", h, "psn.w_shift", m)
    net.add_neuron("H13", "tanh", "psn.b_out", m)
    net.add_neuron("H14", "tanh", "psn.b_out", m)
    for pre, post in (("H9", "H13"), ("H10", "H13"), ("H11", "H14"), ("H12", "H14")):
        net.connect(pre, post, "psn.w_out", m)
