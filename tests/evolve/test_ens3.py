"""ENS3 (evolve/ens3.py): the frozen mask, XNOR from an empty module, the size cost,
checkpoints and bad input."""

import pickle

import numpy as np
import pytest

from amos_gym.neural import Network, NetworkRunner, SensorDrivenController, build_network
from amos_gym.neural.graph import Ref, topology_difference
from evolve.ens3 import ENS3, ENS3Config, group_by_topology, network_size, topology_key

FROZEN = {"cpg", "psn", "vrn", "motor", "inputs", "sensors", "np1", "np2"}

# Table 2 (paper): XNOR of the two inputs
X = np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1.0]])
T = np.array([1.0, 0.0, 0.0, 1.0])


def empty_xnor() -> Network:
    """Two input units and one sigmoid output, no synapses, no hidden neurons."""
    net = Network()
    net.add_neuron("A", "input", 0.0, "inputs")
    net.add_neuron("B", "input", 0.0, "inputs")
    net.add_neuron("out", "sigmoid", 0.0, "xnor")
    return net


def xnor_outputs(nets: list[Network], steps: int = 6) -> np.ndarray:
    """Output after ``steps`` steps with the inputs held, (len(nets), 4 patterns); each
    topology group runs as one NetworkRunner batch of 4 rows per network."""
    out = np.empty((len(nets), 4))
    for g in group_by_topology(nets):
        first = nets[g[0]]
        if not first.synapses:  # the runner cannot set up a network without synapses
            out[g] = [[1.0 / (1.0 + np.exp(-nets[i].neurons["out"].bias.const))] * 4 for i in g]
            continue
        comp = first.compile([], ["out"])
        nums = [comp.numbers(np.zeros(0), nets[i]) for i in g]
        w, b, gains = (np.repeat(np.stack(x), 4, axis=0) for x in zip(*nums, strict=True))
        runner = NetworkRunner.from_numbers(comp, w, b, gains, batch=4 * len(g))
        u = np.zeros((4 * len(g), comp.n_inputs))
        u[:, comp.index["A"]] = np.tile(X[:, 0], len(g))
        u[:, comp.index["B"]] = np.tile(X[:, 1], len(g))
        for _ in range(steps):
            o = runner.step(u)
        out[g] = o[:, comp.index["out"]].reshape(len(g), 4)
    return out


def xnor_fitness(nets: list[Network]) -> np.ndarray:
    return -((xnor_outputs(nets) - T) ** 2).sum(axis=1)


XNOR_CONFIG = ENS3Config(
    popsize=30,
    neuron_cost=0.002,
    synapse_cost=0.0005,
    p_insert_neuron=0.1,
    p_insert_synapse=0.3,
    self_connections=False,  # a lone output with w_ii could fake XNOR by oscillating
)


def same(a: Network, b: Network) -> bool:
    return a.neurons == b.neurons and a.synapses == b.synapses and a.modulations == b.modulations


# -- 1. the frozen part ------------------------------------------------------------------------
def test_frozen_part_is_bit_identical_after_50_generations():
    initial, _ = build_network(6, sensor_driven=True)
    sensors = np.random.default_rng(0).uniform(0.0, 1.0, 8)

    def fitness(nets: list[Network]) -> np.ndarray:
        f = np.empty(len(nets))
        for g in group_by_topology(nets):
            ctrl = SensorDrivenController(6, batch=len(g), network=[nets[i] for i in g])
            for _ in range(4):
                ctrl.step(sensors)
            pre = ctrl.preprocessing()
            f[g] = pre["I2"] + pre["I5"] - pre["I4"]
        return f

    es = ENS3(initial, ENS3Config(popsize=12), frozen=FROZEN, seed=3)
    frozen_names = {n.name for n in initial.neurons.values() if n.module in FROZEN}
    assert es.frozen == frozen_names
    # the routing targets feed frozen I2..I5: implicitly protected
    assert {"NP3", "NP3.R2", "NP4.o1", "NP4.o2"} <= es.protected
    for _ in range(50):
        es.tell(fitness(es.ask()))
    assert es.generation == 50
    ref = es.frozen_part(initial)
    best, _ = es.best
    members = [best, *es.population]
    for net in members:
        assert es.frozen_part(net) == ref
        for name in frozen_names:
            assert net.neurons[name] == initial.neurons[name]
            into = {k: s for k, s in net.synapses.items() if k[1] == name}
            assert into == {k: s for k, s in initial.synapses.items() if k[1] == name}
        assert [m for m in net.modulations if m.post in frozen_names] == [
            m for m in initial.modulations if m.post in frozen_names
        ]
    # the evolvable part did change
    assert any(not same(net, initial) for net in members)
    assert not same(best, initial)
    # every evolved constant lies within the bounds
    for net in members:
        for k, s in net.synapses.items():
            if k[1] not in frozen_names and s.weight.param is None:
                assert abs(s.weight.const) <= es.config.w_max
    # topology keys agree with topology_difference
    for a in members[:5]:
        for b in members[:5]:
            assert (topology_key(a) == topology_key(b)) == (topology_difference(a, b) is None)


