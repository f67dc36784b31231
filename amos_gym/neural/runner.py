"""Batched stepping of a compiled network: state of shape (batch, n), batch axis first."""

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
        self.net = net
        self.batch = batch
        self.shared = params.ndim == 1
        nin = net.n_inputs
        w = net.dense_weights(params)[..., nin:, :]  # rows: computed neurons only
        self._wt = w.T.copy() if self.shared else w  # (n, n_comp) or (B, n_comp, n)
        self._b = net.biases(params)[..., nin:]
        self._g = net.gains(params)
        self._mod = len(net.mod_src) > 0
        smod = np.zeros((len(net.mod_src), net.n - nin))
        smod[np.arange(len(net.mod_src)), net.mod_post - nin] = 1.0
        self._smod = smod
        sl = net.slices
        self._tanh = slice(sl["tanh"].start, sl["tanh"].stop)
        self._sig = slice(sl["sigmoid"].start, sl["sigmoid"].stop)
        f_bias = net.biases(params) * np.ones((batch, 1))
        init = np.broadcast_to(net.init_output, (batch, net.n))
        np.tanh(f_bias[:, self._tanh], out=f_bias[:, self._tanh])
        _sigmoid_(f_bias[:, self._sig])
        f_bias[:, :nin] = 0.0
        self._rest = np.where(np.isnan(init), f_bias, init)
        self.o = self._rest.copy()

    def reset(self, o: np.ndarray | None = None) -> None:
        self.o = self._rest.copy() if o is None else np.array(o, dtype=float)

    @property
    def rest_state(self) -> np.ndarray:
        return self._rest.copy()

    def step(self, u: np.ndarray) -> np.ndarray:
        """Clamp the inputs to ``u`` (batch, n_inputs), update every neuron once; return o."""
        o = self.o
        nin = self.net.n_inputs
        o[:, :nin] = u
        if self.shared:
            a = o @ self._wt
        else:
            a = np.matmul(self._wt, o[:, :, None])[:, :, 0]
        a += self._b
        if self._mod:
            net = self.net
            a += (self._g * o[:, net.mod_src] * o[:, net.mod_pre]) @ self._smod
        new = np.empty_like(o)
        new[:, :nin] = u
        new[:, nin:] = a
        np.tanh(new[:, self._tanh], out=new[:, self._tanh])
        _sigmoid_(new[:, self._sig])
        self.o = new
        return new
