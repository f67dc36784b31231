"""Leg layout and motor-neuron names for 4, 6 and 8 legs (paper Sect. 3, Figs. 4-5).

Legs are ``R1..Rn`` and ``L1..Ln`` (1 = front). The diagonal legs are paired into two groups
that step in antiphase (a trot, a tripod or a tetrapod): ``group = +1`` when the leg index is
odd on the right or even on the left. ``mirror = +1`` on the left and ``-1`` on the right is
the left/right inversion of the FTi phase in lateral and diagonal walking (paper note 8).

Motor neurons, in the paper's order (right side first, front to back, then left):
``TR1, CR1, FR1, TR2, ...`` where T, C and F drive the TC, CTr and FTi joints.
"""

from __future__ import annotations

from dataclasses import dataclass

LEG_COUNTS = (4, 6, 8)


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
    return tuple(leg.motor(j) for leg in leg_layout(legs) for j in "TCF")