# -- 2. XNOR from an empty module ----------------------------------------------------------------
def test_xnor_from_an_empty_module():
    es = ENS3(empty_xnor(), XNOR_CONFIG, frozen={"inputs"}, seed=0, protected={"out"})
    assert es.size(empty_xnor()) == (0, 0)
    for _ in range(300):
        es.tell(xnor_fitness(es.ask()))
        best, raw = es.best
        o = xnor_outputs([best])[0]
        if np.abs(o - T).max() < 0.25:
            break
    assert es.generation < 300
    assert np.array_equal(o > 0.5, T > 0.5)  # exactly (0,0) and (1,1) above 0.5
    assert raw == xnor_fitness([best])[0]  # rows are independent of their batch
    hidden, synapses = es.size(best)
    assert hidden >= 1 and synapses >= 3  # XNOR is not linearly separable
    assert es.best_penalised == pytest.approx(raw - 0.002 * hidden - 0.0005 * synapses)
    new = [n for n in best.neurons.values() if n.name.startswith("ens3.n")]
    assert len(new) == hidden and all(n.module == "xnor" for n in new)
    assert all(n.bias.param is None for n in best.neurons.values())


# -- 3. the size cost --------------------------------------------------------------------------
def two_equal_networks() -> tuple[Network, Network]:
    small = empty_xnor()
    small.connect("A", "out", 1.0, "xnor")
    big = small.copy()
    big.add_neuron("h", "tanh", 0.0, "xnor")  # useless: it feeds nothing
    big.connect("B", "h", 0.5, "xnor")
    return big, small


@pytest.mark.parametrize("costs", [(0.1, 0.01), (0.0, 0.0)])
def test_size_cost_makes_the_smaller_of_two_equal_networks_win(costs):
    big, small = two_equal_networks()
    cfg = ENS3Config(popsize=2, neuron_cost=costs[0], synapse_cost=costs[1])
    es = ENS3([big, small], cfg, frozen={"inputs"}, seed=0, protected={"out"})
    assert network_size(big, es.is_evolvable, es.protected) == (1, 2)
    assert es.size(small) == (0, 1)
    asked = es.ask()
    assert same(asked[0], big) and same(asked[1], small)
    assert es.penalised(1.0, small) == pytest.approx(1.0 - costs[1])
    assert es.penalised(1.0, big) == pytest.approx(1.0 - costs[0] - 2 * costs[1])
    es.tell([1.0, 1.0])  # equal raw fitness
    best, raw = es.best
    assert same(best, small) and raw == 1.0
    assert es.best_penalised == pytest.approx(1.0 - costs[1])
    # the elite is the small one, unchanged, with its fitness; only the offspring is asked
    assert same(es.population[0], small) and es.fitness[0] == 1.0
    assert es.penalised_fitness[0] == pytest.approx(1.0 - costs[1])
    assert len(es.ask()) == 1


def test_the_cost_outweighs_a_smaller_gain_in_raw_fitness():
    big, small = two_equal_networks()
    cfg = ENS3Config(popsize=2, neuron_cost=0.1, synapse_cost=0.01)
    es = ENS3([big, small], cfg, frozen={"inputs"}, seed=0, protected={"out"})
    es.tell([1.05, 1.0])  # big is better raw, worse penalised (0.93 < 0.99)
    assert same(es.best[0], small) and same(es.population[0], small)


# -- 4. checkpoints ----------------------------------------------------------------------------
def test_state_restores_bit_for_bit():
    def run(es: ENS3, generations: int) -> None:
        for _ in range(generations):
            es.tell(xnor_fitness(es.ask()))

    a = ENS3(empty_xnor(), XNOR_CONFIG, frozen={"inputs"}, seed=7, protected={"out"})
    run(a, 5)
    saved = pickle.loads(pickle.dumps(a.state()))
    run(a, 5)
    b = ENS3.from_state(saved)
    assert b.generation == 5
    run(b, 5)
    sa, sb = a.state(), b.state()
    assert sa["rng"] == sb["rng"]
    assert sa["generation"] == sb["generation"] == 10
    assert sa["evaluations"] == sb["evaluations"] and sa["next_id"] == sb["next_id"]
    assert np.array_equal(sa["raw"], sb["raw"], equal_nan=True)
    assert np.array_equal(sa["todo"], sb["todo"])
    assert all(same(x, y) for x, y in zip(sa["population"], sb["population"], strict=True))
    (best_a, raw_a), (best_b, raw_b) = a.best, b.best
    assert same(best_a, best_b) and raw_a == raw_b
    assert [topology_key(n) for n in a.ask()] == [topology_key(n) for n in b.ask()]


