"""Batched stepping of a compiled network.

The public state ``o`` has shape (batch, n), batch axis first. Internally the state is kept
neuron-major, (n, batch), so that each transfer block and each synapse gather is a
contiguous row operation, which is what makes a population step cheap.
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


class NetworkRunner:
    """Steps a :class:`CompiledNetwork` for a batch of individuals.

    ``params`` is a full parameter vector of shape (P,), shared by the whole batch, or an
    array of shape (batch, P) with one parameter set per individual (a CMA-ES population).
    Shared parameters step with one dense matrix product; per-individual parameters gather
    the presynaptic outputs of every synapse and sum them per postsynaptic neuron.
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
        if params.ndim == 2 and batch == 1:
            params = params[0]  # one individual: the shared path is the same network
        self.net = net
        self.batch = batch
        self.shared = params.ndim == 1
        nin, n = net.n_inputs, net.n
        ncomp = n - nin
        if self.shared:
            # One product gives the plain input of every neuron and, stacked below it, the
            # modulated part per modulator neuron: a = W s + sum_k o_k (G_k s).
            w = net.dense_weights(params)[nin:, :]  # (n_comp, n)
            gains = net.gains(params)
            self._mod_srcs = sorted(set(net.mod_src.tolist()))
            blocks = [w]
            for k in self._mod_srcs:
                g = np.zeros((ncomp, n))
                sel = net.mod_src == k
                np.add.at(g, (net.mod_post[sel] - nin, net.mod_pre[sel]), gains[sel])
                blocks.append(g)
            self._w = np.ascontiguousarray(np.vstack(blocks))
        else:
            order = np.argsort(net.syn_post, kind="stable")
            post = net.syn_post[order]
            self._pre = net.syn_pre[order]
            self._wt = np.ascontiguousarray(net.weights(params)[:, order].T)  # (K, B)
            self._starts = np.r_[0, np.flatnonzero(np.diff(post)) + 1]
            self._posts = post[self._starts] - nin
            self._dense_posts = len(self._posts) == ncomp
        b = net.biases(params)
        self._b = (b[nin:, None] if self.shared else b[:, nin:].T).copy()  # (n_comp, 1|B)
        g = net.gains(params)
        self._g = g[:, None] if self.shared else np.ascontiguousarray(g.T)  # (M, 1|B)
        self._mod = len(net.mod_src) > 0
        self._smod = np.zeros((ncomp, len(net.mod_src)))
        self._smod[net.mod_post - nin, np.arange(len(net.mod_src))] = 1.0
        sl = net.slices
        self._tanh, self._sig = sl["tanh"], sl["sigmoid"]
        rest = np.broadcast_to(b[:, None] if self.shared else b.T, (n, batch)).copy()
        np.tanh(rest[self._tanh], out=rest[self._tanh])
        _sigmoid_(rest[self._sig])
        rest[:nin] = 0.0
        init = net.init_output[:, None]
        self._rest = np.where(np.isnan(init), rest, init)
        self._s = self._rest.copy()

    @property
    def o(self) -> np.ndarray:
        """The outputs of every neuron, shape (batch, n) (a view of the state)."""
        return self._s.T

    def reset(self, o: np.ndarray | None = None) -> None:
        self._s = self._rest.copy() if o is None else np.array(o, dtype=float).T.copy()

    def reset_rows(self, rows: np.ndarray) -> None:
        """Put the individuals selected by ``rows`` (a boolean mask or indices) at rest."""
        self._s[:, rows] = self._rest[:, rows]

    @property
    def rest_state(self) -> np.ndarray:
        return self._rest.T.copy()

    def step(self, u: np.ndarray) -> np.ndarray:
        """Clamp the inputs to ``u`` (batch, n_inputs), update every neuron once.

        Returns the new outputs as a (batch, n) view; it stays valid until the next step.
        """
        s = self._s
        nin = self.net.n_inputs
        s[:nin] = u.T
        if self.shared:
            z = self._w @ s
            nc = self.net.n - nin
            a = z[:nc]
            for i, k in enumerate(self._mod_srcs, start=1):
                a += s[k] * z[i * nc : (i + 1) * nc]
        else:
            p = s[self._pre]
            p *= self._wt
            summed = np.add.reduceat(p, self._starts, axis=0)
            if self._dense_posts:
                a = summed
            else:
                a = np.zeros((self.net.n - nin, self.batch))
                a[self._posts] = summed
        a += self._b
        if self._mod and not self.shared:
            net = self.net
            a += self._smod @ (self._g * s[net.mod_src] * s[net.mod_pre])
        new = np.empty_like(s)
        new[:nin] = s[:nin]
        new[nin:] = a
        np.tanh(new[self._tanh], out=new[self._tanh])
        _sigmoid_(new[self._sig])
        self._s = new
        return new.T
