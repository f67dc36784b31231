"""One network of additive discrete-time neurons (paper Eqs. 1-4), compiled to arrays.

Every module of the controller (CPG, PSN, VRN, motor layer, NP1..NP4) adds named neurons,
synapses and biases to a single :class:`Network`, as the paper draws the whole controller in
Figs. 26-28. :meth:`Network.compile` turns the graph into index arrays and affine maps from a
parameter vector to weights, so that one step of a whole population is a few batched array
operations (see :class:`amos_gym.neural.runner.NetworkRunner`).

Neuron model (Eq. 1): ``a_i(t+1) = sum_j W_ij o_j(t) + B_i``, output ``o_i = f(a_i)`` with
``f`` = tanh (Eq. 2), logistic sigmoid (Eq. 4) or identity ("linear"). Input units are linear
buffers whose output is clamped from outside at each step. All neurons update synchronously.

Synaptic modulation (Eqs. 5-7) is the one multiplicative element and has its own mechanism,
:class:`Modulation`: the effective weight of a synapse is ``w + g * o_m(t)`` where ``o_m`` is
the output of a modulator neuron.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

TRANSFERS = ("input", "linear", "tanh", "sigmoid")


@dataclass(frozen=True)
class Ref:
    """A number of the network: ``scale * params[param] + const`` (``param=None``: a constant)."""

    param: str | None = None
    scale: float = 1.0
    const: float = 0.0

    @staticmethod
    def of(x: Ref | str | float) -> Ref:
        if isinstance(x, Ref):
            return x
        if isinstance(x, str):
            return Ref(x)
        return Ref(None, 0.0, float(x))


@dataclass(frozen=True)
class Neuron:
    name: str
    transfer: str
    bias: Ref = field(default_factory=Ref)
    module: str = ""
    init: float | None = None  # initial output; None: f(bias)


@dataclass(frozen=True)
class Synapse:
    pre: str
    post: str
    weight: Ref
    module: str = ""


@dataclass(frozen=True)
class Modulation:
    """Adds ``gain * o[modulator]`` to the weight of the synapse ``pre -> post``."""

    pre: str
    post: str
    modulator: str
    gain: Ref


class Network:
    """An editable graph of neurons, synapses, biases and modulations."""

    def __init__(self) -> None:
        self.neurons: dict[str, Neuron] = {}
        self.synapses: dict[tuple[str, str], Synapse] = {}
        self.modulations: list[Modulation] = []

    # -- building -------------------------------------------------------------------------
    def add_neuron(
        self,
        name: str,
        transfer: str,
        bias: Ref | str | float = 0.0,
        module: str = "",
        init: float | None = None,
    ) -> Neuron:
        if name in self.neurons:
            raise ValueError(f"neuron {name!r} already exists")
        if transfer not in TRANSFERS:
            raise ValueError(f"unknown transfer {transfer!r} for {name!r}; valid: {TRANSFERS}")
        n = Neuron(name, transfer, Ref.of(bias), module, init)
        self.neurons[name] = n
        return n

    def connect(self, pre: str, post: str, weight: Ref | str | float, module: str = "") -> None:
        """Add the synapse ``pre -> post`` (replacing an existing one between the same neurons)."""
        for n in (pre, post):
            if n not in self.neurons:
                raise KeyError(f"unknown neuron {n!r}")
        if self.neurons[post].transfer == "input":
            raise ValueError(f"{post!r} is an input unit; it cannot receive synapses")
        self.synapses[(pre, post)] = Synapse(pre, post, Ref.of(weight), module)

    def modulate(self, pre: str, post: str, modulator: str, gain: Ref | str | float) -> None:
        if (pre, post) not in self.synapses:
            raise KeyError(f"no synapse {pre!r} -> {post!r} to modulate")
        if modulator not in self.neurons:
            raise KeyError(f"unknown modulator neuron {modulator!r}")
        self.modulations.append(Modulation(pre, post, modulator, Ref.of(gain)))

    def set_transfer(self, name: str, transfer: str, bias: Ref | str | float | None = None) -> None:
        """Change a neuron's transfer function (e.g. turn an input unit into a computed buffer)."""
        if transfer not in TRANSFERS:
            raise ValueError(f"unknown transfer {transfer!r}; valid: {TRANSFERS}")
        n = self.neurons[name]
        self.neurons[name] = replace(
            n, transfer=transfer, bias=n.bias if bias is None else Ref.of(bias)
        )

    def remove_neuron(self, name: str) -> None:
        del self.neurons[name]
        self.synapses = {k: s for k, s in self.synapses.items() if name not in k}
        self.modulations = [m for m in self.modulations if name not in (m.pre, m.post, m.modulator)]

    def remove_synapse(self, pre: str, post: str) -> None:
        del self.synapses[(pre, post)]
        self.modulations = [m for m in self.modulations if (m.pre, m.post) != (pre, post)]

    def copy(self) -> Network:
        other = Network()
        other.neurons = dict(self.neurons)
        other.synapses = dict(self.synapses)
        other.modulations = list(self.modulations)
        return other

    def to_dict(self) -> dict:
        """The graph as plain JSON-ready data (``from_dict`` inverts it exactly)."""

        def ref(r: Ref) -> dict:
            return {"param": r.param, "scale": r.scale, "const": r.const}

        return {
            "neurons": [
                {"name": n.name, "transfer": n.transfer, "bias": ref(n.bias), "module": n.module,
                 "init": n.init}
                for n in self.neurons.values()
            ],
            "synapses": [
                {"pre": s.pre, "post": s.post, "weight": ref(s.weight), "module": s.module}
                for s in self.synapses.values()
            ],
            "modulations": [
                {"pre": m.pre, "post": m.post, "modulator": m.modulator, "gain": ref(m.gain)}
                for m in self.modulations
            ],
        }  # fmt: skip

    @classmethod
    def from_dict(cls, data: dict) -> Network:
        """The graph of :meth:`to_dict` data; ValueError names a malformed entry."""
        try:
            net = cls()
            for n in data["neurons"]:
                net.add_neuron(n["name"], n["transfer"], Ref(**n["bias"]), n["module"], n["init"])
            for s in data["synapses"]:
                net.connect(s["pre"], s["post"], Ref(**s["weight"]), s["module"])
            for m in data["modulations"]:
                net.modulate(m["pre"], m["post"], m["modulator"], Ref(**m["gain"]))
        except (KeyError, TypeError) as e:
            raise ValueError(f"malformed network data: {e!r}") from None
        return net

    def params_used(self) -> set[str]:
        refs: list[Ref] = [n.bias for n in self.neurons.values()]
        refs += [s.weight for s in self.synapses.values()]
        refs += [m.gain for m in self.modulations]
        return {r.param for r in refs if r.param is not None}

    # -- compiling ------------------------------------------------------------------------
    def compile(self, param_names: Sequence[str], outputs: Sequence[str]) -> CompiledNetwork:
        """Compile to index arrays and affine maps ``weight = scale * p[param] + const``.

        Neurons are ordered by transfer function (inputs, linear, tanh, sigmoid), and the
        ``outputs`` are placed, in the given order, at the end of their transfer block so that
        reading them is a slice when they share one transfer function.
        """
        pindex = {p: i for i, p in enumerate(param_names)}
        missing = self.params_used() - pindex.keys()
        if missing:
            raise KeyError(f"network uses parameters not in the parameter set: {sorted(missing)}")
        for o in outputs:
            if o not in self.neurons:
                raise KeyError(f"unknown output neuron {o!r}")
        out_rank = {o: i for i, o in enumerate(outputs)}
        names = sorted(
            self.neurons,
            key=lambda k: (
                TRANSFERS.index(self.neurons[k].transfer),
                k in out_rank,
                out_rank.get(k, 0),
            ),
        )
        return CompiledNetwork(self, names, pindex, list(outputs))


