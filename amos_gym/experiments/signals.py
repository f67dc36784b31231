"""Helpers on per-step signals of a :class:`~amos_gym.rollout.Trace`, shared by the experiments
and the figures: when a signal is on, what the policy read, how often a unit switched."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from amos_gym.contract import IR_NAMES
from amos_gym.rollout import Trace


def first(mask: np.ndarray, start: int = 0) -> int:
    """Index of the first True of ``mask`` at or after ``start``; -1 if none."""
    idx = np.flatnonzero(np.asarray(mask)[max(start, 0) :])
    return int(idx[0]) + max(start, 0) if idx.size else -1


def intervals(x: np.ndarray, threshold: float = 0.5, above: bool = True) -> list[tuple[int, int]]:
    """(first, last + 1) step of every run where ``x > threshold`` (``above``) or ``<``."""
    on = np.asarray(x) > threshold if above else np.asarray(x) < threshold
    edges = np.flatnonzero(np.diff(np.r_[0, on.astype(np.int8), 0]))
    return [(int(s), int(e)) for s, e in zip(edges[::2], edges[1::2], strict=True)]


def segments(labels: Sequence[str]) -> list[tuple[str, int, int]]:
    """(label, start, stop) of the runs of equal ``labels`` (a pattern schedule)."""
    out: list[tuple[str, int, int]] = []
    start = 0
    for k in range(1, len(labels) + 1):
        if k == len(labels) or labels[k] != labels[start]:
            out.append((labels[start], start, k))
            start = k
    return out


def taken_in(trace: Trace, group: str) -> np.ndarray:
    """The ``group`` observation that the policy took in at each step, (T, k): row k is the
    observation after step k - 1. Row 0 (the reset observation, not in the Trace) is NaN."""
    obs = np.asarray(trace.observations[group], dtype=float)
    out = np.full_like(obs, np.nan)
    out[1:] = obs[:-1]
    return out


def ir(trace: Trace, name: str, taken: bool = False) -> np.ndarray:
    """IR reading ``name`` (``"RP"`` or ``"IR_RP"``) per step, (T,): after each step, or, with
    ``taken``, the one the policy took in at that step (see :func:`taken_in`)."""
    j = IR_NAMES.index(name.removeprefix("IR_"))
    obs = taken_in(trace, "ir") if taken else np.asarray(trace.observations["ir"], dtype=float)
    return obs[:, j]


#: The preprocessing outputs whose switches :func:`count_switches` counts.
SWITCH_SIGNALS = ("NP4.o1", "NP4.o2", "NP3", "NP3.L2", "NP3.R2")


def count_switches(signals: Mapping[str, np.ndarray]) -> dict[str, int]:
    """Switches of the preprocessing outputs (arrays over time) present in ``signals``.

    NP4 outputs (tanh): sign changes; NP3 and its input units (sigmoid): crossings of 0.5.
    ``"NP4"`` is the total of both NP4 outputs.
    """
    out: dict[str, int] = {}
    for k in SWITCH_SIGNALS:
        if k not in signals:
            continue
        s = np.asarray(signals[k], dtype=float) > (0.0 if k.startswith("NP4") else 0.5)
        out[k] = int(np.count_nonzero(s[1:] != s[:-1]))
    out["NP4"] = out.get("NP4.o1", 0) + out.get("NP4.o2", 0)
    return out


def sensor_stream(trace: Trace) -> np.ndarray:
    """The sensor vector (``SENSOR_NAMES`` order) that a sensor-driven policy took in at each
    step from the second on, (T - 1, 8): the recorded ``ud`` and ``ir`` observations."""
    from amos_gym.contract import SENSOR_NAMES

    ud = np.asarray(trace.observations["ud"], dtype=float)[:-1, 0]
    irs = np.asarray(trace.observations["ir"], dtype=float)[:-1]
    cols = {"UD": ud, **{f"IR_{n}": irs[:, j] for j, n in enumerate(IR_NAMES)}}
    return np.clip(np.stack([cols[n] for n in SENSOR_NAMES], axis=1), 0.0, 1.0)
