"""Activation functions and their derivatives, resolved by name through a fixed registry.

Every function acts on the membrane potential u (a 1-D array, one entry per node) through
z = gain * (u - threshold); `derivative` is d f / d u, so it carries the gain.  The
derivative is written in terms of u *and* the already computed output y, because for the
logistic and tanh it is cheapest from y.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

Array = np.ndarray


@dataclass(frozen=True)
class Activation:
    name: str
    # f(z) -> y
    fn: Callable[[Array], Array]
    # df/dz given z and y = f(z)
    dfdz: Callable[[Array, Array], Array]


def _logistic(z: Array) -> Array:
    # 1 / (1 + e^-z) written through tanh: one ufunc, and no overflow for large |z|.
    return 0.5 + 0.5 * np.tanh(0.5 * z)


REGISTRY: dict[str, Activation] = {
    "linear": Activation("linear", lambda z: z.copy(), lambda z, y: np.ones_like(z)),
    "logistic": Activation("logistic", _logistic, lambda z, y: y * (1.0 - y)),
    "tanh": Activation("tanh", np.tanh, lambda z, y: 1.0 - y * y),
    # The step has no useful derivative; backprop through it sees zero (it is for Hebbian
    # and hand-built networks).
    "step": Activation("step", lambda z: (z >= 0).astype(float), lambda z, y: np.zeros_like(z)),
    "relu": Activation("relu", lambda z: np.maximum(z, 0.0), lambda z, y: (z > 0).astype(float)),
}
ALIASES = {"sigmoid": "logistic", "positive-linear": "relu", "positive_linear": "relu",
           "identity": "linear", "threshold": "step"}
NAMES = sorted(set(REGISTRY) | set(ALIASES))


def resolve(name: str) -> Activation:
    """The activation registered under `name` (or one of its aliases); KeyError if none."""
    return REGISTRY[ALIASES.get(name, name)]


def canonical(name: str) -> str:
    return ALIASES.get(name, name)


def compile_pair(act: Activation, gain: float, threshold: float):
    """Specialised (f(u), f'(u, y)) closures for one layer.

    These are on the hot path of every forward and backward step, so the common cases
    (gain 1, threshold 0; linear and logistic) skip the arithmetic they do not need.
    f' returns None where it is identically 1 (callers then skip the multiplication).
    """
    plain = gain == 1.0 and threshold == 0.0
    if act.name == "linear" and plain:
        return (lambda u: u), (lambda u, y: None)
    if act.name == "logistic" and plain:
        return (lambda u: 0.5 + 0.5 * np.tanh(0.5 * u)), (lambda u, y: y * (1.0 - y))
    if act.name == "tanh" and plain:
        return np.tanh, (lambda u, y: 1.0 - y * y)
    return ((lambda u: apply(act, u, gain, threshold)),
            (lambda u, y: derivative(act, u, y, gain, threshold)))


def apply(act: Activation, u: Array, gain: float, threshold: float) -> Array:
    return act.fn(gain * (u - threshold))


def derivative(act: Activation, u: Array, y: Array, gain: float, threshold: float) -> Array:
    return gain * act.dfdz(gain * (u - threshold), y)
