"""How close the robot is to driving into something: the caution C in 0..1 (no ROS here).

The report's avoidance inputs are binary: a block 6 cm away and one touching the body read
the same 1, and the fused command always drives the faster wheel at full speed.  So the
robot squeezes between blocks and scrapes corners it has already seen.  The caution says
how near the nearest obstacle is *in the way*, so that the arbiter can take forward speed
away (epuck_control/reflex.py) while the trained networks still choose the direction.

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

Memory.  Six single rays leave gaps of 30-45 degrees between them, and a block's corner in
the gap between ps6 (46 deg) and ps5 (90 deg) is invisible just when a robot that has
turned away from the block drives off past it.  The rays saw that corner while the robot
turned.  With `memory` > 0 s the points of the last `memory` s of frames are kept in the
wheel-odometry frame (where the robot moved by its own reckoning; no map, nothing but
what the robot measured) and moved back into the body frame with the frame's odometry
pose; C is then taken over them all.  A point is dropped once it is older than `memory`.
1 s of memory is 16 frames, 13 cm of driving at full speed.

Out of view.  The seek layer holds the caution back when the target fills the view ahead
(the target is no obstacle: epuck_control/fusion.py).  It can only know that of what the
camera sees; a wall end beside the target, seen by ps1 at 45 degrees, is outside the
camera's 48 degrees and is an obstacle whatever the camera sees.  So the layer also gives
C_out, the same caution over the points outside the directions the camera looks in (their
bearing from the robot's centre beyond half the camera's field of view: ps1, ps2, ps5 and
ps6 always, ps0 and ps7 never), which the target does not hold back: the reflex takes
max((1 - I) C, C_out).  C_out <= C, and with I = 0 nothing changes.  (The bearing from the
camera itself, 3 cm ahead of the centre, would put the points of ps0 and ps7 on a target
face 3 cm ahead outside the view, though the target fills it.)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from epuck_common import epuck

# s of memory the launcher and the evaluation give the caution when they switch the reflex on
REFLEX_MEMORY = 1.0


@dataclass(frozen=True)
class Sweep:
    far: float = 0.03           # m of gap at which the caution starts
    near: float = 0.01          # m of gap at which it is 1 (no forward speed left)
    margin: float = 0.005       # m added to the body radius: the band a forward drive sweeps
    memory: float = 0.0         # s of frames whose ray points are remembered (0: this frame's only)

    def problem(self) -> str | None:
        """Why these values cannot work, or None."""
        if not (0.0 <= self.near < self.far):
            return f"near ({self.near:g}) must be at least 0 and below far ({self.far:g})"
        if self.margin < 0.0:
            return f"margin ({self.margin:g}) must be at least 0"
        if self.memory < 0.0:
            return f"memory ({self.memory:g}) must be at least 0"
        return None


def sensor_geometry(names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x, y, heading) arrays, each (len(names),), of the named IR sensors in the body frame."""
    by_name = {s.name: s for s in epuck.IR_SENSORS}
    sensors = [by_name[n] for n in names]
    return (np.array([s.x for s in sensors]), np.array([s.y for s in sensors]),
            np.array([s.heading for s in sensors]))


