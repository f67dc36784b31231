"""Local leg reflexes of AMOS II (searching and elevation) as parts of the one network.

After the AMOS II controllers (Goldschmidt's AONC code; facts and file:line sources in
``shared/reference/amos2_reflexes.md``, parameters ``reflex.*`` in docs/parameters.md). Units
of leg ``L`` (``R1``, ``L2``, ...; group sign ``s`` of :func:`amos_gym.contract.leg_layout`):

- ``FC.L`` (input): the foot contact, touch force / robot weight, in [0, 1] (the env's
  ``foot_contacts``; about 1 / n_legs of the weight on a stance foot).
- ``FS.L.m`` (tanh): the binarised contact m = tanh(500 (theta - FC)), +1 = no contact, with
  theta = ``contact_on`` * 2 / n_legs (the share of the half-stance load of
  ``rollout.metrics.CONTACT_ON``); the reference's m := +1 if 1 - 2 raw > 0.9 else -1.
- ``FS.L`` (tanh): the foot signal fs = tanh(5 m + 2 fs), +1 = no contact, -1 = contact
  (the reference's NPL foot preprocessing).
- ``PH.d1`` .. ``PH.d2`` (linear, shared by the legs): H14 delayed by 1..2 steps, the phase
  as the foot sensors see it. fs follows the contact input one network step later (FC -> m
  in the step that receives it, m -> fs in the next), the env senses a contact one step after
  the action and the servos take about one more: fs lags the CTr neuron by about 3 steps, but
  :data:`SENSE_DELAY` = 2 (chosen: tuned on the train terrains, docs/reflexes.md; 3 lost
  0.1-0.3 m of progress on blocks 3 cm, steps 2 cm and the 0.25 obstacle).
- ``ST.L`` (sigmoid): stance, sigmoid(-stance_gain s H14 + stance_bias). ``s H14`` is what
  drives the leg's CTr motor neuron (motor.py), so ST is 1 while that neuron holds the leg
  down (stance) and 0 while it lifts it; it updates in the same step as the CTr neuron. The
  threshold is the reference's stance test m_CTr < -0.7 mapped through the default CTr neuron.
  ``STd.L``: the same test on the delayed phase ``PH.d2``.
- ``SR.L.e`` (linear): the error e = fs + 1 (0 with the foot down, 2 without) while the foot
  should be down, ``e(t+1) = STd (fs + 1)``.
- ``SR.L`` (linear): the searching reflex's accumulated error A,
  ``A(t+1) = ST A + rate ST e``: the self-connection (weight 0) and the error input are gated
  by ST through :class:`~amos_gym.neural.graph.Modulation` (effective weight ``w + g o_m``),
  so A sums the error over the stance and is 0 again at the first swing step of the CTr
  neuron. A lowers the leg's CTr target and extends its FTi target by k A degrees in the
  controller's motor stage (:mod:`.motor_stage`, the reference's motor mapping; CTr 115/110
  front and middle, 115/150 hind; FTi 1; front legs 0.5).
- ``PH.start`` (linear, shared): 0 at rest, ``1 - 0.8^t`` after t steps. The PSN's first
  steps from rest flip both leg groups up and down once (a 3-step transient that no foot
  follows); ``120 (PH.start - 1)`` in the swing detector keeps it off for the first 6 steps
  (and shifts its threshold by < 0.03 after 20), as the reference switches its reflexes on
  only after a start ([P] NLC:3329-3331).
- ``SW.L`` (sigmoid): the raised part of the swing on the delayed phase,
  sigmoid(swing_gain s PH.d2 + swing_bias + 120 (PH.start - 1)).
- ``ER.L.g`` (sigmoid): a contact during the swing (a blocked swing?), the AND
  sigmoid(20 (SW + (1 - fs) / 2 - 1.5)).
- ``ER.L.n`` (linear): how many steps in a row it has lasted, ``n(t+1) = g n + g`` (the
  self-connection gated by g through a Modulation: 0 again as soon as g is off).
- ``ER.L.x`` (sigmoid): the trigger, n >= ``elev_steps`` (6, tuned on the train terrains),
  sigmoid(20 (n - elev_steps + 0.5)). The reference triggers at once; the swinging feet of
  the paper's gait scuff flat ground for 1 to 3 steps in a row, which must not lift them.
- ``ER.L.y`` (linear): the elevation trace ``y(t+1) = leak y + elev_in x``.
- ``ER.L`` (sigmoid): the elevation reflex, sigmoid(elev_gain y + elev_bias), on while
  y > 0.05 (with the tuned ``elev_leak`` 0 only while the trigger lasts; the reference's
  leak held it 11 steps into the next stance and stalled the robot): in the motor stage
  (:mod:`.motor_stage`) CTr to the top of the extended range, FTi to 0.7 (TC back by
  ``elev_tc``, tuned to 0).

The reflex units drive no motor neuron: the paper gait's neurons stay as they are, and the
controller's motor stage (:mod:`.motor_stage`) reads ``SR.L`` and ``ER.L`` in the same step and
shifts the joint targets in degrees, as AMOS II's motor mapping shifts its ranges.

All step counts of the reference (10 Hz) are rescaled to the 25 Hz control rate (see the
``reflex.*`` notes). With both reflexes off nothing here is built (``build_network``).
"""

