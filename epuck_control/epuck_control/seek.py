"""Layer 2 of the report's controller, as plain logic: an RGB image in, a suggestion out.

The node, the evaluation's fast path and the in-process runner all call this class.
"""
from __future__ import annotations

import numpy as np

from ann_core.network import Ann
from epuck_control.color import (
    DEFAULT_COLOR,
    DEFAULT_THRESHOLD,
    SECTORS,
    binary_of,
    color_weights,
    fill_ahead,
    fill_ahead_of,
    parse_color,
    target_value,
)
from epuck_control.networks import load_layer_network, packaged, suggestion_of


class SeekLayer:
    def __init__(self, network: Ann, target_color: str = DEFAULT_COLOR, threshold: float = DEFAULT_THRESHOLD) -> None:
        self.net = network
        self.set_target(target_color)         # self.weights (3,): V = rgb . weights
        self.threshold = threshold

    @classmethod
    def from_file(cls, path: str | None = None, target_color: str = DEFAULT_COLOR,
                  threshold: float = DEFAULT_THRESHOLD) -> "SeekLayer":
        """The network in `path` (default: the shipped one), checked to be 5-in 2-out.
        ValueError for a colour that cannot be sought."""
        return cls(load_layer_network(path or packaged("seek"), SECTORS, 2, "seek"), target_color, threshold)

    def set_target(self, target_color: str) -> None:
        """Seek another colour from the next image on (ValueError for one that cannot be sought)."""
        self.weights = color_weights(parse_color(target_color))
        self.target_color = target_color

    def suggest(self, rgb: np.ndarray) -> tuple[float, float]:
        """(H, W, 3) uint8 RGB -> (left, right), the network's outputs."""
        return self._suggest_of(target_value(rgb, self.weights))

    def _suggest_of(self, V: np.ndarray) -> tuple[float, float]:
        return suggestion_of(self.net.run(binary_of(V, self.threshold)))

    def inhibition(self, rgb: np.ndarray) -> float:
        """0..1: how much the avoidance layer is to be held back, because what is near and
        ahead is the target (see the arbiter's fusion rule)."""
        return fill_ahead(rgb, self.weights, self.threshold)

    def suggest_all(self, rgb: np.ndarray) -> tuple[float, float, float]:
        """(left, right, inhibition): the seek suggestion as the arbiter takes it (V of the
        image computed once for both)."""
        V = target_value(rgb, self.weights)
        return (*self._suggest_of(V), fill_ahead_of(V, self.threshold))
