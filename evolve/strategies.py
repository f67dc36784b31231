"""Search strategies: one interface, a registry by name, a complete and restorable state.

- :class:`CMAES`: CMA-ES through ``cma`` in the unit cube (bounds [0, 1]), with optional
  IPOP (population doubled at each restart) or BIPOP (alternating large and small population
  regimes, Hansen 2009) restarts;
- :class:`RandomSearch`: uniform points in the unit cube, the baseline that shows whether the
  others earn their keep;
- :class:`evolve.ens3.ENS3` (structure evolution) is a strategy of the same interface.

The interface (:class:`Strategy`; fitness is maximised) follows evosax's init / ask / tell
with an explicit state: ``ask()`` returns the candidates of one generation in a fixed order,
``tell(fitness)`` takes their fitness in that order (and returns None); ``state()`` returns
everything a strategy needs to continue exactly (including pycma's use of NumPy's global
random state, which is seeded and saved) and ``from_state(state, problem)`` restores it.

What a run (:mod:`evolve.run`) needs beyond that is a method too, so that the run never asks
which strategy it holds: ``create(settings, problem)`` builds one from its config section,
``phenotype(x)`` turns a candidate into what :func:`amos_gym.rollout.evaluate` takes,
``leader()`` names the candidate the last generation's selection ranks first,
``rank_key(x, fitness)`` orders candidates across generations (higher is better),
``best_meta`` / ``export`` / ``searched`` write ``best.json`` and ``spread`` the progress
column. ``check(cfg)`` adds the strategy's own checks of a config.

A strategy is one class with a ``name``, a ``Settings`` model (its config section: a
:class:`StrategySettings` with ``name: Literal[...]``) and the decorator :func:`register`;
:data:`STRATEGIES` maps ``strategy.name`` to the class, and the config's ``strategy`` section
is the union of the registered ``Settings``.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any, ClassVar, Literal

import cma
import numpy as np
from pydantic import Field

from amos_gym.config import PathError, StrictModel
from amos_gym.neural import Network, ParameterSet
from evolve.space import SearchSpace, start_params

#: what ``check`` receives: an :class:`evolve.config.EvolveConfig` (not imported: that module
#: builds its ``strategy`` section from this registry)
EvolveConfig = Any

#: strategy name -> class (filled by :func:`register`)
STRATEGIES: dict[str, type[Strategy]] = {}


def register(cls: type[Strategy]) -> type[Strategy]:
    """Class decorator: ``STRATEGIES[cls.name] = cls`` (its ``Settings`` must say the name)."""
    if cls.Settings.model_fields["name"].default != cls.name:
        raise TypeError(f"{cls.__name__}.Settings.name must default to {cls.name!r}")
    STRATEGIES[cls.name] = cls
    return cls


def _check_fitness(fitness: Sequence[float], n: int) -> np.ndarray:
    f = np.asarray(fitness, dtype=float)
    if f.shape != (n,):
        raise ValueError(f"tell() got {f.shape} fitness values for {n} candidates")
    if np.isnan(f).any():
        raise ValueError("tell() got NaN fitness values")
    return f


@dataclass
class Problem:
    """What a strategy of a run searches: the start parameters (``base``), the config's
    ``search`` section (``params``, ``frozen``, ``empty``), the robot and the run's seed."""

    base: ParameterSet
    search: Any  # evolve.config.SearchSection
    robot: str
    seed: int = 0

    @cached_property
    def space(self) -> SearchSpace:
        return SearchSpace(self.search.params, self.base)


class StrategySettings(StrictModel):
    """A strategy's config section (``strategy:`` in the YAML); ``name`` selects it."""

    name: str


class Strategy(ABC):
    """The interface (see the module docstring)."""

    name: ClassVar[str] = "strategy"
    Settings: ClassVar[type[StrategySettings]] = StrategySettings
    generation: int
    #: what a run searches (None when the strategy is used on its own)
    problem: Problem | None = None

    # -- the optimiser --------------------------------------------------------------------
    @abstractmethod
    def ask(self) -> list[Any]:
        """The candidates of this generation, in a fixed order."""

    @abstractmethod
    def tell(self, fitness: Sequence[float]) -> None:
        """Their fitness in the order of :meth:`ask` (higher is better)."""

    @abstractmethod
    def state(self) -> dict[str, Any]:
        """Everything needed to continue exactly (picklable)."""

    @classmethod
    @abstractmethod
    def from_state(cls, state: dict[str, Any], problem: Problem | None = None) -> Strategy:
        """The strategy :meth:`state` saved, continuing where it stood."""

    @abstractmethod
    def leader(self) -> tuple[Any, float]:
        """(the candidate the last :meth:`tell`'s selection ranks first, its fitness)."""

    # -- a run's view -------------------------------------------------------------------------
    @classmethod
    @abstractmethod
    def create(cls, settings: Any, problem: Problem) -> Strategy:
        """A new strategy from its config section."""

    @classmethod
    def check(cls, cfg: EvolveConfig) -> None:
        """Checks of a whole config that only this strategy needs (raise ``PathError``)."""
        return None

    def phenotype(self, x: Any) -> ParameterSet | Network:
        """What :func:`amos_gym.rollout.evaluate` takes for the candidate ``x`` (without a
        problem: ``x`` itself)."""
        return x if self.problem is None else self.problem.space.params(x)

    def rank_key(self, x: Any, fitness: float) -> tuple[float, ...]:
        """Orders candidates across generations: a run's best is the one with the highest
        key (first come on ties)."""
        return (float(fitness),)

    def best_meta(self, x: Any, fitness: float) -> dict[str, Any]:
        """What ``best.json``'s meta records besides the fitness."""
        return {}

    def export(self, x: Any) -> tuple[ParameterSet, Network | None]:
        """(the parameters, the network or None) that ``best.json`` holds for ``x``."""
        return self.phenotype(x), None

    @property
    def searched(self) -> list[str] | str:
        """What is searched, for ``best.json``."""
        return list(self.problem.space.names) if self.problem is not None else []

    @property
    def spread(self) -> float:
        """A scalar of the search distribution for the logs (CMA-ES: sigma)."""
        return float("nan")