def topology_difference(
    a: Network, b: Network, labels: tuple[str, str] = ("the first network", "the second network")
) -> str | None:
    """The first difference in topology between ``a`` and ``b`` (None: the same topology).

    The topology is everything but the numbers: the neurons (names, transfer functions,
    initial outputs), the synapse keys (pre, post) and the modulations (pre, post, modulator).
    Weights, biases and gains (their :class:`Ref` params and consts) may differ. ``labels``
    name the two networks in the message.
    """
    la, lb = labels
    for x, y, lx, ly in ((a, b, la, lb), (b, a, lb, la)):
        for name in x.neurons:
            if name not in y.neurons:
                return f"neuron {name!r} is in {lx} but not in {ly}"
    for name, na in a.neurons.items():
        nb = b.neurons[name]
        if na.transfer != nb.transfer:
            return f"neuron {name!r} is {na.transfer!r} in {la}, {nb.transfer!r} in {lb}"
        if na.init != nb.init:
            return f"neuron {name!r} starts at {na.init!r} in {la}, {nb.init!r} in {lb}"
    for x, y, lx, ly in ((a, b, la, lb), (b, a, lb, la)):
        for pre, post in x.synapses:
            if (pre, post) not in y.synapses:
                return f"synapse {pre!r} -> {post!r} is in {lx} but not in {ly}"
    ma = Counter((m.pre, m.post, m.modulator) for m in a.modulations)
    mb = Counter((m.pre, m.post, m.modulator) for m in b.modulations)
    for key in (*ma, *mb):
        if ma[key] != mb[key]:
            pre, post, mod = key
            return (
                f"the modulation of {pre!r} -> {post!r} by {mod!r} is in {la} "
                f"{ma[key]} times, in {lb} {mb[key]} times"
            )
    return None


