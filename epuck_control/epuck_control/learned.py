"""The learned controller's layers, as plain logic: three ann_core networks learned from
the world (epuck_gym/learn.py), with no hand-written rule on their path.

    avoid   the six front IR ranges as analog nearness (6,)          -> a suggestion (left, right)
    seek    the target colour's share of each of 8 column bins, how long
            it has been lost, and the shares' trace (8, 9 or 17,)    -> a suggestion
    fusion  both suggestions (4,)                                     -> the wheels (left, right)

Each layer's network learns what the expert (epuck_eval/expert.py, which sees the map)
would do given only that layer's sensors; the fusion network learns what the expert does
given the two suggestions.  The wheels are fractions of the max wheel speed, -1..1.
Nearness: 1 - r / 0.07 m for a range r the sensor reads, 0 when it reads nothing; -inf (too
close to measure) is 1.  A column bin's share: the fraction of its pixels whose V
(color.target_value) is above the seek threshold, so both the target's bearing and its
size (nearness) are in it.

Memory, read by a seek network wider than 8: `lost`, 1 - 0.97^n after n frames (this one
included) in which no pixel of the target colour was seen, 0 in a frame that sees one: a
robot that has turned on the spot for seconds without seeing the target "knows" it (a
memoryless network answers the empty view with one fixed command, a circle for ever).
A 17-wide one also reads the trace T <- 0.9 T + 0.1 shares of the frames before, so a
target that has just left the view is still "on the left" for a second or two.  Not the
command driven the frame before: fed that, an imitation learns to copy it (the frames of
a drive are alike) and drives on into walls.  What each measured: docs/learning.md.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np

from ann_core import serialize
from ann_core.network import Ann
from epuck_common import epuck
from epuck_control.color import DEFAULT_COLOR, DEFAULT_THRESHOLD, color_weights, parse_color, target_value
from epuck_control.networks import load_layer_network, suggestion_of

BINS = 8                     # the seek network's column bins
TRACE = 0.9                  # the seek layer's memory: the trace keeps this much a frame
LOST = 0.97                  # 1 - lost keeps this much a frame without the target (~1.5 s to 0.5)
AVOID_INPUTS = ("ps5", "ps6", "ps7", "ps0", "ps1", "ps2")
SEEK_INPUTS = tuple(f"bin{k}" for k in range(BINS)) + ("lost",) + tuple(f"trace{k}" for k in range(BINS))
FUSION_INPUTS = ("avoid left", "avoid right", "seek left", "seek right")
OUTPUTS = ("left wheel", "right wheel")
SIZES = {"avoid": len(AVOID_INPUTS), "seek": len(SEEK_INPUTS), "fusion": len(FUSION_INPUTS)}
# how wide a seek network may be: what of SEEK_INPUTS it reads
SEEK_MEMORIES = {"none": BINS, "lost": BINS + 1, "trace": len(SEEK_INPUTS)}
LAYERS = ("report", "learned")         # a layer node's `layer`, the arbiter's `fusion`


def layer_problem(kind: str) -> str | None:
    """Why `kind` is not a layer node's `layer` (or the arbiter's `fusion`), or None."""
    return None if kind in LAYERS else f"must be one of {', '.join(LAYERS)}, got {kind!r}"


def learned_path(name: str) -> str:
    """The shipped learned network `name` (avoid, seek, fusion)."""
    return str(Path(str(resources.files("ann_core"))) / "networks" / "learned" / f"{name}.net.yml")


def load(name: str, path: str | None = None) -> Ann:
    """Layer `name`'s network from `path` (default: the shipped one), checked for its shape
    (a seek network: 8, 9 or 17 inputs, SEEK_MEMORIES)."""
    path = path or learned_path(name)
    if name == "seek":
        width = serialize.load(path).input.size
        if width in SEEK_MEMORIES.values():
            return load_layer_network(path, width, 2, "learned seek")
    return load_layer_network(path, SIZES[name], 2, f"learned {name}")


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
        self.restart()

    def set_target(self, target_color: str) -> None:
        self.weights = color_weights(parse_color(target_color))
        self.target_color = target_color

    def restart(self) -> None:
        """A new run: nothing seen lately."""
        self.trace = np.zeros(BINS)
        self.lost = 0.0
        self._last_t: int | None = None

    def inputs(self, rgb: np.ndarray, t: int | None = None) -> np.ndarray:
        """(17,): this image's column shares, how long the target has been lost, then the
        trace of the shares before; the memory moves on (call once a frame).  `t`: the frame's
        stamp (ns): earlier than the last, a new run."""
        if t is not None:
            if self._last_t is not None and t < self._last_t:
                self.restart()
            self._last_t = t
        shares = column_shares(target_value(rgb, self.weights), self.threshold)
        self.lost = 0.0 if shares.any() else 1.0 - LOST * (1.0 - self.lost)
        x = np.concatenate([shares, [self.lost], self.trace])
        self.trace = TRACE * self.trace + (1.0 - TRACE) * shares
        return x

    def answer(self, x: np.ndarray) -> tuple[float, float]:
        """The suggestion (left, right) for inputs x (17,): the network reads the first
        8 (the shares), 9 (and `lost`) or all 17 (the trace too), as wide as it is."""
        return suggestion_of(self.net.run(x[:self.net.input.size]))

    def suggest(self, rgb: np.ndarray, t: int | None = None) -> tuple[float, float]:
        """(H, W, 3) uint8 RGB of the frame at `t` -> (left, right)."""
        return self.answer(self.inputs(rgb, t))


class LearnedFusion:
    """The learned arbiter's rule: two suggestions in, the wheels out (fractions of the max
    wheel speed, clipped to -1..1: the speed clamp)."""

    def __init__(self, network: Ann) -> None:
        self.net = network

    def wheels(self, avoid: tuple[float, float], seek: tuple[float, float]) -> tuple[float, float]:
        left, right = suggestion_of(self.net.run(np.array([*avoid, *seek])))
        return min(max(left, -1.0), 1.0), min(max(right, -1.0), 1.0)
