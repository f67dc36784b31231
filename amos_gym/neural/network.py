"""The whole controller as one network (paper Figs. 26-28)."""

from __future__ import annotations

from amos_gym.neural.backbone import add_backbone_control
from amos_gym.neural.cpg import add_cpg, add_cpg_modulation
from amos_gym.neural.graph import Network
from amos_gym.neural.motor import add_motor_layer
from amos_gym.neural.patterns import INPUT_NAMES
from amos_gym.neural.preprocessing import add_preprocessing, route_preprocessing
from amos_gym.neural.psn import add_psn
from amos_gym.neural.reflexes import add_leg_reflexes
from amos_gym.neural.vrn import add_vrn

#: name of the CPG modulator: the NP2 neuron, or an input unit in the locomotion network
MODULATOR = "NP2"

#: The reflex presets of ``build_network(..., reflexes=...)``: the parts each one adds.
REFLEX_PRESETS: dict[str, tuple[str, ...]] = {
    "off": (),
    "search": ("search",),
    "elevate": ("elevate",),
    "legs": ("search", "elevate"),
    "backbone": ("backbone",),
    "all": ("search", "elevate", "backbone"),
}
#: ``reflexes=True``: the leg reflexes, which every robot has and which change no action size
#: (the backbone adds the action "BJ" and needs an env made with ``drive_backbone=True``).
REFLEXES_ON = "legs"

ReflexesArg = bool | str


def reflex_parts(reflexes: ReflexesArg) -> tuple[str, ...]:
    """The parts (``"search"``, ``"elevate"``, ``"backbone"``) of a ``reflexes`` argument:
    False / "off" (none), True (:data:`REFLEXES_ON`) or a :data:`REFLEX_PRESETS` name."""
    if reflexes is False or reflexes is None:
        return ()
    if reflexes is True:
        return REFLEX_PRESETS[REFLEXES_ON]
    if isinstance(reflexes, str) and reflexes in REFLEX_PRESETS:
        return REFLEX_PRESETS[reflexes]
    raise ValueError(
        f"reflexes must be False, True or one of {tuple(REFLEX_PRESETS)}, got {reflexes!r}"
    )


def build_network(
    legs: int, sensor_driven: bool = False, reflexes: ReflexesArg = False
) -> tuple[Network, tuple[str, ...]]:
    """Build the locomotion network (Figs. 26/27) or the sensor-driven one (Fig. 28).

    Returns the network and its motor-neuron names in output order. In the locomotion
    network I1..I5 and the modulation signal ``NP2`` (o_NP2, in [0, 1]) are input units; in
    the sensor-driven network the sensors are, and NP1..NP4 feed I1..I5.

    ``reflexes`` (see :func:`reflex_parts`) adds the leg reflexes (:mod:`.reflexes`: the
    contact inputs ``FC.R1`` ...) and the backbone control (:mod:`.backbone`: the motor
    neuron ``BJ``, last in the outputs; the front IR inputs ``IR_FR``, ``IR_FL`` in the
    locomotion network); only AMOS-WD06 (6 legs) has the backbone joint, another leg count
    raises ValueError. With reflexes off the network is the paper's, unchanged.
    """
    parts = reflex_parts(reflexes)
    if "backbone" in parts and legs != 6:
        raise ValueError(
            f"reflexes={reflexes!r} includes the backbone control, but only AMOS-WD06 (6 legs) "
            f"has the backbone joint BJ; the {legs}-legged robot (AMOS-WD08) has none: use "
            "reflexes='legs'"
        )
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
    add_leg_reflexes(net, legs, [p for p in parts if p != "backbone"])
    if "backbone" in parts:
        motors = (*motors, add_backbone_control(net, legs))
    return net, motors
