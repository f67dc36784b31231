"""The five input neurons I1..I5 and the walking patterns of Table 1.

- I1: protective reflex (0 off, 1 on).
- I2: FTi inhibition, 0..1 (1 holds the FTi joints flexed: no lateral stepping).
- I3: phase switch of the PSN, 0 or 1 (lateral/diagonal walking to the right or the left).
- I4, I5: the y inputs of the left and right VRNs, -1..1 (sign and amplitude of the TC swing).

Where Table 1 allows "1 or 0" for I3 we use 1 (as in Figs. 14-15); where it allows any value
(reflex) we use the forward values. The curve-walking settings of Fig. 15 are extra presets.
"""

from __future__ import annotations

import numpy as np

INPUT_NAMES = ("I1", "I2", "I3", "I4", "I5")
INPUT_LOW = np.array([0.0, 0.0, 0.0, -1.0, -1.0])
INPUT_HIGH = np.array([1.0, 1.0, 1.0, 1.0, 1.0])

#: Table 1: action -> (I1, I2, I3, I4, I5)
PATTERNS: dict[str, tuple[float, float, float, float, float]] = {
    "forward": (0, 1, 1, -1, -1),
    "backward": (0, 1, 1, 1, 1),
    "turn_right": (0, 1, 1, -1, 1),
    "turn_left": (0, 1, 1, 1, -1),
    "marching": (0, 1, 1, 0, 0),
    "fdir": (0, 0, 0, -1, -1),
    "bdir": (0, 0, 0, 1, 1),
    "lar": (0, 0, 0, 0, 0),
    "fdil": (0, 0, 1, -1, -1),
    "bdil": (0, 0, 1, 1, 1),
    "lal": (0, 0, 1, 0, 0),
    "reflex": (1, 1, 1, -1, -1),
}
#: Fig. 15: forward/backward curve walking to the left/right
CURVES: dict[str, tuple[float, float, float, float, float]] = {
    "curve_fl": (0, 1, 1, -0.3, -0.8),
    "curve_fr": (0, 1, 1, -0.8, -0.3),
    "curve_bl": (0, 1, 1, 0.3, 0.8),
    "curve_br": (0, 1, 1, 0.8, 0.3),
}
ACTIONS = tuple(PATTERNS)


def pattern_inputs(name: str) -> np.ndarray:
    """The inputs (I1..I5) of a named pattern; unknown names list the valid ones."""
    key = name.lower()
    if key in PATTERNS:
        return np.array(PATTERNS[key], dtype=float)
    if key in CURVES:
        return np.array(CURVES[key], dtype=float)
    valid = ", ".join((*PATTERNS, *CURVES))
    raise ValueError(f"unknown walking pattern {name!r}; valid patterns: {valid}")


def check_inputs(inputs: np.ndarray, batch: int) -> np.ndarray:
    """Validate I1..I5: shape (5,) or (batch, 5), finite, inside the ranges of Table 1."""
    x = np.asarray(inputs, dtype=float)
    if x.shape == (5,):
        x = np.broadcast_to(x, (batch, 5))
    if x.shape != (batch, 5):
        raise ValueError(f"inputs I1..I5 must have shape (5,) or ({batch}, 5), got {x.shape}")
    if (x >= INPUT_LOW - 1e-9).all() and (x <= INPUT_HIGH + 1e-9).all():  # false for NaN
        return x
    if not np.all(np.isfinite(x)):
        raise ValueError("inputs I1..I5 contain NaN or inf")
    bad = (x < INPUT_LOW - 1e-9) | (x > INPUT_HIGH + 1e-9)
    if bad.any():
        j = int(np.argwhere(bad)[0, 1])
        raise ValueError(
            f"input {INPUT_NAMES[j]} out of range [{INPUT_LOW[j]}, {INPUT_HIGH[j]}]: "
            f"{x[bad.any(axis=1)][0, j]}"
        )
    return x
