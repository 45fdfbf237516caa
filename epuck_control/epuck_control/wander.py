"""Layer 3, wander, as plain logic: the report's further work ("a third layer that could
provide a wandering behaviour ... occasionally turn around in order to look at its
surroundings. When the correct block is spotted layer 2 would again take control").

Inputs, made binary like the other layers' (4,):
  target in view     1 when any of the seek layer's five V bins sees the target colour
  look around        1 during the first `look` s of every `look + explore` s that the
                     target has been out of view (from the start of the run, too)
  wall on the left   1 when the newest obstacle the front IR sensors saw (within the last
  wall on the right  `follow` s) was more on that side (the report's 6 thresholded inputs;
                     a tie counts as left); at most one of the two is 1
and the trained network (ann_core/cases/wander.yml) answers: turn on the spot while it is
time to look and nothing is in view; otherwise, with a wall recently on one side, curve
gently towards that side; quiet when the target is in view or nothing was near.

Why the curve: with nothing in view and nothing near, the report's rule drives straight,
and the avoidance layer turns the robot off every wall like a billiard ball, so a room
with a wall in it holds the robot on the same loop for the whole budget (the target
behind the wall's far end is never seen).  Curving back towards the wall the avoidance
layer has just turned it away from makes the robot follow that wall, and round its end
(wall following, as in Mataric's and the Bug algorithms' boundary following), so the
robot travels along the boundaries of the free space and through their gaps.  In the open
(no wall for `follow` s) it drives straight again.

Why `look` is one whole turn: a turn on the spot at full speed takes
2 pi * axle / (2 * wheel radius * max wheel speed) = 1.30 s, so the look ends on the
heading it began with and the wall following goes on where it was.

The clock is the frame stamp (sim time, ns), so runs repeat exactly.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ann_core.network import Ann
from epuck_common import epuck
from epuck_control.color import DEFAULT_COLOR, DEFAULT_THRESHOLD, color_weights, in_view, parse_color
from epuck_control.ir import DEFAULT_THRESHOLD as IR_THRESHOLD
from epuck_control.ir import binary_inputs as ir_inputs
from epuck_control.networks import load_layer_network, packaged, suggestion_of

INPUTS = ("target in view", "look around", "wall on the left", "wall on the right")
# s: one turn on the spot with the wheels at (-max, +max)
FULL_TURN = 2 * math.pi * epuck.AXLE_LENGTH / (2 * epuck.WHEEL_RADIUS * epuck.MAX_WHEEL_SPEED)


@dataclass(frozen=True)
class WanderTiming:
    look: float = round(FULL_TURN, 2)   # s turning on the spot (1.30: one whole turn)
    explore: float = 5.0                # s driving on (with the avoidance layer) before looking again
    follow: float = 3.0                 # s a wall stays "on the left/right" after the IR last saw it


class WanderLayer:
    def __init__(self, network: Ann, target_color: str = DEFAULT_COLOR, threshold: float = DEFAULT_THRESHOLD,
                 timing: WanderTiming = WanderTiming(), ir_threshold: float = IR_THRESHOLD) -> None:
        self.net = network
        self.set_target(target_color)
        self.threshold = threshold
        self.ir_threshold = ir_threshold
        self.timing = timing
        self.restart()

    @classmethod
    def from_file(cls, path: str | None = None, target_color: str = DEFAULT_COLOR, threshold: float = DEFAULT_THRESHOLD,
                  timing: WanderTiming = WanderTiming(), ir_threshold: float = IR_THRESHOLD) -> "WanderLayer":
        """The network in `path` (default: the shipped one), checked to be 4-in 2-out."""
        return cls(load_layer_network(path or packaged("wander"), len(INPUTS), 2, "wander"), target_color,
                   threshold, timing, ir_threshold)

    def set_target(self, target_color: str) -> None:
        """Another colour counts as the target in view from the next frame on."""
        self.weights = color_weights(parse_color(target_color))
        self.target_color = target_color

    def restart(self) -> None:
        self._lost_ns: int | None = None           # stamp since which the target is out of view
        self._last_ns: int | None = None
        self._wall_ns: int | None = None           # stamp of the newest frame with an obstacle near
        self._wall_left = True                     # ... and whether it was more on the left

    def inputs(self, t: int, rgb: np.ndarray, ranges: np.ndarray) -> np.ndarray:
        """(4,) the network's inputs for the frame at `t` ns: its camera image (H, W, 3) and
        its six front ranges (6,) in m, left to right (ps5 ps6 ps7 ps0 ps1 ps2)."""
        if self._last_ns is not None and t < self._last_ns:
            self.restart()                          # time went back: a new run
        self._last_ns = t
        near = ir_inputs(ranges, self.ir_threshold)          # (6,) 0/1, left three then right three
        if near.any():
            self._wall_ns, self._wall_left = t, bool(near[:3].sum() >= near[3:].sum())
        wall = self._wall_ns is not None and (t - self._wall_ns) * 1e-9 <= self.timing.follow
        sides = [float(wall and self._wall_left), float(wall and not self._wall_left)]
        if in_view(rgb, self.weights, self.threshold):
            self._lost_ns = None
            return np.array([1.0, 0.0, *sides])
        if self._lost_ns is None:
            self._lost_ns = t
        period = self.timing.look + self.timing.explore
        phase = ((t - self._lost_ns) * 1e-9) % period
        return np.array([0.0, 1.0 if phase < self.timing.look else 0.0, *sides])

    def suggest(self, t: int, rgb: np.ndarray, ranges: np.ndarray) -> tuple[float, float]:
        """(left, right), the network's outputs for the frame at `t` ns."""
        return suggestion_of(self.net.run(self.inputs(t, rgb, ranges)))
