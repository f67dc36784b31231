"""ENS3: evolution of neural structures, applied to a part of the controller's own network.

ENS3 ("evolution of neural systems by stochastic synthesis"; Dieckmann 1995, Pasemann et
al.; used by Pasemann's group for the robot controllers this project reproduces) evolves
additive discrete-time networks of any size and connectivity. Its principle:

- **variation of structure and parameters together**: neurons and synapses are inserted and
  deleted, weights and biases perturbed, each operator with its own probability;
- **no crossover**: an offspring is a varied copy of one parent;
- **a size penalty**: a cost per neuron and per synapse is subtracted from the fitness used
  for selection, so that of two equally good networks the smaller one wins (small networks
  stay analysable);
- **rank-based stochastic selection**: the number of offspring of an individual depends
  only on its rank in the population, drawn at random.

Here the genome is the :class:`amos_gym.neural.Network` graph itself, so an evolved network
runs unchanged in the controllers and in :func:`amos_gym.rollout.evaluate`.

Terms used below:

- *frozen*: the neurons named by the ``frozen`` mask (module names or neuron names); their
  records (transfer, bias, initial output), their incoming synapses and the modulations of
  those synapses are never touched, and no synapse is added into them. Synapses *from* frozen
  neurons into evolvable ones may be added.
- *evolvable*: every other neuron; new neurons are evolvable.
- *evolvable synapse*: a synapse whose post is evolvable (it may start at a frozen neuron).
- *protected*: evolvable neurons that are never deleted (their bias and incoming synapses
  still evolve): the ``protected`` argument (e.g. the outputs a task reads), input units, and,
  implicitly, every neuron that feeds a frozen neuron or modulates a frozen synapse (deleting
  it would delete a frozen synapse).
- *hidden*: evolvable, non-input, unprotected neurons (the deletable ones). The size of a
  network is ``(hidden neurons, evolvable synapses)`` (:func:`network_size`).

Operators (applied to a copy of the parent in this order, each with its probability, whose
default is in :class:`ENS3Config`; an offspring that came out unchanged is varied again, up to
10 times):

========================  ==================================================================
``p_delete_neuron``       delete a random hidden neuron (with its synapses)
``p_delete_synapse``      delete a random evolvable synapse
``p_insert_neuron``       a new neuron ``ens3.n<k>`` (transfer drawn from ``transfers``, bias
                          ~ N(0, init_std), module ``module`` or its post's); with ``p_split``
                          it splits an evolvable synapse pre -> post into pre -> new
                          (weight 1) -> post (the old weight), else it gets one synapse from a
                          random neuron and one into a random evolvable non-input neuron,
                          weights ~ N(0, init_std)
``p_insert_synapse``      a new synapse between a random pre (any neuron) and a random
                          evolvable non-input post, weight ~ N(0, init_std)
``p_weight``              per evolvable synapse: weight += N(0, sigma)
``p_bias``                per evolvable non-input neuron: bias += N(0, sigma)
========================  ==================================================================

Every weight and bias an operator writes is a plain constant ``Ref(None, 0, c)`` clipped to
``[-w_max, w_max]``; a parameter reference (``Ref("np3.b_o")``) is resolved with ``params``
when first perturbed. ``max_hidden`` and ``max_synapses`` bound the size (insertions are
skipped at the limit). Modulations are never added or perturbed; they go with their synapse.

Selection (one generation, after :meth:`ENS3.tell`): the N = ``popsize`` individuals are ranked by
penalised fitness ``raw - neuron_cost * hidden - synapse_cost * synapses`` (higher is better;
ties: the smaller network, then the earlier one). The ``elite`` best (0: off) pass unchanged
and keep their fitness (``reevaluate_elite``: measured again, for noisy tasks). The other
N - elite places are offspring: rank r (0 = best) expects ``s - 2 (s - 1) r / (N - 1)``
(linear ranking with selection pressure ``s`` in [1, 2], scaled to the free places), and the
counts are drawn by stochastic universal sampling with the run's generator. ENS3 proper lets
every selected parent survive beside its offspring; here only the elite do (offspring-only
with elitism), which keeps each generation's batch of new candidates full. Generation 0 is the
initial network(s) and varied copies of them.
"""