def _space(cfg: EvolveConfig) -> SearchSpace:
    try:
        return SearchSpace(cfg.search.params, start_params(cfg.search.start))
    except ValueError as e:
        raise PathError("search.params", str(e).removeprefix("search.params: ")) from None


def _popsize(default: int = 8) -> Any:
    return Field(default, strict=True, ge=2, description="candidates per generation")


class RandomSettings(StrategySettings):
    """``strategy: {name: random}``: uniform points of the unit cube."""

    name: Literal["random"] = "random"
    popsize: int = _popsize()


class CMAESSettings(StrategySettings):
    """``strategy: {name: cmaes}``: CMA-ES in the unit cube of the searched parameters."""

    name: Literal["cmaes"] = "cmaes"
    popsize: int = _popsize()
    sigma0: float = Field(0.2, strict=True, gt=0, description="initial step size (unit scale)")
    restarts: Literal["ipop", "bipop"] | None = Field(
        None, description="restart scheme when cma's stop criteria fire (null: none)"
    )
    max_restarts: int = Field(4, strict=True, ge=0, description="most restarts")


@register
class RandomSearch(Strategy):
    """``popsize`` uniform points in [0, 1]^dim per generation."""

    name = "random"
    Settings = RandomSettings

    def __init__(self, dim: int, popsize: int = 8, seed: int = 0) -> None:
        if dim < 1 or popsize < 1:
            raise ValueError(f"RandomSearch needs dim >= 1 and popsize >= 1, got {dim}, {popsize}")
        self.dim, self.popsize = int(dim), int(popsize)
        self.rng = np.random.default_rng(seed)
        self.generation = 0
        self.best_x: np.ndarray | None = None
        self.best_f = -math.inf
        self._asked: np.ndarray | None = None
        self._leader: tuple[np.ndarray, float] | None = None

    @classmethod
    def create(cls, settings: RandomSettings, problem: Problem) -> RandomSearch:
        s = cls(problem.space.dim, settings.popsize, problem.seed)
        s.problem = problem
        return s

    @classmethod
    def check(cls, cfg: EvolveConfig) -> None:
        _space(cfg)

    def ask(self) -> list[np.ndarray]:
        self._asked = self.rng.uniform(0.0, 1.0, (self.popsize, self.dim))
        return list(self._asked)

    def leader(self) -> tuple[np.ndarray, float]:
        if self._leader is None:
            raise RuntimeError("leader() before tell()")
        return self._leader[0].copy(), self._leader[1]

    def tell(self, fitness: Sequence[float]) -> None:
        if self._asked is None:
            raise ValueError("tell() before ask()")
        f = _check_fitness(fitness, len(self._asked))
        i = int(np.argmax(f))
        self._leader = (self._asked[i].copy(), float(f[i]))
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
    def from_state(cls, state: dict[str, Any], problem: Problem | None = None) -> RandomSearch:
        s = cls(state["dim"], state["popsize"])
        s.rng.bit_generator.state = state["rng"]
        s.generation, s.best_x, s.best_f = state["generation"], state["best_x"], state["best_f"]
        s.problem = problem
        return s


@register
class CMAES(Strategy):
    """CMA-ES (``cma``) on the unit cube, maximising, with optional IPOP/BIPOP restarts.

    ``x0`` is the start point (unit coordinates), ``sigma0`` the initial step size (unit
    scale), ``popsize`` the number of candidates per generation (None: cma's default
    4 + 3 ln n). ``restarts``: ``None``, ``"ipop"`` or ``"bipop"``, at most ``max_restarts``
    times, when cma's own stop criteria fire (``tolfun``, ``tolx``, ... with cma's defaults).
    """

    name = "cmaes"
    Settings = CMAESSettings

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
        self._leader: tuple[np.ndarray, float] | None = None
        self.es = self._new(self.x0, self.sigma0, self.default_popsize, self.seed)

    @classmethod
    def create(cls, settings: CMAESSettings, problem: Problem) -> CMAES:
        s = settings
        es = cls(problem.space.start(), s.sigma0, s.popsize, problem.seed, s.restarts,
                 s.max_restarts)  # fmt: skip
        es.problem = problem
        return es

    @classmethod
    def check(cls, cfg: EvolveConfig) -> None:
        if _space(cfg).dim < 2:
            raise PathError("search.params", "CMA-ES needs at least 2 searched parameters")

    def leader(self) -> tuple[np.ndarray, float]:
        if self._leader is None:
            raise RuntimeError("leader() before tell()")
        return self._leader[0].copy(), self._leader[1]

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
        self._leader = (self._asked[i].copy(), float(f[i]))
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
    def from_state(cls, state: dict[str, Any], problem: Problem | None = None) -> CMAES:
        s = cls.__new__(cls)
        for k, v in state.items():
            if k not in ("name", "np_global", "rng"):
                setattr(s, k, v)
        s.dim = len(s.x0)
        s.budget = dict(s.budget)
        s.rng = np.random.default_rng()
        s.rng.bit_generator.state = state["rng"]
        s._asked = None
        s._leader = None
        s.problem = problem
        np.random.set_state(state["np_global"])  # noqa: NPY002 (pycma's generator)
        return s
