"""Batched stepping of a compiled network, with one fixed order of arithmetic for every row.

The public state ``o`` has shape (batch, n), batch axis first; internally it is kept
neuron-major, (n, batch), so that every operation below is a contiguous row operation.

One update of a computed neuron ``i`` (Eqs. 1-7) is evaluated in this order, for every row:

1. ``a = w_1 o_1 + w_2 o_2 + ... + w_F o_F``, the synapses of ``i`` ordered by the name of
   their presynaptic neuron, summed left to right;
2. ``a = a + B_i``;
3. ``a = a + g_1 o_m1 o_p1 + g_2 o_m2 o_p2 + ...``, the modulated synapses (Eqs. 5-7), each
   term ``(g o_m) o_p``, ordered by (modulator, pre), added left to right;
4. ``o_i = f(a)``.

Every step is an elementwise NumPy operation (a gather, a product, a sum of two arrays, one
``np.tanh`` over a contiguous block), never a matrix product or a reduction, so a row's numbers
do not depend on its batch neighbours, on the batch size, or on whether the parameters are
shared: an individual alone and the same individual as row 7 of a batch of 64 give identical
bits (``tests/neural/test_runner.py`` checks this).

Layout: the synapses are padded by post into F slots (F = the largest fan-in); slot k holds the
k-th synapse of every neuron with more than k. The accumulator ranks the neurons by fan-in,
largest first, so that every slot is a prefix of it and only slot 0 needs padding (a zero
weight for a neuron without synapses). Sigmoid neurons accumulate ``a / 2`` (their weights,
bias and gains halved, which is exact in binary floating point), so that one ``np.tanh``
serves both blocks: ``sigmoid(a) = (1 + tanh(a / 2)) / 2`` (Eq. 4).
"""

from __future__ import annotations

import numpy as np

from amos_gym.neural.graph import CompiledNetwork


def _sigmoid_(x: np.ndarray) -> None:
    """In-place logistic sigmoid, 1 / (1 + e^-x) = (1 + tanh(x / 2)) / 2 (Eq. 4)."""
    x *= 0.5
    np.tanh(x, out=x)
    x += 1.0
    x *= 0.5


def _slots(posts: np.ndarray, n_post: int) -> tuple[list[list[int]], np.ndarray]:
    """Element ids grouped by post, in their given order, and the count per post."""
    groups: list[list[int]] = [[] for _ in range(n_post)]
    for e, p in enumerate(posts.tolist()):
        groups[p].append(e)
    return groups, np.array([len(x) for x in groups], dtype=np.intp)


def _columns(x: np.ndarray, width: int, batch: int, what: str) -> np.ndarray:
    """A (width,) shared or (batch, width) per-row array as float64 (width, 1 | batch)."""
    x = np.asarray(x, dtype=float)
    if x.shape == (width,):
        x = x[:, None]
    elif x.shape == (batch, width):
        x = x.T
    else:
        raise ValueError(f"{what} must have shape ({width},) or ({batch}, {width}), got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{what} contain NaN or inf")
    return np.ascontiguousarray(x)


