"""The controllers as plain functions of one sensor frame (no ROS), for the evaluation.

`AnnController` is exactly what avoid_node, seek_node and arbiter_node compute together,
built from the same modules and network files: a frame's eight ranges and camera image in,
the Twist (v, omega) out.  One detail makes the two paths agree to the bit: a Range
message carries its range as float32, so the ranges are rounded to float32 here as well.

`BraitenbergController` is a hand-written reactive baseline on the same sensors, with no
learning, so the networks have something honest to beat.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ann_core import serialize
from arbiter_node.fusion import Fusion
from avoid_node.preprocess import DEFAULT_THRESHOLD as IR_THRESHOLD, binary_inputs as ir_inputs
from epuck_common import epuck
from epuck_common.networks import packaged
from seek_node.preprocess import (DEFAULT_THRESHOLD as V_THRESHOLD, binary_inputs as image_inputs,
                                  color_weights, parse_color, sector_values)

FRONT = [epuck.IR_NAMES.index(n) for n in epuck.FRONT_SIX]      # indices of ps5 ps6 ps7 ps0 ps1 ps2


class AnnController:
    name = "ann"

    def __init__(self, avoid_network: str | None = None, seek_network: str | None = None,
                 target_color: str = "green", fusion: Fusion = Fusion()) -> None:
        self.avoid = serialize.load(avoid_network or packaged("avoidance"))
        self.seek = serialize.load(seek_network or packaged("seek"))
        self.weights = color_weights(parse_color(target_color))
        self.fusion = fusion

    def command(self, ranges: np.ndarray, rgb: np.ndarray) -> tuple[float, float]:
        front = np.array([float(np.float32(r)) for r in np.asarray(ranges)[FRONT]])
        A = self.avoid.run(ir_inputs(front, IR_THRESHOLD))
        S = self.seek.run(image_inputs(rgb, self.weights, V_THRESHOLD))
        return self.fusion.twist((float(A[0]), float(A[1])), (float(S[0]), float(S[1])))


@dataclass(frozen=True)
class BraitenbergController:
    """Obstacles push the wheel on their side forward (turning away); the target colour
    slows the wheel on its side (turning toward it)."""
    name = "braitenberg"
    # weight of each sensor's near-ness, ps5 ps6 ps7 ps0 ps1 ps2 (left to right): the left
    # three push the left wheel forward, the right three the right wheel
    avoid_gain: tuple[float, ...] = (0.6, 1.0, 1.6, 1.6, 1.0, 0.6)
    seek_gain: float = 0.5
    target_color: str = "green"

    def __post_init__(self) -> None:
        object.__setattr__(self, "_weights", color_weights(parse_color(self.target_color)))

    def command(self, ranges: np.ndarray, rgb: np.ndarray) -> tuple[float, float]:
        r = np.asarray(ranges)[FRONT]
        near = np.where(np.isfinite(r), 1.0 - np.clip(r, 0.0, epuck.IR_MAX_RANGE) / epuck.IR_MAX_RANGE, 0.0)
        g = np.array(self.avoid_gain)
        push_left = float(near[:3] @ g[:3])        # obstacles on the left speed up the left wheel
        push_right = float(near[3:] @ g[3:])
        left, right = 1.0 + push_left - push_right, 1.0 + push_right - push_left
        if push_left + push_right < 1e-9:
            v = sector_values(rgb, self._weights)
            seen = v > V_THRESHOLD
            if seen.any():
                side = float((np.flatnonzero(seen).mean() - 2.0) / 2.0)   # -1 left .. +1 right
                left, right = 1.0 + self.seek_gain * side, 1.0 - self.seek_gain * side
        m = max(abs(left), abs(right))
        return epuck.twist_from_wheels(left / m * epuck.MAX_WHEEL_SPEED, right / m * epuck.MAX_WHEEL_SPEED)


def make(name: str):
    if name == "ann":
        return AnnController()
    if name == "braitenberg":
        return BraitenbergController()
    raise ValueError(f"unknown controller '{name}' (ann or braitenberg)")
