"""Search strategies with one ask/tell interface and a complete, restorable state.

- :class:`CMAES`: CMA-ES through ``cma`` in the unit cube (bounds [0, 1]), with optional
  IPOP (population doubled at each restart) or BIPOP (alternating large and small population
  regimes, Hansen 2009) restarts;
- :class:`RandomSearch`: uniform points in the unit cube, the baseline that shows whether the
  others earn their keep;
- ENS3 (structure evolution) lives in :mod:`evolve.ens3` and has the same interface.

Fitness is maximised. ``ask()`` returns the candidates of one generation in a fixed order and
``tell(fitness)`` takes their fitness in that order. ``state()`` returns everything a strategy
needs to continue exactly (including pycma's use of NumPy's global random state, which is
seeded and saved), ``from_state`` restores it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import cma
import numpy as np


def _check_fitness(fitness: Sequence[float], n: int) -> np.ndarray:
    f = np.asarray(fitness, dtype=float)
    if f.shape != (n,):
        raise ValueError(f"tell() got {f.shape} fitness values for {n} candidates")
    if np.isnan(f).any():
        raise ValueError("tell() got NaN fitness values")
    return f


class Strategy:
    """The interface (see the module docstring)."""

    name = "strategy"
    generation: int
    best_x: Any
    best_f: float

    def ask(self) -> list[Any]:
        raise NotImplementedError

    def tell(self, fitness: Sequence[float]) -> None:
        raise NotImplementedError

    def state(self) -> dict[str, Any]:
        raise NotImplementedError

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> Strategy:
        raise NotImplementedError

    @property
    def spread(self) -> float:
        """A scalar of the search distribution for the logs (CMA-ES: sigma)."""
        return float("nan")


class RandomSearch(Strategy):
    """``popsize`` uniform points in [0, 1]^dim per generation."""

    name = "random"

    def __init__(self, dim: int, popsize: int = 8, seed: int = 0) -> None:
        if dim < 1 or popsize < 1:
            raise ValueError(f"RandomSearch needs dim >= 1 and popsize >= 1, got {dim}, {popsize}")
        self.dim, self.popsize = int(dim), int(popsize)
        self.rng = np.random.default_rng(seed)
        self.generation = 0
        self.best_x: np.ndarray | None = None
        self.best_f = -math.inf
        self._asked: np.ndarray | None = None

    def ask(self) -> list[np.ndarray]:
        self._asked = self.rng.uniform(0.0, 1.0, (self.popsize, self.dim))
        return list(self._asked)

    def tell(self, fitness: Sequence[float]) -> None:
        if self._asked is None:
            raise ValueError("tell() before ask()")
        f = _check_fitness(fitness, len(self._asked))
        i = int(np.argmax(f))
        if f[i] > self.best_f:
            self.best_f, self.best_x = float(f[i]), self._asked[i].copy()
        self._asked = None
        self.generation += 1

    def state(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "dim": self.dim,
            "popsize": self.popsize,
            "rng": self.rng.bit_generator.state,
            "generation": self.generation,
            "best_x": self.best_x,
            "best_f": self.best_f,
        }

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> RandomSearch:
        s = cls(state["dim"], state["popsize"])
        s.rng.bit_generator.state = state["rng"]
        s.generation, s.best_x, s.best_f = state["generation"], state["best_x"], state["best_f"]
        return s


class CMAES(Strategy):
    """CMA-ES (``cma``) on the unit cube, maximising, with optional IPOP/BIPOP restarts.

    ``x0`` is the start point (unit coordinates), ``sigma0`` the initial step size (unit
    scale), ``popsize`` the population (None: cma's default 4 + 3 ln n). ``restarts``:
    ``None``, ``"ipop"`` or ``"bipop"``, at most ``max_restarts`` times, when cma's own stop
    criteria fire (``tolfun``, ``tolx``, ... with cma's defaults).
    """

    name = "cmaes"

    def __init__(
        self,
        x0: np.ndarray,
        sigma0: float = 0.2,
        popsize: int | None = None,
        seed: int = 0,
        restarts: str | None = None,
        max_restarts: int = 4,
    ) -> None:
        if not sigma0 > 0:
            raise ValueError(f"strategy.sigma0: must be > 0, got {sigma0}")
        if restarts not in (None, "ipop", "bipop"):
            raise ValueError(
                f"strategy.restarts: must be null, 'ipop' or 'bipop', got {restarts!r}"
            )
        self.x0 = np.asarray(x0, dtype=float)
        self.dim = len(self.x0)
        if self.dim < 2:
            raise ValueError("CMA-ES needs at least 2 searched parameters")
        self.sigma0 = float(sigma0)
        self.default_popsize = int(popsize) if popsize else 4 + int(3 * math.log(self.dim))
        self.seed = int(seed)
        self.restarts = restarts
        self.max_restarts = int(max_restarts)
        self.n_restarts = 0
        self.large_popsize = self.default_popsize
        self.budget = {"large": 0, "small": 0}  # evaluations per BIPOP regime
        self.regime = "large"
        self.rng = np.random.default_rng(seed)  # restart draws (BIPOP)
        self.generation = 0
        self.evaluations = 0
        self.best_x: np.ndarray | None = None
        self.best_f = -math.inf
        self._asked: list[np.ndarray] | None = None
        self.es = self._new(self.x0, self.sigma0, self.default_popsize, self.seed)

    def _new(
        self, x0: np.ndarray, sigma0: float, popsize: int, seed: int
    ) -> cma.CMAEvolutionStrategy:
        opts = {
            "bounds": [0.0, 1.0],
            "popsize": int(popsize),
            "seed": int(seed) + 1,  # cma treats seed 0 as "random"
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
        }
        np.random.seed(int(seed) % 2**32)  # noqa: NPY002 (pycma samples from the global one)
        return cma.CMAEvolutionStrategy(list(np.clip(x0, 0.0, 1.0)), sigma0, opts)

    def ask(self) -> list[np.ndarray]:
        self._asked = [np.asarray(x, dtype=float) for x in self.es.ask()]
        return [x.copy() for x in self._asked]

    def tell(self, fitness: Sequence[float]) -> None:
        if self._asked is None:
            raise ValueError("tell() before ask()")
        f = _check_fitness(fitness, len(self._asked))
        self.es.tell(self._asked, list(-f))  # cma minimises
        i = int(np.argmax(f))
        if f[i] > self.best_f:
            self.best_f, self.best_x = float(f[i]), self._asked[i].copy()
        self.evaluations += len(f)
        self.budget[self.regime] += len(f)
        self._asked = None
        self.generation += 1
        if self.restarts and self.es.stop() and self.n_restarts < self.max_restarts:
            self._restart()

    def _restart(self) -> None:
        self.n_restarts += 1
        seed = self.seed + 1000 * self.n_restarts
        x0 = self.rng.uniform(0.0, 1.0, self.dim)
        if self.restarts == "ipop" or self.budget["large"] <= self.budget["small"]:
            self.regime = "large"
            self.large_popsize *= 2
            self.es = self._new(x0, self.sigma0, self.large_popsize, seed)
        else:  # BIPOP small regime: a smaller random population and step size
            self.regime = "small"
            u = float(self.rng.uniform())
            ratio = 0.5 * self.large_popsize / self.default_popsize
            popsize = max(2, int(self.default_popsize * ratio ** (u * u)))
            sigma = self.sigma0 * 10 ** (-2 * float(self.rng.uniform()))
            self.es = self._new(x0, sigma, popsize, seed)

    @property
    def spread(self) -> float:
        return float(self.es.sigma)

    def state(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "es": self.es,  # pickled with the checkpoint
            "np_global": np.random.get_state(),  # noqa: NPY002 (pycma's generator)
            "rng": self.rng.bit_generator.state,
            **{
                k: getattr(self, k)
                for k in (
                    "x0", "sigma0", "default_popsize", "seed", "restarts", "max_restarts",
                    "n_restarts", "large_popsize", "budget", "regime", "generation",
                    "evaluations", "best_x", "best_f",
                )
            },
        }  # fmt: skip

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> CMAES:
        s = cls.__new__(cls)
        for k, v in state.items():
            if k not in ("name", "np_global", "rng"):
                setattr(s, k, v)
        s.dim = len(s.x0)
        s.budget = dict(s.budget)
        s.rng = np.random.default_rng()
        s.rng.bit_generator.state = state["rng"]
        s._asked = None
        np.random.set_state(state["np_global"])  # noqa: NPY002 (pycma's generator)
        return s


STRATEGIES = {"cmaes": CMAES, "random": RandomSearch}
