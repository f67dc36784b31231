"""The paper's module figures (Figs. 7-10, 18e-f, 20c), computed from the implementation.

:mod:`amos_gym.figures.data` computes the data (NumPy only); :mod:`amos_gym.figures.neural`
draws it with matplotlib. ``draw_all(out_dir)`` writes one PNG per figure.

:mod:`amos_gym.figures.behaviour` and :mod:`amos_gym.figures.plotting` (imported on their own)
draw the behaviour figures (Figs. 11-16, 21-25) and the ``amos demo`` / ``amos run`` figures from
the runs of :mod:`amos_gym.experiments`; see ``notebooks/02_behaviours.ipynb``.
"""

from amos_gym.figures.data import (
    cpg_outputs,
    cpg_weight_sweep,
    fig07_data,
    frequency_vs_modulation,
    key_numbers,
    modulated_sweep,
    np3_truth_table,
    np4_hysteresis,
    np_hysteresis,
    psn_outputs,
    vrn_amplitude,
    vrn_amplitude_ratio,
    vrn_outputs,
    vrn_surface,
    weight_sets,
)
from amos_gym.figures.neural import FIGURES, draw_all, fig07, fig08, fig09, fig10, fig18, fig20

__all__ = [
    "FIGURES",
    "cpg_outputs",
    "cpg_weight_sweep",
    "draw_all",
    "fig07",
    "fig07_data",
    "fig08",
    "fig09",
    "fig10",
    "fig18",
    "fig20",
    "frequency_vs_modulation",
    "key_numbers",
    "modulated_sweep",
    "np3_truth_table",
    "np4_hysteresis",
    "np_hysteresis",
    "psn_outputs",
    "vrn_amplitude",
    "vrn_amplitude_ratio",
    "vrn_outputs",
    "vrn_surface",
    "weight_sets",
]