def test_reevaluated_elite_is_asked_again():
    cfg = ENS3Config(popsize=4, reevaluate_elite=True)
    es = ENS3(empty_xnor(), cfg, frozen={"inputs"}, seed=2, protected={"out"})
    es.tell([0.0, 1.0, 2.0, 3.0])
    asked = es.ask()
    assert len(asked) == 4 and same(asked[0], es.best[0])
    es.tell([-1.0, 0.0, 0.0, 0.0])  # the elite measured again: its new value counts
    assert es.best[1] == 3.0 and es.fitness[0] == 0.0


def test_ask_is_a_fixed_list_of_copies():
    es = ENS3(empty_xnor(), ENS3Config(popsize=6), frozen={"inputs"}, seed=1)
    first, again = es.ask(), es.ask()
    assert len(first) == 6 and all(same(x, y) for x, y in zip(first, again, strict=True))
    first[0].add_neuron("junk", "tanh")
    assert "junk" not in es.ask()[0].neurons


def test_group_by_topology():
    a = empty_xnor()
    b = a.copy()
    b.connect("A", "out", 0.3)
    c = a.copy()
    c.set_transfer("out", "sigmoid", Ref(None, 0.0, 2.0))  # another bias: same topology
    assert group_by_topology([a, b, c, b]) == [[0, 2], [1, 3]]


# -- 5. bad input ------------------------------------------------------------------------------
def test_bad_input_raises_clear_errors():
    net, _ = build_network(6, sensor_driven=True)
    with pytest.raises(ValueError, match=r"unknown frozen .*'cpgg'"):
        ENS3(net, frozen={"cpgg", "psn"})
    with pytest.raises(ValueError, match="not the string"):
        ENS3(net, frozen="cpg")
    with pytest.raises(ValueError, match="unknown protected"):
        ENS3(net, frozen=FROZEN, protected={"NP9"})
    for field, value in [("p_weight", 1.5), ("p_insert_neuron", -0.1), ("p_split", 2)]:
        with pytest.raises(ValueError, match=rf"{field}\n  Input should be (less|greater) than"):
            ENS3Config(**{field: value})
    with pytest.raises(ValueError, match="popsize\n  Input should be greater than or equal to 2"):
        ENS3Config(popsize=1)
    with pytest.raises(ValueError, match="selection_pressure"):
        ENS3Config(selection_pressure=2.5)
    with pytest.raises(ValueError, match=r"elite\n  Value error, must be < popsize \(4\), got 4"):
        ENS3Config(popsize=4, elite=4)
    with pytest.raises(ValueError, match="transfers"):
        ENS3Config(transfers=("relu",))
    with pytest.raises(ValueError, match="'cpg' is a frozen module"):
        ENS3(net, ENS3Config(module="cpg"), frozen=FROZEN)
    with pytest.raises(ValueError, match="3 initial networks for a popsize of 2"):
        ENS3([net, net, net], ENS3Config(popsize=2))
    es = ENS3(empty_xnor(), ENS3Config(popsize=4), frozen={"inputs"}, seed=0)
    with pytest.raises(ValueError, match="expects 4 fitness values"):
        es.tell([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="finite; NaN or inf at positions \\[2\\]"):
        es.tell([1.0, 2.0, np.nan, 0.0])
    assert es.generation == 0
    with pytest.raises(RuntimeError, match="no fitness"):
        _ = es.best


def test_ens3_is_a_strategy_and_restores_states_saved_with_population():
    """ENS3 has the interface of the other strategies (tell returns None; leader: what its
    selection ranks first) and restores states saved before ``population`` was ``popsize``."""
    from evolve.strategies import STRATEGIES, Strategy

    assert STRATEGIES["ens3"] is ENS3 and issubclass(ENS3, Strategy)
    es = ENS3(empty_xnor(), ENS3Config(popsize=6), frozen={"inputs"}, seed=4, protected={"out"})
    assert es.tell(xnor_fitness(es.ask())) is None
    lead, f = es.leader()
    best, raw = es.best
    assert same(lead, best) and f == raw  # one generation: the leader is the best so far
    assert es.rank_key(lead, f) == (es.best_penalised, -float(sum(es.size(lead))))
    old = pickle.loads(pickle.dumps(es.state()))
    old["config"]["population"] = old["config"].pop("popsize")
    b = ENS3.from_state(old)
    assert b.config == es.config
    for s in (es, b):
        s.tell(xnor_fitness(s.ask()))
    assert [topology_key(n) for n in es.ask()] == [topology_key(n) for n in b.ask()]
    assert same(es.leader()[0], b.leader()[0])
