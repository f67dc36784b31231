"""The search space of weight evolution: a subset of the controller's parameters, unit-scaled.

The parameters to search are named by group (``cpg``, ``psn``, ``vrn``, ``motor``, ``np1`` ..
``np4``) or by name pattern (``cpg.mod_*``, shell-style); the rest stay frozen at the start
values (the paper's by default, or a params-v1 / ``best.json`` file). Every searched parameter
is mapped linearly from its bounds to [0, 1], so that a strategy sees one scale; a point of the
unit cube always maps inside the bounds.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from amos_gym.control.policies import load_params
from amos_gym.neural import ParameterSet


def start_params(start: str | Path | None) -> ParameterSet:
    """The start values: ``None`` / ``"paper"`` (the paper's) or a params-v1 / best.json file."""
    if start is None or str(start) == "paper":
        return ParameterSet()
    path = Path(start)
    if not path.is_file():
        raise ValueError(f"search.start: no such file {str(start)!r} (or use 'paper')")
    return load_params(path)


class SearchSpace:
    """The searched parameters (``names``) of a base ParameterSet, scaled to [0, 1]."""

    def __init__(self, select: Sequence[str], base: ParameterSet | None = None) -> None:
        self.base = base if base is not None else ParameterSet()
        if isinstance(select, str):
            select = [select]
        groups = set(self.base.groups)
        names: list[str] = []
        for sel in select:
            if sel in groups:
                hit = list(self.base.names_of([sel]))
            else:
                hit = [n for n in self.base.names if fnmatch.fnmatchcase(n, sel)]
            if not hit:
                valid = ", ".join(sorted(groups))
                raise ValueError(
                    f"search.params: {sel!r} names no parameter (groups: {valid}; "
                    "or a name pattern such as 'cpg.mod_*')"
                )
            names += [n for n in hit if n not in names]
        self.names = tuple(n for n in self.base.names if n in names)  # the set's own order
        self.index = np.array([self.base.names.index(n) for n in self.names], dtype=np.intp)
        specs = [self.base.specs[i] for i in self.index]
        self.low = np.array([p.low for p in specs])
        self.high = np.array([p.high for p in specs])

    @property
    def dim(self) -> int:
        return len(self.names)

    def to_unit(self, values: np.ndarray) -> np.ndarray:
        """Searched values (..., k) -> unit coordinates, clipped into [0, 1] (a start value
        outside the bounds starts on the boundary)."""
        return np.clip((np.asarray(values) - self.low) / (self.high - self.low), 0.0, 1.0)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Unit coordinates (..., k) -> searched values inside the bounds."""
        return self.low + np.clip(np.asarray(u, dtype=float), 0.0, 1.0) * (self.high - self.low)

    def start(self) -> np.ndarray:
        """The start point in unit coordinates."""
        return self.to_unit(self.base.values[self.index])

    def rows(self, u: np.ndarray) -> np.ndarray:
        """Full parameter rows (B, P) of unit points (B, k)."""
        u = np.atleast_2d(np.asarray(u, dtype=float))
        if u.shape[1] != self.dim:
            raise ValueError(f"expected points of dimension {self.dim}, got shape {u.shape}")
        out = np.repeat(self.base.values[None], len(u), axis=0)
        out[:, self.index] = self.from_unit(u)
        return out

    def params(self, u: np.ndarray) -> ParameterSet:
        """The ParameterSet of one unit point."""
        ps = self.base.copy()
        ps.values = self.rows(u)[0]
        return ps
