"""Arc patterns: which (post node, pre node) pairs a link connects.

A mask has shape (n_post, n_pre + bias): row j is post node j, column i pre node i, the
bias node (if the pre layer has one) in the last column.  See script.py for the meaning
of each connection type; here the nodes are compared by index only.
"""
from __future__ import annotations

import numpy as np

from ann_core.script import LinkSpec


def arc_mask(link: LinkSpec, n_pre: int, bias: bool, n_post: int) -> np.ndarray:
    """Boolean mask (n_post, n_pre + bias) of the arcs that exist."""
    cols = n_pre + int(bias)
    if link.mask is not None:                      # a saved network: the pattern as saved
        return np.array(link.mask, dtype=bool)
    ctype = link.connection_type
    mask = np.zeros((n_post, cols), dtype=bool)
    post_idx = np.arange(n_post)[:, None]          # (n_post, 1)
    pre_idx = np.arange(n_pre)[None, :]            # (1, n_pre)
    if ctype == "full":
        mask[:, :n_pre] = True
    elif ctype == "one-to-one":
        mask[:, :n_pre] = post_idx == pre_idx
    elif ctype == "triangular":
        mask[:, :n_pre] = pre_idx <= post_idx
    elif ctype == "stochastic":
        rng = np.random.default_rng(link.connection_seed)
        mask[:, :n_pre] = rng.random((n_post, n_pre)) < link.connection_probability
    elif ctype == "custom":
        for pre, post, _w in link.arcs or ():
            mask[post, n_pre if pre == -1 else pre] = True
        return mask
    else:  # the parser admits only the types above
        raise ValueError(f"unknown connection type {ctype!r}")
    if bias:
        mask[:, n_pre] = True
    return mask


def initial_weights(link: LinkSpec, mask: np.ndarray, n_pre: int,
                    rng: np.random.Generator) -> np.ndarray:
    """Weights (same shape as mask), zero where there is no arc.

    Custom arcs carry their own weights unless the link gives a matrix.
    """
    w = link.weights
    if _is_matrix(w):
        out = np.array(w, dtype=float)
    elif link.connection_type == "custom" and link.mask is None:
        out = np.zeros(mask.shape)
        for pre, post, weight in link.arcs or ():
            out[post, n_pre if pre == -1 else pre] = weight
    elif isinstance(w, tuple):
        low, high = w
        out = rng.uniform(low, high, size=mask.shape)
    else:
        out = np.full(mask.shape, float(w))
    return np.where(mask, out, 0.0)


def _is_matrix(w: object) -> bool:
    return isinstance(w, tuple) and bool(w) and isinstance(w[0], tuple)
