"""The motor mapping of the leg reflexes: range shifts in degrees on the paper gait's targets.

AMOS II's leg reflexes act in its motor mapping ([W] motormapping.cpp:139-196, facts in
``shared/reference/amos2_reflexes.md``), not on the motor neurons: the searching reflex shifts
the CTr and FTi *ranges* by delta = k A degrees, the elevation reflex sets CTr := 1 (the top),
FTi := 0.7 and moves TC back. In stance the paper gait's CTr neuron already sits at -1, the low
end of the CTr walking range, and the swing at about +0.95, so a push into the tanh neuron has
no room: the env then extends the CTr map by ``ctr_reach = (below, above)`` degrees
(``amos_gym.envs.actuation``: -1 -> ``act_low - below``, +1 -> ``act_high + above``) and this
stage, the last of the controller, writes the actions for it:

1. the paper gait's target of each joint, in degrees of its walking range
   (:data:`WALKING_RANGES`): ``q = mid + half m`` of the motor neuron's output m (unchanged);
2. searching (the unit ``SR.L``, the accumulated error A of the leg): CTr ``q -= k_CTr f_front
   search_ctr A``, FTi ``q += f_front search_fti A`` (k_CTr = 115/110 front and middle, 115/150
   hind; f_front = 0.5 on the front legs; the reference's k_FTi = 1);
3. elevation (``ER.L`` in [0, 1]): CTr ``q := (1 - E) q + E q_top`` with q_top the level
   ``elev_ctr`` of the *extended* range (1: its top), FTi ``q := (1 - E) q + E q_F`` with q_F
   the level ``elev_fti`` of the walking range (the reference's 0.7), TC ``m += E elev_tc``
   (the reference's TC -= 0.8; its condition "TC angle > 0.4" is left out: the controller
   reads no joint angles; the default elev_tc is 0, tuned: the retraction lost progress);
4. back to actions: CTr through the extended map, ``a = (q - mid') / half'``, T and F through
   the walking map; the env clips to [-1, 1] (the joint's reach).

The stage reads the reflex units of the *same* network step as the motor neurons (all of them
computed from the previous state), so it adds no delay: the reflexes act one step earlier than
synapses into the motor neurons would (those would be read a step later), and the paper gait's
targets are exact (step 1 is the identity on the gait with the reflex units at 0). The reflex
units stay in the one network graph; only this affine map (and the elevation's blend, a
product, which a linear output unit could not express) is outside it, with its numbers from
the controller's ``ParameterSet`` row (evolvable as any).
Missing units (a structure edit removed ``SR.L`` / ``ER.L``) are skipped.
"""

from __future__ import annotations

import math

import numpy as np

from amos_gym.contract import leg_layout
from amos_gym.neural.graph import CompiledNetwork
from amos_gym.neural.params import ParameterSet

#: The joints' walking ranges in degrees, (low, high) = the targets at activation -1 and +1:
#: those of both robots (``amos_gym.robots.spec``; tests/neural/test_motor_stage.py checks).
WALKING_RANGES: dict[str, tuple[float, float]] = {
    "T": (-18.0, 18.0),
    "C": (-5.0, 20.0),
    "F": (-5.0, 45.0),
}
#: The CTr reach of the leg reflexes, (below, above) degrees (femur 5.5 cm, tibia 5.7 cm,
#: CTr joint range +-75 deg, assets/amos_wd06.xml; docs/reflexes.md). below 35 (CTr to -40
#: deg, chosen from the geometry): with the FTi extended by as much (the searching reflex's
#: k_FTi = 1 keeps the tibia about vertical) the foot reaches 5.5 (sin 5 - sin -40) = 3.1 cm
#: below its stance end, one 3 cm block, the highest of the train terrains (20 and 50 gave the
#: same progress there: the train terrains never use more than 20). above 10 (CTr to 30 deg,
#: tuned): with the FTi at 0.7 the foot rises about 6.7 cm above the stance end (the walking
#: range's top: about 5 cm), over a 4-5 cm step; the sweep 0 / 5 / 10 / 15 / 25 / 40 on the
#: train terrains was best at 10 (0: the 0.25 obstacle stops it again).
REFLEX_REACH: tuple[float, float] = (35.0, 10.0)
#: The searching reflex's CTr gains (k_CTr; k_FTi = 1) and the front legs' factor ([W]
#: motormapping.cpp:139-156, NLC:469-475)
SEARCH_CTR_FRONT_MIDDLE = 115.0 / 110.0
SEARCH_CTR_HIND = 115.0 / 150.0
SEARCH_FRONT = 0.5

