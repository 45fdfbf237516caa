"""Layer 1 of the report's controller, as plain logic: six IR ranges in, a suggestion out.

The suggestion is the network's two outputs and, beyond the report, the caution C of the
same ranges (sweep.py): how near the nearest obstacle in the robot's way is.

The node, the evaluation's fast path and the in-process runner all call this class; no
copy of the rule lives anywhere else.
"""
from __future__ import annotations

import numpy as np

from ann_core.network import Ann
from epuck_common import epuck
from epuck_control.ir import DEFAULT_THRESHOLD, binary_inputs
from epuck_control.networks import load_layer_network, packaged, suggestion_of
from epuck_control.sweep import Caution, Sweep

INPUTS = epuck.FRONT_SIX                        # ps5 ps6 ps7 ps0 ps1 ps2, left to right
# indices of those sensors in the simulator's ps0..ps7 order
FRONT = np.array([epuck.IR_NAMES.index(n) for n in INPUTS])


class AvoidanceLayer:
    def __init__(self, network: Ann, threshold: float = DEFAULT_THRESHOLD, sweep: Sweep = Sweep()) -> None:
        self.net = network
        self.threshold = threshold
        self.caution = Caution(INPUTS, sweep)      # (6,) ranges in INPUTS order -> C in 0..1

    @classmethod
    def from_file(cls, path: str | None = None, threshold: float = DEFAULT_THRESHOLD,
                  sweep: Sweep = Sweep()) -> "AvoidanceLayer":
        """The network in `path` (default: the shipped one), checked to be 6-in 2-out."""
        return cls(load_layer_network(path or packaged("avoidance"), len(INPUTS), 2, "avoidance"), threshold, sweep)

    def suggest(self, ranges: np.ndarray) -> tuple[float, float]:
        """(6,) ranges in m, in INPUTS order -> (left, right), the network's outputs."""
        return suggestion_of(self.net.run(binary_inputs(ranges, self.threshold)))

    def suggest_all(self, ranges8: np.ndarray, t: int | None = None,
                    odom: tuple[float, float, float] | None = None, with_caution: bool = True) -> tuple:
        """(left, right, caution, caution out of view) from all eight ranges in ps0..ps7
        order: the avoidance suggestion as the arbiter takes it (the cautions with memory
        need the frame's stamp and odometry pose, sweep.py); (left, right) without
        `with_caution`, for an arbiter without the reflex (it costs about as much as the
        network)."""
        front = np.asarray(ranges8)[FRONT]
        return (*self.suggest(front), *self.caution.both(front, t, odom)) if with_caution else self.suggest(front)