from __future__ import annotations

from collections.abc import Iterable

from amos_gym.contract import Leg, leg_layout
from amos_gym.neural.graph import Network, Ref

MODULE = "reflex"
#: steepness of the contact binarisation (a fixed step: not searched)
CONTACT_GAIN = 500.0
KINDS = ("search", "elevate")
#: steps by which the foot signal lags the CTr motor neuron (see the module docstring)
SENSE_DELAY = 2
#: the delayed phase: H14 through SENSE_DELAY linear units
DELAYED_PHASE = f"PH.d{SENSE_DELAY}"
#: the start-up gate: leak and weight (chosen, see the module docstring)
START = "PH.start"
START_LEAK = 0.8
START_GAIN = 120.0
#: steepness of the elevation reflex's AND and count threshold (fixed steps: not searched)
AND_GAIN = 20.0


def contact_unit(leg: str) -> str:
    """The input unit of a leg's foot contact, e.g. ``FC.R1``."""
    return f"FC.{leg}"


def foot_signal(leg: str) -> str:
    """The foot-signal neuron fs of a leg (+1 = no contact), e.g. ``FS.R1``."""
    return f"FS.{leg}"


def contact_units(legs: int) -> tuple[str, ...]:
    """The contact input units of a ``legs``-legged robot, in the contract's leg order."""
    return tuple(contact_unit(leg.name) for leg in leg_layout(legs))


def add_foot_signals(net: Network, legs: int, which: Iterable[str] | None = None) -> None:
    """The contact inputs ``FC.L`` and the foot signals ``FS.L`` (once per leg; existing ones
    are kept), for the legs named in ``which`` (None: every leg)."""
    names = None if which is None else set(which)
    for leg in leg_layout(legs):
        if names is not None and leg.name not in names:
            continue
        fc, fs = contact_unit(leg.name), foot_signal(leg.name)
        if fs in net.neurons:
            continue
        net.add_neuron(fc, "input", 0.0, "inputs")
        # m = tanh(G (theta - FC)), theta = contact_on * 2 / n_legs
        m = f"{fs}.m"
        bias = Ref("reflex.contact_on", CONTACT_GAIN * 2.0 / legs)
        net.add_neuron(m, "tanh", bias, MODULE, init=-1.0)  # the robot starts on its feet
        net.connect(fc, m, -CONTACT_GAIN, MODULE)
        net.add_neuron(fs, "tanh", 0.0, MODULE, init=-1.0)
        net.connect(m, fs, "reflex.fs_in", MODULE)
        net.connect(fs, fs, "reflex.fs_self", MODULE)


def _delayed_phase(net: Network) -> None:
    pre = "H14"
    for k in range(1, SENSE_DELAY + 1):
        name = f"PH.d{k}"
        if name not in net.neurons:
            net.add_neuron(name, "linear", 0.0, MODULE)
            net.connect(pre, name, 1.0, MODULE)
        pre = name
    if START not in net.neurons:
        net.add_neuron(START, "linear", 1.0 - START_LEAK, MODULE, init=0.0)
        net.connect(START, START, START_LEAK, MODULE)


def _detector(net: Network, name: str, phase: str, gain: str, bias: str, sign: float) -> str:
    if name not in net.neurons:
        net.add_neuron(name, "sigmoid", bias, MODULE)
        net.connect(phase, name, Ref(gain, sign), MODULE)
    return name