PARAMS = ("reflex.search_ctr", "reflex.search_fti", "reflex.elev_ctr", "reflex.elev_fti",
          "reflex.elev_tc")  # fmt: skip


def check_reach(reach) -> tuple[float, float]:
    """``reach`` as (below, above) finite degrees >= 0, else ValueError."""
    try:
        below, above = (float(v) for v in reach)
    except (TypeError, ValueError):
        below = above = math.nan
    if not (math.isfinite(below) and math.isfinite(above) and below >= 0 and above >= 0):
        raise ValueError(f"ctr_reach must be (below, above), finite degrees >= 0, got {reach!r}")
    return below, above


class MotorStage:
    """The reflexes' motor mapping (see the module docstring) for a compiled network.

    ``values``: the controller's parameter values, (P,) shared or (batch, P) per row.
    ``__call__(o, out)`` maps the motor outputs ``out`` (batch, n_motors) of the state ``o``
    (batch, n) to the actions for an env of CTr reach ``reach``.
    """

    def __init__(
        self,
        net: CompiledNetwork,
        legs: int,
        motors: tuple[str, ...],
        params: ParameterSet,
        values: np.ndarray,
        reach: tuple[float, float],
    ) -> None:
        self.reach = below, above = check_reach(reach)
        (c_lo, c_hi), (f_lo, f_hi) = WALKING_RANGES["C"], WALKING_RANGES["F"]
        self.c_mid, self.c_half = 0.5 * (c_hi + c_lo), 0.5 * (c_hi - c_lo)
        self.f_mid, self.f_half = 0.5 * (f_hi + f_lo), 0.5 * (f_hi - f_lo)
        lo, hi = c_lo - below, c_hi + above
        self.x_mid, self.x_half = 0.5 * (hi + lo), 0.5 * (hi - lo)
        v = np.asarray(values, dtype=float)
        self._p = {n: v[..., params.names.index(n)] for n in PARAMS}  # () or (batch,)
        ix, col = net.index, {m: k for k, m in enumerate(motors)}
        self.legs = []  # (T, C, F column, SR index or None, ER index or None, k_CTr, front)
        for leg in leg_layout(legs):
            cols = [col.get(leg.motor(j)) for j in "TCF"]
            if None in cols:
                continue
            hind = leg.index == legs // 2
            k = SEARCH_CTR_HIND if hind else SEARCH_CTR_FRONT_MIDDLE
            front = SEARCH_FRONT if leg.front else 1.0
            sr, er = ix.get(f"SR.{leg.name}"), ix.get(f"ER.{leg.name}")
            self.legs.append((*cols, sr, er, k * front, front))

    def __call__(self, o: np.ndarray, out: np.ndarray) -> np.ndarray:
        p = self._p
        for t, c, f, sr, er, k_ctr, front in self.legs:
            qc = self.c_mid + self.c_half * out[:, c]
            qf = self.f_mid + self.f_half * out[:, f]
            if sr is not None:
                a = o[:, sr]
                qc = qc - k_ctr * p["reflex.search_ctr"] * a
                qf = qf + front * p["reflex.search_fti"] * a
            if er is not None:
                e = o[:, er]
                top = self.x_mid + self.x_half * p["reflex.elev_ctr"]
                qc = qc + e * (top - qc)
                qf = qf + e * (self.f_mid + self.f_half * p["reflex.elev_fti"] - qf)
                out[:, t] = out[:, t] + e * p["reflex.elev_tc"]
            out[:, c] = (qc - self.x_mid) / self.x_half
            out[:, f] = (qf - self.f_mid) / self.f_half
        return out
