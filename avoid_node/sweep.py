"""How close the robot is to driving into something: the caution C in 0..1 (no ROS here).

The report's avoidance inputs are binary: a block 6 cm away and one touching the body read
the same 1, and the fused command always drives the faster wheel at full speed.  So the
robot squeezes between blocks and scrapes corners it has already seen.  The caution says
how near the nearest obstacle is *in the way*, so that the arbiter can take forward speed
away (arbiter_node/reflex.py) while the trained networks still choose the direction.

In the way: the e-puck is a disc of radius R.  Driving straight ahead it sweeps the band
|y| < R of its own frame, and only what lies in that band can be hit by driving forward
(turning on the spot sweeps nothing new).  Each IR ray that hits something gives a point
p = sensor position + range * sensor direction (body frame, x ahead, y left).  A point in
the band, |p_y| < R + margin, is reached after the robot has driven
    gap = p_x - sqrt((R + margin)^2 - p_y^2)
and the caution is

    C = max over points in the band of clip((far - gap) / (far - near), 0, 1)

so C = 0 with nothing within `far` ahead, and 1 at `near`; a point already within the band
of the centre and not behind it (something within `margin` of the body, ahead or abeam)
has no way left: C = 1.  Points beside the band (a wall alongside more than `margin` from
the body, the side sensors of a robot in a corridor) give no caution: the robot may pass
anything it fits past.  Defaults: far 3 cm, near 1 cm, margin 5 mm (the robot passes a gap
of 2 (R + margin) = 8.4 cm).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from epuck_common import epuck


@dataclass(frozen=True)
class Sweep:
    far: float = 0.03           # m of gap at which the caution starts
    near: float = 0.01          # m of gap at which it is 1 (no forward speed left)
    margin: float = 0.005       # m added to the body radius: the band a forward drive sweeps

    def problem(self) -> str | None:
        """Why these values cannot work, or None."""
        if not (0.0 <= self.near < self.far):
            return f"near ({self.near:g}) must be at least 0 and below far ({self.far:g})"
        if self.margin < 0.0:
            return f"margin ({self.margin:g}) must be at least 0"
        return None


def sensor_geometry(names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x, y, heading) arrays, each (len(names),), of the named IR sensors in the body frame."""
    by_name = {s.name: s for s in epuck.IR_SENSORS}
    sensors = [by_name[n] for n in names]
    return (np.array([s.x for s in sensors]), np.array([s.y for s in sensors]),
            np.array([s.heading for s in sensors]))


class Caution:
    """C from the ranges of the sensors `names` (in that order)."""

    def __init__(self, names: tuple[str, ...], sweep: Sweep = Sweep()) -> None:
        problem = sweep.problem()
        if problem:
            raise ValueError(problem)
        self.sweep = sweep
        x, y, heading = sensor_geometry(names)
        self._x, self._y = x, y
        self._cos, self._sin = np.cos(heading), np.sin(heading)
        self._band = epuck.BODY_RADIUS + sweep.margin

    def gaps(self, ranges: np.ndarray) -> np.ndarray:
        """(n,) m the robot can drive straight ahead before touching what each ray hit
        (+inf: that ray hit nothing in the band).  +inf ranges hit nothing; -inf (too close
        to measure, REP 117) counts as touching the sensor."""
        r = np.asarray(ranges, dtype=float)
        if np.isnan(r).any():
            raise ValueError("NaN range")
        d = np.where(np.isneginf(r), 0.0, r)
        hit = np.isfinite(d)
        d = np.where(hit, d, 0.0)
        px, py = self._x + d * self._cos, self._y + d * self._sin        # (n,) body frame
        inside = hit & (np.abs(py) < self._band) & (px >= 0.0)
        half_chord = np.sqrt(np.maximum(self._band ** 2 - py ** 2, 0.0))
        return np.where(inside, np.maximum(px - half_chord, 0.0), np.inf)

    def __call__(self, ranges: np.ndarray) -> float:
        gap = float(self.gaps(ranges).min())
        s = self.sweep
        return min(max((s.far - gap) / (s.far - s.near), 0.0), 1.0) if np.isfinite(gap) else 0.0