def _stance(net: Network, leg: Leg, delayed: bool) -> str:
    """The leg's stance detector on its CTr drive s H14 (or on the delayed phase)."""
    name, phase = (f"STd.{leg.name}", DELAYED_PHASE) if delayed else (f"ST.{leg.name}", "H14")
    s = -float(leg.group)
    return _detector(net, name, phase, "reflex.stance_gain", "reflex.stance_bias", s)


def _swing(net: Network, leg: Leg) -> str:
    """The leg's detector of the raised part of the swing, on the delayed phase."""
    s, name = float(leg.group), f"SW.{leg.name}"
    if name not in net.neurons:
        # the bias swing_bias - 120, and + 120 PH.start: off until the start-up transient is over
        net.add_neuron(name, "sigmoid", Ref("reflex.swing_bias", 1.0, -START_GAIN), MODULE)
        net.connect(DELAYED_PHASE, name, Ref("reflex.swing_gain", s), MODULE)
        net.connect(START, name, START_GAIN, MODULE)
    return name


def _searching(net: Network, leg: Leg, legs: int) -> None:
    st, std = _stance(net, leg, False), _stance(net, leg, True)
    fs, a = foot_signal(leg.name), f"SR.{leg.name}"
    e = f"{a}.e"
    # e(t+1) = STd (fs + 1); A(t+1) = ST A + rate ST e: the gates as Modulations (w + g o_m)
    net.add_neuron(e, "linear", 0.0, MODULE)
    net.connect(std, e, 1.0, MODULE)  # STd (the "+ 1")
    net.connect(fs, e, 0.0, MODULE)
    net.modulate(fs, e, std, 1.0)  # STd fs
    net.add_neuron(a, "linear", 0.0, MODULE)
    net.connect(a, a, 0.0, MODULE)
    net.modulate(a, a, st, 1.0)
    net.connect(e, a, 0.0, MODULE)
    net.modulate(e, a, st, "reflex.search_rate")


def _elevation(net: Network, leg: Leg) -> None:
    sw = _swing(net, leg)
    fs, e = foot_signal(leg.name), f"ER.{leg.name}"
    g, n, x, y = (f"{e}.{k}" for k in "gnxy")
    # g = [SW and contact]: sigmoid(20 (SW - fs / 2 - 1))
    net.add_neuron(g, "sigmoid", -AND_GAIN, MODULE)
    net.connect(sw, g, AND_GAIN, MODULE)
    net.connect(fs, g, -0.5 * AND_GAIN, MODULE)
    # n(t+1) = g n + g: the steps in a row with a contact during the swing
    net.add_neuron(n, "linear", 0.0, MODULE)
    net.connect(g, n, 1.0, MODULE)
    net.connect(n, n, 0.0, MODULE)
    net.modulate(n, n, g, 1.0)
    # x = [n >= elev_steps]: sigmoid(20 (n - elev_steps + 0.5))
    net.add_neuron(x, "sigmoid", Ref("reflex.elev_steps", -AND_GAIN, 0.5 * AND_GAIN), MODULE)
    net.connect(n, x, AND_GAIN, MODULE)
    net.add_neuron(y, "linear", 0.0, MODULE)
    net.connect(y, y, "reflex.elev_leak", MODULE)
    net.connect(x, y, "reflex.elev_in", MODULE)
    net.add_neuron(e, "sigmoid", "reflex.elev_bias", MODULE)
    net.connect(y, e, "reflex.elev_gain", MODULE)


def add_leg_reflexes(net: Network, legs: int, kinds: Iterable[str] = KINDS) -> None:
    """Add the reflexes ``kinds`` (``"search"``, ``"elevate"``) of every leg to ``net``, a
    network with the PSN (H14) and the motor layer of ``legs`` legs."""
    kinds = tuple(kinds)
    unknown = [k for k in kinds if k not in KINDS]
    if unknown:
        raise ValueError(f"unknown leg reflexes {unknown}; valid: {KINDS}")
    for name in ("H14", *(leg.motor("C") for leg in leg_layout(legs))):
        if name not in net.neurons:
            raise ValueError(f"network has no neuron {name!r} (required for the leg reflexes)")
    if not kinds:
        return
    add_foot_signals(net, legs)
    _delayed_phase(net)
    for leg in leg_layout(legs):
        if "search" in kinds:
            _searching(net, leg, legs)
        if "elevate" in kinds:
            _elevation(net, leg)
