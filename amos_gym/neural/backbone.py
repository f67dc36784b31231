"""Reactive backbone-joint control (BJC) of AMOS II for climbing, as parts of the one network.

After the AONC variant ([W] ``BackboneJointControl.cpp:20-56``, ``NLC:292-306``; facts in
``shared/reference/amos2_reflexes.md``, parameters ``bjc.*`` in docs/parameters.md). It is
the variant whose N2/N3 read the circuit's own bend memory o5, so it needs no BJ angle sensor
(the [M] variant reads the low-passed BJ angle, which the controllers here do not get). The
reference's neurons are ``a(t+1) = b + I + sum w o(t)``; its threshold units output 1 when
a > 0.9, here ``sigmoid(50 (a - 0.9))``. Units (names ``BJC.N0`` .. ``BJC.N5`` and ``BJ``):

- ``N0`` (linear): the obstacle signal, ``N0 = leak N0 + (1 - leak) rho (IR_FR + IR_FL) / 2``.
  The front IR sensors play AMOS II's front ultrasonic sensors; this leaky mean is a stand-in
  for the US CS/UCS preprocessing ([M]: z = 0.1 rho p + 0.9 z with rho fixed at 2), without the
  learning, the 250-step delay and the cap at 1. The readings lie in [0, 1], so N0 >= 0 (the
  reference clips o0 at 0).
- ``N1`` (threshold): both front feet off the ground and no obstacle,
  ``a = (fs_R1 + fs_L1) / 2 + w_n0 N0``.
- ``N2``, ``N3`` (threshold): ``a = b_23 + w_n0 N0 + w_n1 N1 - o5`` (N2) and ``+ o5`` (N3):
  the reference's neg(o5) and pos(o5), replaced by -o5 and o5, which cross the threshold at the
  same points (it needs them > 0.1). N3 returns a bend-down memory above 0.1 toward neutral.
- ``N4`` (linear): ``leak N4 + w_in (-N1 + N2 - N3)``; ``N5`` (linear): ``leak N5 + w_in N4``
  (the reference's 0.95 and 0.05 per 10 Hz step, rescaled to 25 Hz): when the front feet lose
  contact, N4 and then N5 go toward -1 within seconds.
- ``BJ`` (tanh, the motor neuron): ``tanh(w_out (N0 + N5))``, the reference's N6 = o0 + o5
  bounded to [-1, 1]; +1 = front segment up. Bent up in proportion to the obstacle signal,
  down once the front feet hang free (the front legs are on the obstacle's top).

The reference's 50-step start delay (BJ held at -0.05) is left out: the network starts at rest.
"""

from __future__ import annotations

from amos_gym.neural.graph import Network, Ref
from amos_gym.neural.reflexes import add_foot_signals, foot_signal

MODULE = "bjc"
#: the reference's threshold units fire when a > 0.9 ([W] neuron.cpp:160-168)
THRESHOLD = 0.9
#: steepness of the sigmoid that stands for the threshold units (not searched)
STEP_GAIN = 50.0
#: the front IR units read by N0 (the sensor-driven network's, or added as input units)
FRONT_IR = ("IR_FR", "IR_FL")
#: the front feet whose foot signals N1 reads
FRONT_FEET = ("R1", "L1")
#: bjc.ir_leak's default, which the front-IR input weight (1 - leak) rho / 2 uses
_IR_LEAK = 0.9**0.4


def _n(k: str) -> str:
    return f"BJC.{k}"


def add_backbone_control(net: Network, legs: int = 6) -> str:
    """Add the BJC circuit and its motor neuron ``"BJ"`` to ``net``; returns ``"BJ"``.

    Only the 6-legged AMOS-WD06 has the backbone joint; another leg count (AMOS-WD08: 8)
    raises ValueError. The front feet's foot signals (``FS.R1``, ``FS.L1``) and the front IR
    input units are reused where the network has them, else added.
    """
    if legs != 6:
        raise ValueError(
            f"the backbone control needs the backbone joint BJ of AMOS-WD06 (6 legs); the "
            f"{legs}-legged robot (AMOS-WD08 has 8) has none: use the leg reflexes only"
        )
    if "BJ" in net.neurons:
        raise ValueError("network already has a neuron 'BJ'")
    for ir in FRONT_IR:
        if ir not in net.neurons:
            net.add_neuron(ir, "input", 0.0, "sensors")
    add_foot_signals(net, legs, FRONT_FEET)
    g = STEP_GAIN
    n0, n1, n2, n3, n4, n5 = (_n(f"N{i}") for i in range(6))
    net.add_neuron(n0, "linear", 0.0, MODULE)
    net.connect(n0, n0, "bjc.ir_leak", MODULE)
    for ir in FRONT_IR:
        net.connect(ir, n0, Ref("bjc.rho", (1.0 - _IR_LEAK) / 2.0), MODULE)
    net.add_neuron(n1, "sigmoid", -g * THRESHOLD, MODULE)
    for foot in FRONT_FEET:
        net.connect(foot_signal(foot), n1, 0.5 * g, MODULE)
    net.connect(n0, n1, Ref("bjc.w_n0", g), MODULE)
    net.add_neuron(n4, "linear", 0.0, MODULE)
    net.add_neuron(n5, "linear", 0.0, MODULE)
    for n, sign in ((n2, -1.0), (n3, 1.0)):  # o5 -> N2 (-), N3 (+)
        net.add_neuron(n, "sigmoid", Ref("bjc.b_23", g, -g * THRESHOLD), MODULE)
        net.connect(n0, n, Ref("bjc.w_n0", g), MODULE)
        net.connect(n1, n, Ref("bjc.w_n1", g), MODULE)
        net.connect(n5, n, sign * g, MODULE)
    net.connect(n4, n4, "bjc.leak", MODULE)
    for pre, sign in ((n1, -1.0), (n2, 1.0), (n3, -1.0)):
        net.connect(pre, n4, Ref("bjc.w_in", sign), MODULE)
    net.connect(n5, n5, "bjc.leak", MODULE)
    net.connect(n4, n5, "bjc.w_in", MODULE)
    net.add_neuron("BJ", "tanh", 0.0, "motor")
    net.connect(n0, "BJ", "bjc.w_out", MODULE)
    net.connect(n5, "BJ", "bjc.w_out", MODULE)
    return "BJ"
