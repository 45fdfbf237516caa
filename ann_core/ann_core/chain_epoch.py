"""One epoch of per-sample backpropagation on a plain chain, compiled with numba.

A per-sample step of the report's small networks (6-6-2, 5-5-2, 2-2-1) is some thirty
numpy calls on arrays of 2 to 42 numbers, so numpy's per-call overhead, not arithmetic,
is what it costs (~13 us a step).  Here the whole pass over a task's rows is one compiled
call: the same rule, in the same per-sample order, as `Ann._chain_step` (forward, error
measured before the step, delta back through the old weights, then the step):

    for each row (x, t):
        out_0 = [f_0(x), 1?];  u_i = W_i-1 @ out_i-1,  out_i = [f_i(u_i), 1?]     (i = 1..L)
        e = y_L - t;  err += e . e
        delta_L = e * f_L'(u_L)
        for i = L..1:  back = (W_i-1[:, :n_i-1].T @ delta_i) * f_i-1'(u_i-1)    (not for the input)
                       W_i-1 -= (lr_i-1 * delta_i) outer out_i-1;  delta_i-1 = back

A plain chain (`Ann._chain`) is layers each fed only by the one before, every arc there,
every link trained by backprop, every layer active.  The sums run in a fixed left-to-right
order, so the weights agree with numpy's (whose matrix products may sum in another
order) to rounding, not to the bit.  Activations are the registry's, by code; a network
whose activation has no code here trains on the numpy path.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ann_core.activations import canonical

# canonical activation name -> code in _f / _dfdz below
CODES = {"linear": 0, "logistic": 1, "tanh": 2, "step": 3, "relu": 4}


@njit(cache=True)
def _f(code, z):
    if code == 0:
        return z
    if code == 1:
        return 0.5 + 0.5 * math.tanh(0.5 * z)     # the logistic, as activations._logistic
    if code == 2:
        return math.tanh(z)
    if code == 3:
        return 1.0 if z >= 0.0 else 0.0
    return z if z > 0.0 else 0.0


@njit(cache=True)
def _dfdz(code, z, y):
    if code == 0:
        return 1.0
    if code == 1:
        return y * (1.0 - y)
    if code == 2:
        return 1.0 - y * y
    if code == 3:
        return 0.0
    return 1.0 if z > 0.0 else 0.0


@njit(cache=True)
def epoch(Ws, outs, us, size, code, gain, threshold, rate, X, T):
    """One pass over the rows X (rows, n_0) with targets T (rows, n_L); returns the total
    squared error seen, each row's just before its step.

    Ws: L weight matrices, Ws[i] (size[i+1], size[i] + bias_i), updated in place.
    outs: L+1 output vectors [y..., 1 if bias] (the layers' own `out` arrays, so the
    network's activations are left as after the last row); us: L+1 scratch vectors
    (size[i],) that receive the membrane potentials.  Per layer: size, activation code,
    gain, threshold; per link: learning rate.
    """
    L = len(Ws)
    width = 0
    for i in range(L + 1):
        width = max(width, size[i])
    delta = np.empty(width)
    back = np.empty(width)
    err = 0.0
    for r in range(X.shape[0]):
        # forward: y = f(gain * (u - threshold)); the input layer's u is the row itself
        out, u = outs[0], us[0]
        for j in range(size[0]):
            u[j] = X[r, j]
            out[j] = _f(code[0], gain[0] * (X[r, j] - threshold[0]))
        for i in range(1, L + 1):
            W, pre, out, u = Ws[i - 1], outs[i - 1], outs[i], us[i]
            for j in range(size[i]):
                acc = 0.0
                for k in range(W.shape[1]):
                    acc += W[j, k] * pre[k]
                u[j] = acc
                out[j] = _f(code[i], gain[i] * (acc - threshold[i]))
        # output error and delta
        out, u = outs[L], us[L]
        for j in range(size[L]):
            e = out[j] - T[r, j]
            err += e * e
            z = gain[L] * (u[j] - threshold[L])
            delta[j] = e * (gain[L] * _dfdz(code[L], z, out[j]))
        # backward: through the old weights first, then the step
        for i in range(L, 0, -1):
            W, pre, upre = Ws[i - 1], outs[i - 1], us[i - 1]
            n_post, n_pre = size[i], size[i - 1]
            if i > 1:
                for k in range(n_pre):
                    acc = 0.0
                    for j in range(n_post):
                        acc += W[j, k] * delta[j]
                    z = gain[i - 1] * (upre[k] - threshold[i - 1])
                    back[k] = acc * (gain[i - 1] * _dfdz(code[i - 1], z, pre[k]))
            for j in range(n_post):
                step = rate[i - 1] * delta[j]
                for k in range(W.shape[1]):
                    W[j, k] -= step * pre[k]
            if i > 1:
                for k in range(n_pre):
                    delta[k] = back[k]
    return err


@dataclass(frozen=True, eq=False)
class CompiledEpoch:
    """`epoch`'s fixed arguments for one network's chain: its layers from the input on, and
    their links' weight matrices (the links' own arrays, so the steps land in the network)."""
    layers: tuple                     # the network's Layer objects, input first
    Ws: tuple                         # L weight matrices, link i from layer i to layer i + 1
    outs: tuple                       # the layers' own `out` vectors (kept: reset() writes in place)
    us: tuple                         # L + 1 scratch potential vectors
    size: np.ndarray                  # (L + 1,) int64
    code: np.ndarray                  # (L + 1,) int64, CODES
    gain: np.ndarray                  # (L + 1,)
    threshold: np.ndarray             # (L + 1,)
    rate: np.ndarray                  # (L,) learning rates

    @classmethod
    def of(cls, layers: list, links: list) -> "CompiledEpoch | None":
        """For a plain chain's layers (input first) and links (in order); None when some
        layer's activation has no compiled code."""
        codes = [CODES.get(canonical(layer.act.name)) for layer in layers]
        if None in codes:
            return None
        return cls(tuple(layers), tuple(link.W for link in links), tuple(layer.out for layer in layers),
                   tuple(np.zeros(layer.size) for layer in layers),
                   np.array([layer.size for layer in layers], dtype=np.int64), np.array(codes, dtype=np.int64),
                   np.array([layer.spec.gain for layer in layers], dtype=float),
                   np.array([layer.spec.threshold for layer in layers], dtype=float),
                   np.array([link.spec.learning_rate for link in links], dtype=float))

    def __call__(self, inputs: np.ndarray, targets: np.ndarray) -> float:
        """One epoch over (rows, n_in) inputs and (rows, n_out) targets: the total squared
        error seen; the layers' activations and potentials left as after the last row."""
        X = np.ascontiguousarray(inputs, dtype=float)      # no copy when it is already
        T = np.ascontiguousarray(targets, dtype=float)
        err = epoch(self.Ws, self.outs, self.us, self.size, self.code, self.gain, self.threshold, self.rate, X, T)
        for layer, u in zip(self.layers, self.us):
            layer.u = u
        return float(err)
