"""The robot-controller contract: the names and the rate at which the neural controllers
(:mod:`amos_gym.neural`) and the robots (:mod:`amos_gym.robots`, :mod:`amos_gym.envs`) meet.

Pure Python, no imports from the rest of the package; ``docs/contract.md`` is the full text.

- Legs (paper Sect. 3, Figs. 4-5): ``R1..Rn`` and ``L1..Ln``, index 1 = front, ``n`` = 2, 3 or
  4 per side (:data:`LEG_COUNTS`). The diagonal legs form two groups that step in antiphase
  (a trot, a tripod or a tetrapod): ``group = +1`` when the index is odd on the right or even
  on the left, else -1. ``mirror = +1`` on the left and -1 on the right: the left/right
  inversion of the FTi phase in lateral and diagonal walking (paper note 8).
  :func:`leg_layout` lists the legs in motor order.
- Motor neurons = env actions (:func:`motor_names`), right side first, front to back, then
  left: ``TR1, CR1, FR1, TR2, ..., TL1, CL1, FL1, ...``; T, C and F drive the TC, CTr and
  FTi joints.
- IR sensors (:data:`IR_NAMES`): front right/left, the front legs, the middle legs and the
  rear, in MJCF order (rangefinder ``IR_<name>``); readings in [0, 1].
- Sensor vector of the sensor-driven controller (:data:`SENSOR_NAMES`, Fig. 28): the
  upside-down signal UD and the IR readings that NP1..NP4 use, every value in [0, 1].
- Control rate (:data:`CONTROL_HZ`, :data:`CONTROL_DT`): every neuron updates once per
  control step at 25 Hz (paper Sect. 3), one env step is one network step of 0.04 s.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Legs per robot that the controllers support (2, 3 or 4 per side; WD06 has 6, WD08 8).
LEG_COUNTS = (4, 6, 8)

#: The seven IR sensors, in MJCF order (sensor and site ``IR_<name>``).
IR_NAMES = ("FR", "FL", "R1", "L1", "R2", "L2", "RP")

#: The sensor vector of the sensor-driven controller, every reading in [0, 1].
SENSOR_NAMES = ("UD", "IR_RP", "IR_R2", "IR_L2", "IR_FR", "IR_FL", "IR_R1", "IR_L1")

#: Update rate of the networks and of the envs' control steps (Hz; paper Sect. 3).
CONTROL_HZ = 25
#: One control step (s).
CONTROL_DT = 1 / CONTROL_HZ


@dataclass(frozen=True)
class Leg:
    name: str
    side: str  # "R" or "L"
    index: int  # 1 = front
    group: int  # +1 / -1: the two alternating leg groups
    mirror: int  # +1 left, -1 right

    @property
    def front(self) -> bool:
        return self.index == 1

    def motor(self, joint: str) -> str:
        """Motor-neuron name of this leg's joint ``"T"``, ``"C"`` or ``"F"`` (e.g. TR1)."""
        return f"{joint}{self.side}{self.index}"


def leg_layout(legs: int) -> tuple[Leg, ...]:
    """The legs of a ``legs``-legged robot in motor order (R1..Rn, then L1..Ln)."""
    if legs not in LEG_COUNTS:
        raise ValueError(f"legs must be one of {LEG_COUNTS}, got {legs!r}")
    out = []
    for side in ("R", "L"):
        for i in range(1, legs // 2 + 1):
            odd = i % 2 == 1
            group = 1 if odd != (side == "L") else -1
            out.append(Leg(f"{side}{i}", side, i, group, 1 if side == "L" else -1))
    return tuple(out)


def motor_names(legs: int) -> tuple[str, ...]:
    """The motor-neuron names (= action names) of a ``legs``-legged robot, in motor order."""
    return tuple(leg.motor(j) for leg in leg_layout(legs) for j in "TCF")
