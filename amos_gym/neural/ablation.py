"""Ablations of the paper's preprocessing, as parameter presets.

:func:`threshold_ablation` turns NP3 and NP4 into memoryless thresholds at the paper's switch-on
levels (no hysteresis, no mutual inhibition): the control for the paper's claim that the
recurrent preprocessing keeps the machine out of corners and deadlocks (Sect. 6.2).
"""

from __future__ import annotations

from amos_gym.neural.params import ParameterSet

#: Gain of the memoryless threshold units of the ablation.
ABLATION_GAIN = 30.0
#: Switch-on level (reading in [0, 1]) used by :func:`threshold_ablation`; close to the
#: quasi-static switch-on points of NP2 / the NP3 inputs (0.498) and NP4 (side mean ~0.49).
ABLATION_ON_LEVEL = 0.49


def threshold_ablation(
    params: ParameterSet | None = None,
    gain: float = ABLATION_GAIN,
    on_level: float = ABLATION_ON_LEVEL,
) -> ParameterSet:
    """NP3 and NP4 as memoryless thresholds with the paper's switch-on levels.

    - NP3 input units: ``o = sigmoid(gain * (V - on_level))`` (``hyst_w = 0``, ``hyst_c = gain``,
      ``hyst_theta = -on_level * gain``): the same switch-on level as NP2 (~0.49) but no
      hysteresis. The trained XNOR layer is unchanged.
    - NP4: ``o = tanh(gain * (I + 1 - 2 on_level))`` with I the side mean mapped to [-1, 1]
      (``w_self = w_mutual = 0``, ``w_in = gain``, ``bias = gain (1 - 2 on_level)``, 0.02 gain at
      0.49): switches at a side-mean reading of ``on_level``, with no self-connection and no
      mutual inhibition.

    NP1 and NP2 (reflex, escape) keep the paper's values.

    Several of these values lie outside the parameters' search bounds on purpose (e.g.
    ``np4.w_self = 0``, ``np3.hyst_c = 30``): the ablation is a control, not a candidate, and
    evolution never proposes such values.
    """
    ps = (params or ParameterSet()).copy()
    g = float(gain)
    ps["np3.hyst_w"] = 0.0
    ps["np3.hyst_c"] = g
    ps["np3.hyst_theta"] = -on_level * g
    ps["np4.w_self"] = 0.0
    ps["np4.w_mutual"] = 0.0
    ps["np4.w_in"] = g
    ps["np4.bias"] = (1.0 - 2.0 * on_level) * g
    return ps
