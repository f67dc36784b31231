"""The motor layer (paper Sects. 3 and 3.4): three tanh motor neurons per leg.

For a leg with group sign s (+1 / -1, the two alternating leg groups) and mirror sign
(+1 left, -1 right, paper note 8):
- ``T = tanh(tc_gain * s * VRN_side + tc_bias + r * I1)``, r = reflex_tc_front for the
  front legs (TR1, TL1: fully forward) and reflex_tc for the others (fully backward);
- ``C = tanh(ctr_gain * s * H14 + ctr_bias + reflex_ctr * I1)``;
- ``F = tanh(fti_gain * s * mirror * H13 + fti_bias + fti_i2 * I2 + reflex_fti * I1)``.
Only these neurons change with the leg count; the CPG, PSN and VRNs stay the same.
"""

from __future__ import annotations

from amos_gym.contract import leg_layout
from amos_gym.neural.graph import Network, Ref
from amos_gym.neural.vrn import vrn_unit


def add_motor_layer(net: Network, legs: int) -> tuple[str, ...]:
    m = "motor"
    names = []
    for leg in leg_layout(legs):
        s = float(leg.group)
        t, c, f = leg.motor("T"), leg.motor("C"), leg.motor("F")
        net.add_neuron(t, "tanh", "motor.tc_bias", m)
        net.connect(vrn_unit(leg.side, "out"), t, Ref("motor.tc_gain", s), m)
        net.connect("I1", t, "motor.reflex_tc_front" if leg.front else "motor.reflex_tc", m)
        net.add_neuron(c, "tanh", "motor.ctr_bias", m)
        net.connect("H14", c, Ref("motor.ctr_gain", s), m)
        net.connect("I1", c, "motor.reflex_ctr", m)
        net.add_neuron(f, "tanh", "motor.fti_bias", m)
        net.connect("H13", f, Ref("motor.fti_gain", s * leg.mirror), m)
        net.connect("I2", f, "motor.fti_i2", m)
        net.connect("I1", f, "motor.reflex_fti", m)
        names += [t, c, f]
    return tuple(names)
