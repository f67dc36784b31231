"""Velocity regulating networks (paper Sect. 3.2, Fig. 9): one per side, output ~ x * y.

Units of the VRN of side S (``VRN_L`` drives the left TC joints from I4, ``VRN_R`` the right
ones from I5):
- ``x = tanh(x_gain * H14)``: the periodic signal;
- ``y = y_gain * I``: the steering input, linear (the paper multiplies the input itself);
- ``h1 = tanh(A x + A y + B)``, ``h2 = tanh(C x + C y + B)``, ``h3 = tanh(A x + C y + B)``,
  ``h4 = tanh(C x + A y + B)``;
- ``out = tanh(0.5 (h1 + h2 - h3 - h4))``.
The output is 0 when x = 0 or y = 0 and changes sign with y (the 180-degree phase shift of
Fig. 9b); it is about 0.70 x y at the corners.
"""

from __future__ import annotations

from amos_gym.neural.graph import Network, Ref

SIDES = {"L": "I4", "R": "I5"}


def vrn_unit(side: str, unit: str) -> str:
    return f"VRN_{side}.{unit}"


def add_vrn(net: Network, side: str, x_src: str = "H14", y_src: str | None = None) -> None:
    if side not in SIDES:
        raise ValueError(f"VRN side must be 'L' or 'R', got {side!r}")
    y_src = y_src or SIDES[side]
    m = "vrn"

    def u(k: str) -> str:
        return vrn_unit(side, k)

    net.add_neuron(u("x"), "tanh", 0.0, m)
    net.add_neuron(u("y"), "linear", 0.0, m)
    net.connect(x_src, u("x"), "vrn.x_gain", m)
    net.connect(y_src, u("y"), "vrn.y_gain", m)
    wx = {"h1": "vrn.A", "h2": "vrn.C", "h3": "vrn.A", "h4": "vrn.C"}
    wy = {"h1": "vrn.A", "h2": "vrn.C", "h3": "vrn.C", "h4": "vrn.A"}
    net.add_neuron(u("out"), "tanh", 0.0, m)
    for h in ("h1", "h2", "h3", "h4"):
        net.add_neuron(u(h), "tanh", "vrn.B", m)
        net.connect(u("x"), u(h), wx[h], m)
        net.connect(u("y"), u(h), wy[h], m)
        sign = 1.0 if h in ("h1", "h2") else -1.0
        net.connect(u(h), u("out"), Ref("vrn.out_w", sign), m)