class NetworkRunner:
    """Steps a :class:`CompiledNetwork` for a batch of individuals.

    ``params`` is a full parameter vector of shape (P,), shared by the whole batch, or an
    array of shape (batch, P) with one parameter set per individual (a CMA-ES population).
    :meth:`from_numbers` starts from the weights, biases and gains themselves (e.g. one
    edited network per row). Every case runs the same arithmetic (see the module docstring).
    """

    def __init__(self, net: CompiledNetwork, params: np.ndarray, batch: int = 1) -> None:
        params = np.asarray(params, dtype=float)
        if params.ndim not in (1, 2) or params.shape[-1] != net.n_params:
            raise ValueError(
                f"params must have shape ({net.n_params},) or (batch, {net.n_params}), "
                f"got {params.shape}"
            )
        if params.ndim == 2 and params.shape[0] != batch:
            raise ValueError(f"params has {params.shape[0]} rows but batch is {batch}")
        if not np.all(np.isfinite(params)):
            raise ValueError("params contain NaN or inf")
        self._setup(net, *net.numbers(params), batch)

    @classmethod
    def from_numbers(
        cls,
        net: CompiledNetwork,
        weights: np.ndarray,
        biases: np.ndarray,
        gains: np.ndarray,
        batch: int = 1,
    ) -> NetworkRunner:
        """A runner from the synapse weights (K,) or (batch, K), the biases (n,) or (batch, n)
        and the modulation gains (M,) or (batch, M), in the compiled order of ``net``
        (:meth:`CompiledNetwork.numbers`); a 1-D array is shared by every row."""
        self = cls.__new__(cls)
        self._setup(net, weights, biases, gains, batch)
        return self

    # -- set-up ---------------------------------------------------------------------------
    def _setup(
        self,
        net: CompiledNetwork,
        weights: np.ndarray,
        biases: np.ndarray,
        gains: np.ndarray,
        batch: int,
    ) -> None:
        if not isinstance(batch, int | np.integer) or batch < 1:
            raise ValueError(f"batch must be a positive integer, got {batch!r}")
        batch = int(batch)
        nin, n = net.n_inputs, net.n
        nc = n - nin
        k_syn, k_mod = len(net.syn_pre), len(net.mod_pre)
        w = _columns(weights, k_syn, batch, "weights")  # (K, 1|B)
        b = _columns(biases, n, batch, "biases")  # (n, 1|B)
        g = _columns(gains, k_mod, batch, "gains")  # (M, 1|B)
        self.net, self.batch, self._nin = net, batch, nin
        self.shared = w.shape[1] == b.shape[1] == g.shape[1] == 1
        sl = net.slices
        sig = sl["sigmoid"]

        # Sigmoid neurons accumulate a / 2 (their weights, bias and gains halved: exact in
        # binary floating point), so that one tanh serves the tanh and the sigmoid block.
        half = np.ones(n)
        half[sig] = 0.5

        # Synapses by post (compiled order: by pre name). The accumulator ranks the computed
        # neurons by fan-in, largest first, so that slot k (the k-th synapse of every post
        # that has one) is a prefix of it; slot 0 covers every post (a post without synapses
        # gets a zero-weight dummy).
        syn, fan = _slots(net.syn_post - nin, nc)
        mod, mfan = _slots(net.mod_post - nin, nc)
        rank = sorted(range(nc), key=lambda j: (-fan[j], mfan[j] == 0, -mfan[j]))
        rank_of = np.empty(nc, dtype=np.intp)
        rank_of[rank] = np.arange(nc)
        ids, posts_all = [], []
        self._adds = []
        for k in range(max(1, int(fan.max(initial=0)))):
            posts = [j for j in rank if fan[j] > k] if k else rank
            if k:
                self._adds.append((len(posts), len(ids)))
            ids += [syn[j][k] if fan[j] > k else -1 for j in posts]
            posts_all += posts
        ids_a = np.array(ids, dtype=np.intp)
        real = ids_a >= 0
        syn_pre = net.syn_pre
        if not len(syn_pre):  # no synapses at all: one zero-weight dummy serves every slot
            syn_pre, w = np.zeros(1, dtype=np.intp), np.zeros((1, w.shape[1]))
        self._pre = np.where(real, syn_pre[np.maximum(ids_a, 0)], 0)
        scale = half[np.array(posts_all, dtype=np.intp) + nin][:, None]
        self._w = np.where(real[:, None], w[np.maximum(ids_a, 0)], 0.0) * scale
        self._b = b[nin:][rank] * half[nin:][rank][:, None]

        # Modulations by post (compiled order: by modulator, pre), the posts with the most
        # first, so that modulation slot k is again a prefix.
        self._n_mod = k_mod
        if k_mod:
            mposts = sorted((j for j in rank if mfan[j]), key=lambda j: -mfan[j])
            mids, mpost = [], []
            self._madds = []
            for k in range(int(mfan.max())):
                posts = [j for j in mposts if mfan[j] > k]
                self._madds.append((len(posts), len(mids)))
                mids += [mod[j][k] for j in posts]
                mpost += posts
            mids_a = np.array(mids, dtype=np.intp)
            self._msrc_pre = np.r_[net.mod_src[mids_a], net.mod_pre[mids_a]]
            self._g = g[mids_a] * half[np.array(mpost, dtype=np.intp) + nin][:, None]
            self._mrank = rank_of[np.array(mposts, dtype=np.intp)]
            lo = int(self._mrank[0])
            contiguous = np.array_equal(self._mrank, np.arange(lo, lo + len(mposts)))
            self._mslice = slice(lo, lo + len(mposts)) if contiguous else None

        # Rest state: f(bias) per row, inputs 0, the neurons' initial outputs where given.
        rest = np.broadcast_to(b, (n, batch)).copy()
        np.tanh(rest[sl["tanh"]], out=rest[sl["tanh"]])
        _sigmoid_(rest[sig])
        rest[:nin] = 0.0
        init = net.init_output[:, None]
        self._rest = np.where(np.isnan(init), rest, init)
        self._s = self._rest.copy()
        self._inv = rank_of  # state order <- accumulator order
        self._alloc()

    def _alloc(self) -> None:
        """Preallocated buffers and the views the step works on."""
        B, nc, nin, k = self.batch, self.net.n - self._nin, self._nin, len(self._pre)
        km = len(self._g) if self._n_mod else 0
        # one gather: o_pre of every synapse slot, then o_modulator and o_pre per modulation
        self._gather = np.r_[self._pre, self._msrc_pre] if km else self._pre
        self._buf = np.empty((k + 2 * km, B))
        self._syn = self._buf[:k]
        self._acc = self._buf[:nc]  # slot 0 is the accumulator
        self._add_views = [(self._acc[:m], self._buf[start : start + m]) for m, start in self._adds]
        self._comp = self._s[nin:]
        # the tanh and the sigmoid block are adjacent (neurons are ordered by transfer)
        sl = self.net.slices
        blocks = [b for b in (sl["tanh"], sl["sigmoid"]) if b.stop > b.start]
        lo, hi = (blocks[0].start, blocks[-1].stop) if blocks else (0, 0)
        self._th = self._s[lo:hi] if hi > lo else None
        sig = sl["sigmoid"]
        self._sig = self._s[sig] if sig.stop > sig.start else None
        self._one, self._half = np.array(1.0), np.array(0.5)
        if km:
            self._mterm, self._mpre = self._buf[k : k + km], self._buf[k + km :]
            if self._mslice is not None:
                macc = self._acc[self._mslice]
                self._macc = None
            else:
                macc = np.empty((len(self._mrank), B))
                self._macc = macc
            self._madd_views = [
                (macc[:m], self._mterm[start : start + m]) for m, start in self._madds
            ]

    # -- state ----------------------------------------------------------------------------
    @property
    def o(self) -> np.ndarray:
        """The outputs of every neuron, shape (batch, n): a view of the live state (writing
        into it sets the outputs that feed the next step)."""
        return self._s.T

    def reset(self, o: np.ndarray | None = None) -> None:
        """Back to the rest state, or to the outputs ``o`` of shape (batch, n)."""
        if o is None:
            self._s[...] = self._rest
        else:
            o = np.asarray(o, dtype=float)
            if o.shape != (self.batch, self.net.n):
                raise ValueError(f"o must have shape ({self.batch}, {self.net.n}), got {o.shape}")
            self._s[...] = o.T

    def reset_rows(self, rows: np.ndarray) -> None:
        """Put the individuals selected by ``rows`` (a boolean mask or indices) at rest."""
        self._s[:, rows] = self._rest[:, rows]

    @property
    def rest_state(self) -> np.ndarray:
        return self._rest.T.copy()

    # -- stepping -------------------------------------------------------------------------
    def step(self, u: np.ndarray) -> np.ndarray:
        """Clamp the inputs to ``u`` (batch, n_inputs), update every neuron once.

        Returns the new outputs as a (batch, n) view of the live state (see :attr:`o`); it
        changes with the next step.
        """
        s = self._s
        s[: self._nin] = u.T
        np.take(s, self._gather, axis=0, out=self._buf, mode="clip")
        syn = self._syn
        syn *= self._w
        for acc, term in self._add_views:  # a = (w1 o1 + w2 o2) + w3 o3 + ...
            acc += term
        acc = self._acc
        acc += self._b
        if self._n_mod:
            mt = self._mterm
            mt *= self._g  # g o_m
            mt *= self._mpre  # (g o_m) o_pre
            if self._macc is not None:
                np.take(acc, self._mrank, axis=0, out=self._macc, mode="clip")
            for macc, term in self._madd_views:
                macc += term
            if self._macc is not None:
                acc[self._mrank] = self._macc
        # back to the state's neuron order, then the transfer functions
        np.take(acc, self._inv, axis=0, out=self._comp, mode="clip")
        if self._th is not None:
            np.tanh(self._th, out=self._th)
        if self._sig is not None:
            sg = self._sig
            sg += self._one
            sg *= self._half
        return s.T