class Caution:
    """C from the ranges of the sensors `names` (in that order); with `sweep.memory`, also
    from the points of earlier frames (each call then needs the frame's stamp and odometry
    pose, and the caller calls in stamp order: a stamp that goes back starts afresh)."""

    def __init__(self, names: tuple[str, ...], sweep: Sweep = Sweep()) -> None:
        problem = sweep.problem()
        if problem:
            raise ValueError(problem)
        self.sweep = sweep
        x, y, heading = sensor_geometry(names)
        self._x, self._y = x, y
        self._cos, self._sin = np.cos(heading), np.sin(heading)
        self._band = epuck.BODY_RADIUS + sweep.margin
        self._tan_half_fov = np.tan(epuck.CAMERA_FOV / 2)
        self.restart()

    def restart(self) -> None:
        # (stamp ns, (k, 2) points in the odometry frame) per remembered frame, oldest first
        self._memory: list[tuple[int, np.ndarray]] = []

    def points(self, ranges: np.ndarray) -> np.ndarray:
        """(k, 2) body-frame points (x ahead, y left) of the rays that hit something, in ray
        order.  +inf ranges hit nothing; -inf (too close to measure, REP 117) is a point at
        the sensor."""
        r = np.asarray(ranges, dtype=float)
        if np.isnan(r).any():
            raise ValueError("NaN range")
        d = np.where(r == -np.inf, 0.0, r)
        return np.stack([self._x + d * self._cos, self._y + d * self._sin], axis=1)[r != np.inf]

    def gaps_of(self, p: np.ndarray) -> np.ndarray:
        """(k,) m the robot can drive straight ahead before the body-frame points (k, 2)
        come within the band of its centre (+inf: not in the band, never reached)."""
        px, py = p[:, 0], p[:, 1]
        inside = (np.abs(py) < self._band) & (px >= 0.0)
        half_chord = np.sqrt(np.maximum(self._band ** 2 - py ** 2, 0.0))
        return np.where(inside, np.maximum(px - half_chord, 0.0), np.inf)

    def gaps(self, ranges: np.ndarray) -> np.ndarray:
        """(n,) the way ahead of each ray's point, +inf where it hit nothing in the band."""
        r = np.asarray(ranges, dtype=float)
        out = np.full(r.shape, np.inf)
        out[~np.isposinf(r)] = self.gaps_of(self.points(r))
        return out

    def remembered(self, t: int, ranges: np.ndarray, pose: tuple[float, float, float]) -> np.ndarray:
        """(k, 2) body-frame points of this frame and of the remembered ones, in this frame's
        body frame; this frame's points are remembered for the next calls."""
        if self._memory and t < self._memory[-1][0]:
            self.restart()                                    # time went back: a new run
        x, y, yaw = pose
        c, s = np.cos(yaw), np.sin(yaw)
        body = self.points(ranges)
        # body -> odometry frame: rotate by yaw, then move to (x, y)
        world = np.stack([x + c * body[:, 0] - s * body[:, 1], y + s * body[:, 0] + c * body[:, 1]], axis=1)
        keep_ns = self.sweep.memory * 1e9
        self._memory = [(u, q) for u, q in self._memory if t - u < keep_ns] + [(t, world)]
        older = np.concatenate([q for _, q in self._memory[:-1]]) if len(self._memory) > 1 else np.empty((0, 2))
        dx, dy = older[:, 0] - x, older[:, 1] - y
        back = np.stack([c * dx + s * dy, -s * dx + c * dy], axis=1)    # odometry -> body frame
        return np.concatenate([body, back])

    def in_view(self, p: np.ndarray) -> np.ndarray:
        """(k,) True where a body-frame point (k, 2) lies in the directions the camera looks
        in: its bearing from the robot's centre within half the camera's field of view."""
        return (p[:, 0] > 0.0) & (np.abs(p[:, 1]) <= p[:, 0] * self._tan_half_fov)

    def _of_gap(self, gap: float) -> float:
        s = self.sweep
        return min(max((s.far - gap) / (s.far - s.near), 0.0), 1.0) if np.isfinite(gap) else 0.0

    def both(self, ranges: np.ndarray, t: int | None = None,
             pose: tuple[float, float, float] | None = None) -> tuple[float, float]:
        """(C, C_out) of this frame: from its rays alone, or, with memory and the frame's
        stamp `t` and odometry `pose` (x, y, yaw), from the remembered points too; C_out
        over the points outside the camera's view only.  With memory, call once a frame."""
        if self.sweep.memory > 0.0 and t is not None and pose is not None:
            p = self.remembered(t, ranges, pose)
        else:
            p = self.points(ranges)
        if not len(p):
            return 0.0, 0.0
        gaps = self.gaps_of(p)
        out = gaps[~self.in_view(p)]
        return self._of_gap(float(gaps.min())), self._of_gap(float(out.min()) if len(out) else np.inf)

    def __call__(self, ranges: np.ndarray, t: int | None = None,
                 pose: tuple[float, float, float] | None = None) -> float:
        """C of this frame (see `both`)."""
        return self.both(ranges, t, pose)[0]
