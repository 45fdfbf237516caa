"""Layer 3, wander, as plain logic: the report's further work ("a third layer that could
provide a wandering behaviour ... occasionally turn around in order to look at its
surroundings. When the correct block is spotted layer 2 would again take control").

Inputs, made binary like the other layers' (2,):
  target in view  1 when any of the seek layer's five V bins sees the target colour
  look around     1 during the first `look` s of every `look + explore` s that the
                  target has been out of view (from the start of the run, too)
and the trained network (ann_core/cases/wander.yml) answers: turn on the spot while it is
time to look and nothing is in view, quiet otherwise.  At the fused full speed a turn on the
spot takes 1.3 s: the default `look` of 1.5 s sees all round.  A turn costs no path, so a
robot that looks before it drives takes the short way when the target is anywhere in view.

The clock is the frame stamp (sim time, ns), so runs repeat exactly.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ann_core.network import Ann
from epuck_common.networks import load_layer_network, packaged, suggestion_of
from seek_node.preprocess import DEFAULT_THRESHOLD, binary_inputs, color_weights, parse_color

INPUTS = ("target in view", "look around")


@dataclass(frozen=True)
class WanderTiming:
    look: float = 1.5          # s turning on the spot
    explore: float = 5.0       # s driving on (with the avoidance layer) before looking again


class WanderLayer:
    def __init__(self, network: Ann, target_color: str = "green", threshold: float = DEFAULT_THRESHOLD,
                 timing: WanderTiming = WanderTiming()) -> None:
        self.net = network
        self.weights = color_weights(parse_color(target_color))
        self.threshold = threshold
        self.timing = timing
        self.restart()

    @classmethod
    def from_file(cls, path: str | None = None, target_color: str = "green", threshold: float = DEFAULT_THRESHOLD,
                  timing: WanderTiming = WanderTiming()) -> "WanderLayer":
        """The network in `path` (default: the shipped one), checked to be 2-in 2-out."""
        return cls(load_layer_network(path or packaged("wander"), len(INPUTS), 2, "wander"), target_color,
                   threshold, timing)

    def restart(self) -> None:
        self._lost_ns: int | None = None           # stamp since which the target is out of view
        self._last_ns: int | None = None

    def inputs(self, t: int, rgb: np.ndarray) -> np.ndarray:
        """(2,) the network's inputs for the frame at `t` ns."""
        if self._last_ns is not None and t < self._last_ns:
            self.restart()                          # time went back: a new run
        self._last_ns = t
        in_view = bool(binary_inputs(rgb, self.weights, self.threshold).any())
        if in_view:
            self._lost_ns = None
            return np.array([1.0, 0.0])
        if self._lost_ns is None:
            self._lost_ns = t
        period = self.timing.look + self.timing.explore
        phase = ((t - self._lost_ns) * 1e-9) % period
        return np.array([0.0, 1.0 if phase < self.timing.look else 0.0])

    def suggest(self, t: int, rgb: np.ndarray) -> tuple[float, float]:
        """(left, right), the network's outputs for the frame at `t` ns."""
        return suggestion_of(self.net.run(self.inputs(t, rgb)))
