"""A privileged expert: wheel speeds from the map and the true pose (no ROS here).

It sees what the robot cannot: the world's shapes and where the robot is.  It plans once
per world, a field of the cost to the target over the free space (shortest_path.py's grid
and Dijkstra, each step's cost raised near obstacles so that the field leads along the
middle of the free space: DistanceField's `margin` and `penalty`), and each frame it looks
`look` m around the robot for the direction in which the field falls most, and steers
there:

    e = wrap(phi - yaw),   forward = max(cos e, 0)^2,   turn = clip(gain e, -1, 1)
    (left, right) = (forward - 0.7 turn, forward + 0.7 turn), scaled into -1..1

so it turns on the spot when the way lies behind it and drives full speed when it lies
ahead.  Between two ways of nearly the same cost it keeps the one it took the frame before
(`stick`): the labels of neighbouring frames then agree.  Its answers are the labels the learned controller imitates (epuck_gym/learn.py)
and what teach mode offers (epuck_gym/teach.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from epuck_eval.shortest_path import DistanceField


@dataclass(frozen=True)
class ExpertConfig:
    look: float = 0.04          # m: the radius it samples the field on
    headings: int = 32          # directions sampled
    gain: float = 1.5           # turn per rad of heading error
    margin: float = 0.05        # m beyond the body's radius that a gap counts as narrow
    penalty: float = 4.0        # how much dearer a step next to a surface is than one in the open
    stick: float = 0.01         # cost (m of the field) of turning the chosen way all round: hysteresis


class Expert:
    """The expert of one robot of one world."""

    def __init__(self, world, robot: int = 0, config: ExpertConfig = ExpertConfig()) -> None:
        self.world, self.robot, self.config = world, robot, config
        self.field = DistanceField(world, robot, margin=config.margin, penalty=config.penalty)
        self._offsets = np.linspace(-math.pi, math.pi, config.headings, endpoint=False)
        self._last: float | None = None        # the direction chosen the frame before

    def restart(self) -> None:
        self._last = None

    def values(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The field at points (x, y) (n,): inf outside the free space."""
        g = self.field.grid
        c = g.config
        i = np.clip(((x + c.arena_width / 2) / g.resolution).astype(int), 0, g.nx - 1)
        j = np.clip(((y + c.arena_height / 2) / g.resolution).astype(int), 0, g.ny - 1)
        return np.where(g.free[i, j], self.field.field[i, j], np.inf)

    def heading(self, x: float, y: float, yaw: float) -> float | None:
        """The direction (rad) in which the field falls most within `look`; None when the
        field is infinite all round (no way to the target from here)."""
        angles = yaw + self._offsets
        r = self.config.look
        v = self.values(x + r * np.cos(angles), y + r * np.sin(angles))
        if self._last is not None:
            # two ways of nearly the same cost (round either side of a block): keep the one
            # taken, so that the labels of neighbouring frames agree
            v = v + self.config.stick * (1.0 - np.cos(angles - self._last)) / 2
        k = int(np.argmin(v))
        if not math.isfinite(v[k]):
            return None
        self._last = float(angles[k])
        return self._last

    def wheels(self, pose: tuple[float, float, float] | None = None) -> tuple[float, float]:
        """(left, right) in -1..1 (fractions of the max wheel speed) from the robot's pose
        (default: its true pose now)."""
        x, y, yaw = pose if pose is not None else self.world.robots[self.robot].pose
        phi = self.heading(x, y, yaw)
        if phi is None:
            return 0.0, 0.0
        e = math.atan2(math.sin(phi - yaw), math.cos(phi - yaw))
        forward = max(math.cos(e), 0.0) ** 2
        turn = min(max(self.config.gain * e, -1.0), 1.0)
        left, right = forward - 0.7 * turn, forward + 0.7 * turn
        m = max(1.0, abs(left), abs(right))
        return left / m, right / m