from __future__ import annotations

import copy
import hashlib
import math
from collections import Counter
from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator

from amos_gym.config import PathError
from amos_gym.neural.emptied import empty_modules, module_outputs, resting_outputs
from amos_gym.neural.graph import Network, Ref
from amos_gym.neural.params import ParameterSet
from evolve.strategies import EvolveConfig, Problem, Strategy, StrategySettings, register

__all__ = [
    "ENS3",
    "NEW_TRANSFERS",
    "ENS3Config",
    "ENS3Settings",
    "empty_modules",
    "group_by_topology",
    "network_size",
    "resting_outputs",
    "topology_key",
]

#: transfer functions a new neuron may get
NEW_TRANSFERS = ("linear", "tanh", "sigmoid")
#: name prefix of the neurons ENS3 inserts
PREFIX = "ens3.n"
STATE_FORMAT = "amos-gym/ens3-state-v1"
_RETRIES = 10


def _f(default: float, doc: str, **bounds: float) -> Any:
    return Field(default, strict=True, description=doc, **bounds)


def _i(default: int, doc: str, low: int) -> Any:
    return Field(default, strict=True, ge=low, description=doc)


class ENS3Config(BaseModel):
    """Settings of an ENS3 run (see the module docstring for each operator): the one place of
    their names, types, bounds and defaults. The ``ens3`` strategy section of an evolution
    config is this model with ``name: ens3`` (:class:`evolve.config.ENS3Settings`)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    popsize: int = _i(8, "N, individuals per generation", 2)
    selection_pressure: float = _f(1.5, "s in [1, 2]: expected offspring of the best", ge=1, le=2)
    elite: int = _i(1, "best individuals passed on unchanged (0: no elitism); < popsize", 0)
    reevaluate_elite: bool = Field(
        False, strict=True, description="measure the elite again each generation (noisy tasks)"
    )
    p_insert_neuron: float = _f(0.05, "probability of a neuron insertion", ge=0, le=1)
    p_split: float = _f(0.5, "share of neuron insertions that split a synapse", ge=0, le=1)
    p_delete_neuron: float = _f(0.05, "probability of a neuron deletion", ge=0, le=1)
    p_insert_synapse: float = _f(0.2, "probability of a synapse insertion", ge=0, le=1)
    p_delete_synapse: float = _f(0.1, "probability of a synapse deletion", ge=0, le=1)
    p_weight: float = _f(0.2, "per evolvable synapse: probability of a perturbation", ge=0, le=1)
    p_bias: float = _f(0.2, "per evolvable neuron: probability of a perturbation", ge=0, le=1)
    sigma: float = _f(0.3, "std of a perturbation", ge=0)
    init_std: float = _f(1.0, "std of a new weight or bias", ge=0)
    w_max: float = _f(10.0, "weights and biases are clipped to [-w_max, w_max]", gt=0)
    max_hidden: int = _i(20, "most hidden neurons", 0)
    max_synapses: int = _i(200, "most evolvable synapses", 0)
    neuron_cost: float = _f(0.01, "size cost per hidden neuron, in fitness units", ge=0)
    synapse_cost: float = _f(0.001, "size cost per evolvable synapse, in fitness units", ge=0)
    transfers: tuple[Literal[NEW_TRANSFERS], ...] = Field(
        ("tanh",), min_length=1, description="transfer functions a new neuron may get"
    )
    module: str | None = Field(
        None, description="module of new neurons; null: the module of the neuron they feed"
    )
    self_connections: bool = Field(
        True, strict=True, description="may a synapse insertion add w_ii?"
    )

    @field_validator("transfers", mode="before")
    @classmethod
    def _one_transfer(cls, v: Any) -> Any:
        return (v,) if isinstance(v, str) else v

    @field_validator("elite")
    @classmethod
    def _elite_below_popsize(cls, v: int, info: ValidationInfo) -> int:
        n = info.data.get("popsize")
        if n is not None and v >= n:
            raise ValueError(f"must be < popsize ({n}), got {v}")
        return v


# -- topology and size -------------------------------------------------------------------------
def topology_key(net: Network) -> str:
    """A stable hash of the topology (what :func:`~amos_gym.neural.graph.topology_difference`
    compares): neuron names, transfers and initial outputs, synapse keys, modulation keys.
    Equal keys: the networks can be evaluated together as one batch."""
    neurons = sorted(
        (n.name, n.transfer, "None" if n.init is None else repr(float(n.init) + 0.0))
        for n in net.neurons.values()
    )
    mods = sorted(Counter((m.pre, m.post, m.modulator) for m in net.modulations).items())
    text = repr((neurons, sorted(net.synapses), mods))
    return hashlib.blake2b(text.encode(), digest_size=16).hexdigest()


def group_by_topology(nets: Sequence[Network]) -> list[list[int]]:
    """Indices of ``nets`` grouped by topology, groups in order of first appearance."""
    groups: dict[str, list[int]] = {}
    for i, net in enumerate(nets):
        groups.setdefault(topology_key(net), []).append(i)
    return list(groups.values())


def network_size(
    net: Network, evolvable: Callable[[str], bool], protected: Collection[str] = ()
) -> tuple[int, int]:
    """(hidden neurons, evolvable synapses) of ``net``.

    ``evolvable(name)`` tells an evolvable neuron (e.g. :meth:`ENS3.is_evolvable`); hidden
    neurons are evolvable, not input units and not in ``protected``; evolvable synapses are
    those whose post is evolvable.
    """
    hidden = sum(
        1
        for n in net.neurons.values()
        if n.transfer != "input" and n.name not in protected and evolvable(n.name)
    )
    synapses = sum(1 for _, post in net.synapses if evolvable(post))
    return hidden, synapses


def _resolve(names: Iterable[str], net: Network, what: str) -> frozenset[str]:
    """Neuron names from a mixture of module names and neuron names."""
    if isinstance(names, str):
        raise ValueError(f"{what} must be a collection of names, not the string {names!r}")
    names = list(names)
    modules = {n.module for n in net.neurons.values()}
    unknown = sorted(n for n in names if n not in modules and n not in net.neurons)
    if unknown:
        raise ValueError(
            f"unknown {what} module or neuron name(s) {unknown}; modules: {sorted(modules)}"
        )
    wanted = set(names)
    return frozenset(n.name for n in net.neurons.values() if n.module in wanted or n.name in wanted)


class ENS3Settings(ENS3Config, StrategySettings):
    """``strategy: {name: ens3, ...}``: :class:`ENS3Config` and the name."""

    name: Literal["ens3"] = "ens3"


# -- the strategy ------------------------------------------------------------------------------
@register
class ENS3(Strategy):
    """ENS3 as a :class:`~evolve.strategies.Strategy` (fitness is maximised); a candidate is a
    :class:`~amos_gym.neural.Network`.

    ``initial``: the starting network, or a sequence of up to N networks (the population is
    filled up with varied copies of them, cyclically). ``frozen``: module or neuron names
    (see the module docstring). ``seed``: the one source of randomness
    (``np.random.default_rng(seed)``). ``protected``: module or neuron names never deleted.
    ``params``: values of the parameters the evolvable part refers to (a ParameterSet or a
    mapping; None: the defaults of :class:`amos_gym.neural.ParameterSet`).

    In a run (:meth:`create`), the initial network is the robot's sensor-driven network with
    the ``search.empty`` modules emptied, ``search.frozen`` frozen and the motor neurons
    protected; its best is the individual its own selection ranks first (penalised fitness,
    then the smaller network), so the size cost reaches ``best.json``.
    """

    name = "ens3"
    Settings = ENS3Settings

    def __init__(
        self,
        initial: Network | Sequence[Network],
        config: ENS3Config | None = None,
        frozen: Iterable[str] = (),
        seed: int = 0,
        *,
        protected: Iterable[str] = (),
        params: Mapping[str, float] | None = None,
    ) -> None:
        cfg = ENS3Config() if config is None else config
        if not isinstance(cfg, ENS3Config):
            raise ValueError(f"config must be an ENS3Config, got {type(cfg).__name__}")
        nets = [initial] if isinstance(initial, Network) else list(initial)
        if not nets or not all(isinstance(n, Network) for n in nets):
            raise ValueError("initial must be a Network or a non-empty sequence of Networks")
        if len(nets) > cfg.popsize:
            raise ValueError(f"got {len(nets)} initial networks for a popsize of {cfg.popsize}")
        first = nets[0]
        self.config = cfg
        self.seed = int(seed)
        self._frozen = _resolve(frozen, first, "frozen")
        if cfg.module is not None and cfg.module in {first.neurons[k].module for k in self._frozen}:
            raise ValueError(f"ENS3Config.module {cfg.module!r} is a frozen module")
        self._check_frozen_equal(first, nets)
        self._protected = self._implicit(first) | _resolve(protected, first, "protected")
        self._values = self._param_values(nets, params)
        self._rng = np.random.default_rng(self.seed)
        self._next_id = 0
        self._generation = 0
        self._evaluations = 0
        self._best: Network | None = None
        self._best_raw = math.nan
        self._best_pen = math.nan
        self._leader: tuple[Network, float] | None = None
        pop = [n.copy() for n in nets]
        pop += [self._vary(nets[i % len(nets)]) for i in range(len(nets), cfg.popsize)]
        self._pop = pop
        self._raw = np.full(cfg.popsize, np.nan)
        self._todo = np.ones(cfg.popsize, dtype=bool)

    # -- a run's view ---------------------------------------------------------------------
    @classmethod
    def create(cls, settings: ENS3Config, problem: Problem) -> ENS3:
        from amos_gym.contract import motor_names
        from amos_gym.neural import build_network
        from amos_gym.robots import get_robot

        n_legs = get_robot(problem.robot).n_legs
        net, _ = build_network(n_legs, sensor_driven=True)
        outputs = None
        if problem.search.empty and problem.search.empty_outputs == "rest":
            outputs = resting_outputs(n_legs, module_outputs(net, problem.search.empty),
                                      problem.base)  # fmt: skip
        net = empty_modules(net, problem.search.empty, outputs)
        frozen = problem.search.frozen
        es = cls(
            net,
            ENS3Config(**settings.model_dump(exclude={"name"})),
            frozen=[frozen] if isinstance(frozen, str) else frozen,
            seed=problem.seed,
            # the controller reads the motor neurons: never delete them when the motor evolves
            protected=[m for m in motor_names(n_legs) if m in net.neurons],
            params=problem.base.to_dict(),
        )
        es.problem = problem
        return es

    @classmethod
    def check(cls, cfg: EvolveConfig) -> None:
        if not isinstance(cfg.task.env_id, str) and len(cfg.task.env_id) != 1:
            raise PathError("task.env_id", "ens3 evolves one robot's network; give one id")
        if cfg.task.controller != "sensor":
            raise PathError(
                "task.controller", "ens3 evolves the sensor-driven network; set controller: sensor"
            )

    def phenotype(self, x: Network) -> Network:
        return x

    def rank_key(self, x: Network, fitness: float) -> tuple[float, ...]:
        """(penalised fitness, minus the size): what the selection ranks by."""
        return (self.penalised(fitness, x), -float(sum(self.size(x))))

    def best_meta(self, x: Network, fitness: float) -> dict[str, Any]:
        score = self.penalised(fitness, x)
        hidden, synapses = self.size(x)
        return {
            "selection_score": score,
            "size_cost": float(fitness) - score,
            "hidden_neurons": hidden,
            "evolvable_synapses": synapses,
        }

    def export(self, x: Network) -> tuple[ParameterSet, Network]:
        return (self.problem.base if self.problem is not None else ParameterSet()), x

    @property
    def searched(self) -> str:
        return "structure"

    @property
    def spread(self) -> float:
        """The size of the best network (hidden neurons + evolvable synapses)."""
        return math.nan if self._best is None else float(sum(self.size(self._best)))

    def leader(self) -> tuple[Network, float]:
        """(a copy of the individual the last selection ranked first, its raw fitness)."""
        if self._leader is None:
            raise RuntimeError("leader() before tell()")
        return self._leader[0].copy(), self._leader[1]

    # -- set-up checks ----------------------------------------------------------------------
    def _check_frozen_equal(self, first: Network, nets: list[Network]) -> None:
        ref = self.frozen_part(first)
        for i, net in enumerate(nets[1:], start=1):
            if self.frozen_part(net) != ref:
                raise ValueError(f"initial network {i} differs from network 0 in its frozen part")

    def _implicit(self, net: Network) -> frozenset[str]:
        """Evolvable neurons whose deletion would delete a frozen synapse, and input units."""
        fz = self._frozen
        keep = {pre for pre, post in net.synapses if post in fz}
        keep |= {x for m in net.modulations if m.post in fz for x in (m.pre, m.modulator)}
        keep |= {n.name for n in net.neurons.values() if n.transfer == "input"}
        return frozenset(keep - fz)

    def _param_values(
        self, nets: list[Network], params: Mapping[str, float] | None
    ) -> dict[str, float]:
        """The values of the parameters referred to by the evolvable weights and biases."""
        used: set[str] = set()
        for net in nets:
            used |= {s.weight.param for k, s in net.synapses.items() if k[1] not in self._frozen}
            used |= {n.bias.param for n in net.neurons.values() if n.name not in self._frozen}
        used.discard(None)
        if not used:
            return {}
        if params is None:
            from amos_gym.neural.params import ParameterSet

            params = ParameterSet()
        missing = sorted(p for p in used if p not in params)
        if missing:
            raise ValueError(f"params has no value for the evolvable part's parameters {missing}")
        return {p: float(params[p]) for p in sorted(used)}

    # -- the masks ------------------------------------------------------------------------
    @property
    def frozen(self) -> frozenset[str]:
        """The frozen neuron names."""
        return self._frozen

    @property
    def protected(self) -> frozenset[str]:
        """The evolvable neurons never deleted (explicit, implicit and input units)."""
        return self._protected

    def is_evolvable(self, name: str) -> bool:
        return name not in self._frozen

    def frozen_part(self, net: Network) -> dict:
        """The records ENS3 never touches: frozen neurons, their incoming synapses and the
        modulations of those synapses (comparable with ``==``)."""
        fz = self._frozen
        return {
            "neurons": {k: v for k, v in net.neurons.items() if k in fz},
            "synapses": {k: v for k, v in net.synapses.items() if k[1] in fz},
            "modulations": sorted(
                (m for m in net.modulations if m.post in fz),
                key=lambda m: (m.post, m.pre, m.modulator, repr(m.gain)),
            ),
        }

    def size(self, net: Network) -> tuple[int, int]:
        """(hidden neurons, evolvable synapses) of ``net`` (:func:`network_size`)."""
        return network_size(net, self.is_evolvable, self._protected)

    def penalised(self, raw: float, net: Network) -> float:
        """``raw - neuron_cost * hidden - synapse_cost * synapses``."""
        h, s = self.size(net)
        return float(raw) - self.config.neuron_cost * h - self.config.synapse_cost * s

    # -- ask / tell -----------------------------------------------------------------------
    def ask(self) -> list[Network]:
        """Copies of the candidates to evaluate now, in population order (the same list until
        :meth:`tell`)."""
        return [self._pop[i].copy() for i in np.flatnonzero(self._todo)]

    def tell(self, fitness: Sequence[float]) -> None:
        """Record the raw fitness of the asked candidates (same order, higher is better), then
        select and vary: the next generation is ready to :meth:`ask`."""
        todo = np.flatnonzero(self._todo)
        f = np.asarray(fitness, dtype=float)
        if f.shape != (len(todo),):
            raise ValueError(
                f"tell expects {len(todo)} fitness values (one per asked candidate), "
                f"got shape {f.shape}"
            )
        bad = np.flatnonzero(~np.isfinite(f))
        if bad.size:
            raise ValueError(
                f"fitness must be finite; NaN or inf at positions {bad.tolist()}: {f[bad]}"
            )
        self._raw[todo] = f
        self._evaluations += len(todo)
        order, pen, sizes = self._ranking()
        top = order[0]
        if (
            self._best is None
            or pen[top] > self._best_pen
            or (pen[top] == self._best_pen and sizes[top] < sum(self.size(self._best)))
        ):
            self._best = self._pop[top].copy()
            self._best_raw = float(self._raw[top])
            self._best_pen = float(pen[top])
        self._leader = (self._pop[top].copy(), float(self._raw[top]))
        self._select(order)
        self._generation += 1

    def _ranking(self) -> tuple[list[int], np.ndarray, list[int]]:
        """Population indices best first, penalised fitness, sizes (hidden + synapses)."""
        sizes = [self.size(n) for n in self._pop]
        c = self.config
        pen = np.array(
            [
                r - c.neuron_cost * h - c.synapse_cost * s
                for r, (h, s) in zip(self._raw, sizes, strict=True)
            ]
        )
        total = [h + s for h, s in sizes]
        order = sorted(range(len(self._pop)), key=lambda i: (-pen[i], total[i], i))
        return order, pen, total

    def _select(self, order: list[int]) -> None:
        c = self.config
        n, e = c.popsize, c.elite
        s = c.selection_pressure
        expected = s - 2.0 * (s - 1.0) * np.arange(n) / (n - 1)  # sums to n
        counts = _sus(expected * (n - e) / n, n - e, self._rng)
        pop = [self._pop[i] for i in order[:e]]
        raw = [self._raw[i] for i in order[:e]]
        for r, k in enumerate(counts.tolist()):
            for _ in range(k):
                pop.append(self._vary(self._pop[order[r]]))
                raw.append(np.nan)
        self._pop = pop
        self._raw = np.array(raw, dtype=float)
        self._todo = np.isnan(self._raw)
        if c.reevaluate_elite:
            self._todo[:e] = True

    # -- results --------------------------------------------------------------------------
    @property
    def best(self) -> tuple[Network, float]:
        """(a copy of the best network seen, by penalised fitness; its raw fitness)."""
        if self._best is None:
            raise RuntimeError("no fitness has been told yet")
        return self._best.copy(), self._best_raw

    @property
    def best_penalised(self) -> float:
        return self._best_pen

    @property
    def generation(self) -> int:
        """Generations told so far."""
        return self._generation

    @property
    def evaluations(self) -> int:
        return self._evaluations

    @property
    def population(self) -> list[Network]:
        """Copies of the current population (the elite first)."""
        return [n.copy() for n in self._pop]

    @property
    def fitness(self) -> np.ndarray:
        """Raw fitness of the current population (NaN: not evaluated yet)."""
        return self._raw.copy()

    @property
    def penalised_fitness(self) -> np.ndarray:
        """Penalised fitness of the current population (NaN: not evaluated yet)."""
        return np.array([self.penalised(r, n) for r, n in zip(self._raw, self._pop, strict=True)])

    # -- checkpoints ----------------------------------------------------------------------
    def state(self) -> dict:
        """Everything needed to continue bit for bit (picklable; holds Networks and arrays)."""
        return {
            "format": STATE_FORMAT,
            "config": self.config.model_dump(),
            "seed": self.seed,
            "frozen": sorted(self._frozen),
            "protected": sorted(self._protected),
            "values": dict(self._values),
            "population": [n.copy() for n in self._pop],
            "raw": self._raw.copy(),
            "todo": self._todo.copy(),
            "rng": copy.deepcopy(self._rng.bit_generator.state),
            "generation": self._generation,
            "evaluations": self._evaluations,
            "next_id": self._next_id,
            "best": None if self._best is None else self._best.copy(),
            "best_raw": self._best_raw,
            "best_penalised": self._best_pen,
        }

    @classmethod
    def from_state(cls, state: Mapping, problem: Problem | None = None) -> ENS3:
        """The strategy :meth:`state` saved, continuing exactly where it stood (states saved
        before ``population`` was renamed ``popsize`` included)."""
        if state.get("format") != STATE_FORMAT:
            raise ValueError(f"not an ENS3 state (format {state.get('format')!r})")
        self = cls.__new__(cls)
        saved = dict(state["config"])
        if "population" in saved:
            saved["popsize"] = saved.pop("population")
        names = ENS3Config.model_fields
        self.config = ENS3Config(**{k: v for k, v in saved.items() if k in names})
        self.problem = problem
        self._leader = None
        self.seed = int(state["seed"])
        self._frozen = frozenset(state["frozen"])
        self._protected = frozenset(state["protected"])
        self._values = dict(state["values"])
        self._pop = [n.copy() for n in state["population"]]
        self._raw = np.array(state["raw"], dtype=float)
        self._todo = np.array(state["todo"], dtype=bool)
        if len(self._pop) != self.config.popsize or self._raw.shape != (len(self._pop),):
            raise ValueError("inconsistent ENS3 state: population and fitness sizes differ")
        self._rng = np.random.default_rng()
        self._rng.bit_generator.state = copy.deepcopy(state["rng"])
        self._generation = int(state["generation"])
        self._evaluations = int(state["evaluations"])
        self._next_id = int(state["next_id"])
        self._best = None if state["best"] is None else state["best"].copy()
        self._best_raw = float(state["best_raw"])
        self._best_pen = float(state["best_penalised"])
        return self

    # -- variation ------------------------------------------------------------------------
    def _vary(self, parent: Network) -> Network:
        c, rng = self.config, self._rng
        child = parent.copy()
        for _ in range(_RETRIES):
            changed = False
            if rng.random() < c.p_delete_neuron:
                changed |= self._delete_neuron(child)
            if rng.random() < c.p_delete_synapse:
                changed |= self._delete_synapse(child)
            if rng.random() < c.p_insert_neuron:
                changed |= self._insert_neuron(child)
            if rng.random() < c.p_insert_synapse:
                changed |= self._insert_synapse(child)
            changed |= self._perturb(child)
            if changed:
                break
        return child

    def _pick(self, items: Sequence):
        return items[int(self._rng.integers(len(items)))]

    def _clip(self, x: float) -> float:
        return float(np.clip(x, -self.config.w_max, self.config.w_max))

    def _value(self, ref: Ref) -> float:
        if ref.param is None:
            return ref.const
        return ref.scale * self._values[ref.param] + ref.const

    def _posts(self, net: Network) -> list[str]:
        """Evolvable non-input neurons (may receive new synapses), sorted."""
        fz = self._frozen
        return sorted(k for k, n in net.neurons.items() if k not in fz and n.transfer != "input")

    def _evolvable_synapses(self, net: Network) -> list[tuple[str, str]]:
        return sorted(k for k in net.synapses if k[1] not in self._frozen)

    def _new_name(self, net: Network) -> str:
        while f"{PREFIX}{self._next_id}" in net.neurons:
            self._next_id += 1
        name = f"{PREFIX}{self._next_id}"
        self._next_id += 1
        return name

    def _delete_neuron(self, net: Network) -> bool:
        hidden = [k for k in self._posts(net) if k not in self._protected]
        if not hidden:
            return False
        net.remove_neuron(self._pick(hidden))
        return True

    def _delete_synapse(self, net: Network) -> bool:
        syn = self._evolvable_synapses(net)
        if not syn:
            return False
        net.remove_synapse(*self._pick(syn))
        return True

    def _insert_neuron(self, net: Network) -> bool:
        c, rng = self.config, self._rng
        hidden, n_syn = self.size(net)
        syn = self._evolvable_synapses(net)
        split = bool(rng.random() < c.p_split) and bool(syn)
        posts = self._posts(net)
        if hidden >= c.max_hidden or n_syn + (1 if split else 2) > c.max_synapses or not posts:
            return False
        transfer = c.transfers[int(rng.integers(len(c.transfers)))]
        bias = self._clip(rng.normal(0.0, c.init_std))
        if split:
            pre, post = self._pick(syn)
            w_out = self._clip(self._value(net.synapses[(pre, post)].weight))
            w_in = 1.0
            source, target = pre, post
        else:
            target = self._pick(posts)
            source = self._pick(sorted(net.neurons))
            w_in = self._clip(rng.normal(0.0, c.init_std))
            w_out = self._clip(rng.normal(0.0, c.init_std))
        module = c.module if c.module is not None else net.neurons[target].module
        name = self._new_name(net)
        if split:
            net.remove_synapse(source, target)
        net.add_neuron(name, transfer, bias, module)
        net.connect(source, name, w_in, module)
        net.connect(name, target, w_out, net.neurons[target].module)
        return True

    def _insert_synapse(self, net: Network) -> bool:
        c = self.config
        if self.size(net)[1] >= c.max_synapses:
            return False
        names = sorted(net.neurons)
        pairs = [
            (pre, post)
            for post in self._posts(net)
            for pre in names
            if (pre, post) not in net.synapses and (c.self_connections or pre != post)
        ]
        if not pairs:
            return False
        pre, post = self._pick(pairs)
        w = self._clip(self._rng.normal(0.0, c.init_std))
        net.connect(pre, post, w, net.neurons[post].module)
        return True

    def _perturb(self, net: Network) -> bool:
        """Per-element Gaussian perturbation of the evolvable weights, then biases."""
        c, rng = self.config, self._rng
        syn = self._evolvable_synapses(net)
        hit = rng.random(len(syn)) < c.p_weight
        noise = rng.normal(0.0, c.sigma, len(syn))
        for k, h, d in zip(syn, hit, noise, strict=True):
            if h:
                s = net.synapses[k]
                net.connect(s.pre, s.post, self._clip(self._value(s.weight) + d), s.module)
        posts = self._posts(net)
        bhit = rng.random(len(posts)) < c.p_bias
        bnoise = rng.normal(0.0, c.sigma, len(posts))
        for k, h, d in zip(posts, bhit, bnoise, strict=True):
            if h:
                n = net.neurons[k]
                net.set_transfer(k, n.transfer, self._clip(self._value(n.bias) + d))
        return bool(hit.any() or bhit.any())


def _sus(expected: np.ndarray, m: int, rng: np.random.Generator) -> np.ndarray:
    """Counts per entry summing to ``m``, drawn by stochastic universal sampling: ``m``
    equally spaced pointers with one random offset over the cumulative ``expected``."""
    cum = np.cumsum(expected)
    cum *= m / cum[-1]
    pointers = rng.random() + np.arange(m)
    idx = np.minimum(np.searchsorted(cum, pointers, side="right"), len(expected) - 1)
    return np.bincount(idx, minlength=len(expected))
