"""Unsupervised learning rules, resolved by name through a fixed registry.

Each rule maps (W, x, y, eta) to the weight change dW, where
    W  (n_post, n_pre[+1])  the link's weights,
    x  (n_pre[+1],)         pre-synaptic activations (the bias node's constant 1 last),
    y  (n_post,)            post-synaptic activations.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

Rule = Callable[[np.ndarray, np.ndarray, np.ndarray, float], np.ndarray]


def hebbian(W: np.ndarray, x: np.ndarray, y: np.ndarray, eta: float) -> np.ndarray:
    """General Hebbian rule: dw_ji = eta * y_j * x_i."""
    return eta * np.outer(y, x)


def oja(W: np.ndarray, x: np.ndarray, y: np.ndarray, eta: float) -> np.ndarray:
    """Oja's rule: dw_ji = eta * y_j * (x_i - y_j * w_ji).

    The decay term keeps each post node's weight vector near unit length, where plain
    Hebbian learning grows without bound.
    """
    return eta * y[:, None] * (x[None, :] - y[:, None] * W)


UNSUPERVISED: dict[str, Rule] = {"hebbian": hebbian, "oja": oja}