def _affine(refs: Iterable[Ref], pindex: dict[str, int]) -> tuple[np.ndarray, ...]:
    """(param index, scale, const) per Ref; a constant has scale 0 (its index is unused)."""
    refs = list(refs)
    idx = np.array([pindex[r.param] if r.param is not None else 0 for r in refs], dtype=np.intp)
    scale = np.array([r.scale if r.param is not None else 0.0 for r in refs])
    const = np.array([r.const for r in refs])
    return idx, scale, const


def _evaluate(affine: tuple[np.ndarray, ...], p: np.ndarray) -> np.ndarray:
    """``scale * p[param] + const`` per Ref, elementwise (the same numbers for every row)."""
    idx, scale, const = affine
    if p.shape[-1] == 0:  # no parameters at all: every Ref is a constant
        return np.broadcast_to(const, (*p.shape[:-1], len(const))).copy()
    return p[..., idx] * scale + const


class CompiledNetwork:
    """The arrays of a compiled :class:`Network`; weights follow from the parameter vector.

    Synapses are listed by postsynaptic neuron (in neuron order) and, for each, by the name of
    the presynaptic neuron; modulations likewise by (post, modulator, pre). So the order of
    the terms of every neuron depends only on names, not on the order of the edits that built
    the network, and :meth:`numbers` gives another network of the same topology in this order.
    """

    def __init__(
        self, net: Network, names: list[str], pindex: dict[str, int], outputs: list[str]
    ) -> None:
        self.names = tuple(names)
        self.index = {k: i for i, k in enumerate(names)}
        self.n = len(names)
        self.n_params = len(pindex)
        self._pindex = dict(pindex)
        transfers = [net.neurons[k].transfer for k in names]
        bounds = {}
        for t in TRANSFERS:
            idx = [i for i, tt in enumerate(transfers) if tt == t]
            bounds[t] = slice(idx[0], idx[-1] + 1) if idx else slice(0, 0)
        self.slices = bounds
        self.n_inputs = bounds["input"].stop
        self.input_names = self.names[: self.n_inputs]
        self.output_names = tuple(outputs)
        out_idx = np.array([self.index[o] for o in outputs], dtype=np.intp)
        contiguous = len(out_idx) > 0 and np.all(np.diff(out_idx) == 1)
        self.output_index: slice | np.ndarray = (
            slice(int(out_idx[0]), int(out_idx[-1]) + 1) if contiguous else out_idx
        )
        ix = self.index
        #: synapse keys (pre, post) in compiled order
        self.syn_keys = tuple(sorted(net.synapses, key=lambda k: (ix[k[1]], k[0])))
        self.syn_pre = np.array([ix[pre] for pre, _ in self.syn_keys], dtype=np.intp)
        self.syn_post = np.array([ix[post] for _, post in self.syn_keys], dtype=np.intp)
        mods = sorted(net.modulations, key=lambda m: (ix[m.post], m.modulator, m.pre))
        #: modulation keys (pre, post, modulator) in compiled order
        self.mod_keys = tuple((m.pre, m.post, m.modulator) for m in mods)
        self.mod_pre = np.array([ix[m.pre] for m in mods], dtype=np.intp)
        self.mod_post = np.array([ix[m.post] for m in mods], dtype=np.intp)
        self.mod_src = np.array([ix[m.modulator] for m in mods], dtype=np.intp)
        self._net = net
        self._affines = self._refs(net)
        init = []
        for k in names:
            nrn = net.neurons[k]
            init.append(np.nan if nrn.init is None else nrn.init)
        self.init_output = np.array(init)
        self.transfers = tuple(transfers)

    def _refs(self, net: Network) -> tuple[tuple[np.ndarray, ...], ...]:
        """The affine maps of ``net``'s weights, biases and gains in this compiled order."""
        w = [net.synapses[k].weight for k in self.syn_keys]
        b = [net.neurons[k].bias for k in self.names]
        by_key: dict[tuple[str, str, str], list[Ref]] = {}
        for m in net.modulations:
            by_key.setdefault((m.pre, m.post, m.modulator), []).append(m.gain)
        g = [by_key[k].pop(0) for k in self.mod_keys]
        return tuple(_affine(refs, self._pindex) for refs in (w, b, g))

    def numbers(
        self, p: np.ndarray, net: Network | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(synapse weights, biases, modulation gains) for ``p`` of shape (P,) or (B, P).

        ``net`` (default: the compiled network) may be any network of the same topology,
        e.g. a copy with edited weights: its numbers come out in this network's order.
        """
        p = np.asarray(p, dtype=float)
        if net is None or net is self._net:
            affines = self._affines
        else:
            diff = topology_difference(self._net, net, ("the compiled network", "the given one"))
            if diff is not None:
                raise ValueError(f"the networks differ in topology: {diff}")
            missing = net.params_used() - self._pindex.keys()
            if missing:
                names = sorted(missing)
                raise KeyError(f"network uses parameters not in the parameter set: {names}")
            affines = self._refs(net)
        w, b, g = (_evaluate(a, p) for a in affines)
        return w, b, g

    def weights(self, p: np.ndarray) -> np.ndarray:
        """Synapse weights, shape (K,) for p of shape (P,), or (B, K) for (B, P)."""
        return _evaluate(self._affines[0], np.asarray(p, dtype=float))

    def biases(self, p: np.ndarray) -> np.ndarray:
        return _evaluate(self._affines[1], np.asarray(p, dtype=float))

    def gains(self, p: np.ndarray) -> np.ndarray:
        return _evaluate(self._affines[2], np.asarray(p, dtype=float))

    def dense_weights(self, p: np.ndarray) -> np.ndarray:
        """Dense weight matrix ``W[..., post, pre]`` over all neurons."""
        w = self.weights(p)
        out = np.zeros((*w.shape[:-1], self.n, self.n))
        out[..., self.syn_post, self.syn_pre] = w
        return out
