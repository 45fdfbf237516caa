"""The safety reflex: forward speed taken away as an obstacle comes into the robot's way,
with the turn direction held (no ROS here).

Beyond the report, and off unless asked for (arbiter parameter `reflex`).  The fused
command (fusion.py) scaled to unit wheels (l, r) is split into its forward part
f = (l + r) / 2 and its turn d = (l - r) / 2.  With the avoidance layer's caution C
(epuck_control/sweep.py: 0 with nothing within 3 cm of the robot's straight-ahead sweep, 1 at
1 cm), held back by the seek layer's inhibition I like the avoidance suggestion itself
(the target is no obstacle) but only where the camera sees (C_out, the caution of what is
outside the camera's view, is not the target for all the seek layer knows: a wall end
beside it), C' = max((1 - I) C, C_out):

    f' = (1 - C') f          (only when f > 0: the reflex never drives the robot backwards)
    d' = s * max(|d|, turn * C')
    l' = f' + d',  r' = f' - d'

so at C' = 1 the robot turns on the spot, which sweeps nothing new and cannot hit anything.
s is the turn direction, latched when C' first rises above 0 (from d, or turning right when
d is 0) and held while C' > 0 and for `hold` s of stamps after: without it the binary
avoidance inputs flip the turn from frame to frame in a pocket and the robot, no longer
pushed forward, would rock there for good; with it the robot turns one way until the way
is clear, and a pocket's next wall is turned from the same way, so it circles out.
While the direction is held and the way is clear, a command that turns on the spot
(|f| < spot |d|) turns the held way too: in a corner the avoidance layer may say "turn
right" in the very frames in which the caution is 0, and the reflex "turn left" in the
next, and a robot that obeys both rocks in the corner for the rest of the run.  A command
that drives on (|f| >= spot |d|) is left as it is.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ReflexConfig:
    enabled: bool = False
    hold: float = 2.0           # s of stamps the turn direction is held after the way is clear
    turn: float = 0.5           # share of full wheel speed the turn has at least, at C' = 1
    spot: float = 0.2           # |f| below spot |d|: a turn on the spot, held the latched way too


class Reflex:
    def __init__(self, config: ReflexConfig = ReflexConfig()) -> None:
        self.config = config
        self.restart()

    def restart(self) -> None:
        self.direction: float | None = None   # +1: left wheel faster (turning right), -1: left
        self._clear_since: int | None = None  # stamp since which C' has been 0 with a held direction

    def __call__(self, t: int, wheels: tuple[float, float], caution: float) -> tuple[float, float]:
        """(l, r) unit wheels of the frame at `t` ns -> (l', r'), within -1..1."""
        if not self.config.enabled:
            return wheels
        c = min(max(float(caution), 0.0), 1.0)
        l, r = wheels
        f, d = (l + r) / 2, (l - r) / 2
        if c == 0.0:
            if self.direction is not None:
                if self._clear_since is None:
                    self._clear_since = t
                if t - self._clear_since > self.config.hold * 1e9:
                    self.restart()
                elif abs(f) < self.config.spot * abs(d):
                    d = self.direction * abs(d)         # a turn on the spot, the held way
                    return f + d, f - d
            return wheels
        self._clear_since = None
        if self.direction is None:
            self.direction = -1.0 if d < 0 else 1.0
        if f > 0:
            f *= 1.0 - c
        d = self.direction * max(abs(d), self.config.turn * c)
        m = max(abs(f + d), abs(f - d), 1.0)          # above 1 only when backing up
        return (f + d) / m, (f - d) / m
