"""The learned controller's layers, as plain logic: three ann_core networks learned from
the world (epuck_gym/learn.py), with no hand-written rule on their path.

    avoid   the six front IR ranges as analog nearness (6,)  -> a suggestion (left, right)
    seek    the target colour's share of each of 8 column bins (8,) -> a suggestion
    fusion  both suggestions and its own previous output (6,) -> the wheels (left, right)

Each layer's network learns what the expert (epuck_eval/expert.py, which sees the map)
would do given only that layer's sensors; the fusion network learns what the expert does
given the two suggestions and the command before (its memory: a turn once begun goes on,
which keeps a reactive controller from dithering in front of a wall).  The wheels are
fractions of the max wheel speed, -1..1.  Nearness: 1 - r / 0.07 m for a range r the
sensor reads, 0 when it reads nothing; -inf (too close to measure) is 1.  A column bin's
share: the fraction of its pixels whose V (color.target_value) is above the seek
threshold, so both the target's bearing and its size (nearness) are in it.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np

from ann_core.network import Ann
from epuck_common import epuck
from epuck_control.color import DEFAULT_COLOR, DEFAULT_THRESHOLD, color_weights, parse_color, target_value
from epuck_control.networks import load_layer_network, suggestion_of

BINS = 8                     # the seek network's column bins
AVOID_INPUTS = ("ps5", "ps6", "ps7", "ps0", "ps1", "ps2")
SEEK_INPUTS = tuple(f"bin{k}" for k in range(BINS))
FUSION_INPUTS = ("avoid left", "avoid right", "seek left", "seek right", "last left", "last right")
OUTPUTS = ("left wheel", "right wheel")
SIZES = {"avoid": len(AVOID_INPUTS), "seek": BINS, "fusion": len(FUSION_INPUTS)}
LAYERS = ("report", "learned")         # a layer node's `layer`, the arbiter's `fusion`


def layer_problem(kind: str) -> str | None:
    """Why `kind` is not a layer node's `layer` (or the arbiter's `fusion`), or None."""
    return None if kind in LAYERS else f"must be one of {', '.join(LAYERS)}, got {kind!r}"


def learned_path(name: str) -> str:
    """The shipped learned network `name` (avoid, seek, fusion)."""
    return str(Path(str(resources.files("ann_core"))) / "networks" / "learned" / f"{name}.net.yml")


def load(name: str, path: str | None = None) -> Ann:
    """Layer `name`'s network from `path` (default: the shipped one), checked for its shape."""
    return load_layer_network(path or learned_path(name), SIZES[name], 2, f"learned {name}")


def nearness(ranges: np.ndarray) -> np.ndarray:
    """(6,) ranges in m -> (6,) 0..1: 1 - r / IR_MAX_RANGE, 0 for nothing seen (+inf), 1
    for too close (-inf).  ValueError for NaN."""
    r = np.asarray(ranges, dtype=float)
    if np.isnan(r).any():
        raise ValueError("NaN range")
    near = 1.0 - np.clip(r, 0.0, epuck.IR_MAX_RANGE) / epuck.IR_MAX_RANGE
    return np.where(r == np.inf, 0.0, near)


def column_shares(V: np.ndarray, threshold: float = DEFAULT_THRESHOLD, bins: int = BINS) -> np.ndarray:
    """(bins,) the share of each run of columns' pixels whose V (H, W) is above threshold,
    the runs left to right as np.array_split cuts them."""
    seen = (V > threshold).mean(axis=0)                                # (W,) per column
    return np.array([part.mean() if part.size else 0.0 for part in np.array_split(seen, bins)])


class LearnedAvoid:
    def __init__(self, network: Ann) -> None:
        self.net = network

    def inputs(self, ranges: np.ndarray) -> np.ndarray:
        return nearness(ranges)

    def answer(self, x: np.ndarray) -> tuple[float, float]:
        """The suggestion (left, right) for inputs x (6,)."""
        return suggestion_of(self.net.run(x))

    def suggest(self, ranges: np.ndarray) -> tuple[float, float]:
        """(6,) front ranges (ps5 ps6 ps7 ps0 ps1 ps2) -> (left, right)."""
        return self.answer(self.inputs(ranges))


class LearnedSeek:
    def __init__(self, network: Ann, target_color: str = DEFAULT_COLOR, threshold: float = DEFAULT_THRESHOLD) -> None:
        self.net, self.threshold = network, threshold
        self.set_target(target_color)

    def set_target(self, target_color: str) -> None:
        self.weights = color_weights(parse_color(target_color))
        self.target_color = target_color

    def inputs(self, rgb: np.ndarray) -> np.ndarray:
        return column_shares(target_value(rgb, self.weights), self.threshold)

    def answer(self, x: np.ndarray) -> tuple[float, float]:
        """The suggestion (left, right) for inputs x (8,)."""
        return suggestion_of(self.net.run(x))

    def suggest(self, rgb: np.ndarray) -> tuple[float, float]:
        """(H, W, 3) uint8 RGB -> (left, right)."""
        return self.answer(self.inputs(rgb))


class LearnedFusion:
    """The learned arbiter's rule: two suggestions and the last output in, the wheels out
    (fractions of the max wheel speed, clipped to -1..1: the speed clamp)."""

    def __init__(self, network: Ann) -> None:
        self.net = network
        self.restart()

    def restart(self) -> None:
        self.last = (0.0, 0.0)

    def inputs(self, avoid: tuple[float, float], seek: tuple[float, float]) -> np.ndarray:
        return np.array([*avoid, *seek, *self.last])

    def wheels(self, avoid: tuple[float, float], seek: tuple[float, float]) -> tuple[float, float]:
        left, right = suggestion_of(self.net.run(self.inputs(avoid, seek)))
        self.last = (min(max(left, -1.0), 1.0), min(max(right, -1.0), 1.0))
        return self.last
