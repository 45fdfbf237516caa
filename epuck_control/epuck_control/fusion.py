"""The report's fusion rule (no ROS here).

Per wheel:  wheel = A + 0.1 * S + 0.01, then both scaled so that the larger in magnitude
is 1.0, then times the e-puck's max wheel speed.  A is the avoidance layer's suggestion,
S the seek layer's.  With both layers quiet both wheels are equal: full speed ahead.

Which output drives which wheel.  The report writes R = A1 + ..., L = A2 + ..., but its
own training cases contradict that: a wall on the left (`1 0 0 0 0 0`) is trained to
`1 .7`, and a green block on the right (`0 0 0 0 1`) to `1 .3`.  Turning away from a wall
on the left, or toward a block on the right, is a right turn, which needs the left wheel
faster; so output 1 must drive the LEFT wheel, and that is the mapping used here:

    L = A1 + 0.1 S1 + 0.01,    R = A2 + 0.1 S2 + 0.01

(the tests drive every row of both cases through this rule and check the turn).

When is a layer quiet?  The report counts on a quiet layer contributing nothing, so that
with both quiet the 0.01 drives straight ahead.  A trained network answers "nothing here"
with small residuals instead of exact zeros (the shipped avoidance net gives 0.002 and
-0.0005), and next to 0.01 those residuals, scaled up to full speed, would make the robot
circle in open space.  So each network output smaller in magnitude than `quiet` (default
0.05, well below the smallest trained non-zero output, 0.3) counts as 0.  `quiet = 0` gives
the report's rule to the letter.

Target-aware fusion.  The avoidance layer sees the target block as an obstacle like any
other and turns the robot away from it a few millimetres short of the reach distance.  So
the seek layer, which knows the target, inhibits it: its suggestion carries I in 0..1, the
share of the view ahead that the target fills (it fills it only from about 9 cm away, see
epuck_control.color.fill_ahead), and

    L = (1 - I) A1 + 0.1 S1 + 0.01,    R = (1 - I) A2 + 0.1 S2 + 0.01

With nothing near and ahead I = 0: the report's rule.  The side sensors of a robot heading
straight for the target see nothing of it, so little is lost of their warnings.

Three layers.  Layer 3, wander (wander_node), suggests W: turning on the spot now and then
while the target is out of view, 0 otherwise (so a spotted target leaves layer 2 in
control).  It comes in with weight 1, as strong as avoidance, since a turn on the spot must
win over the bias:

    L = (1 - I) A1 + 0.1 S1 + 1.0 Q W1 + 0.01,    R = (1 - I) A2 + 0.1 S2 + 1.0 Q W2 + 0.01

where Q is 1 while the avoidance layer is quiet and 0 while it acts: looking around waits
until nothing is near (a lower layer gives way to the one that keeps the robot safe).
Without the wander layer (W = 0) this is the two-layer rule above.
"""
from __future__ import annotations

from dataclasses import dataclass

from epuck_common import epuck

MAX_SUGGESTION = 1e6
MAX_SEEK_WEIGHT = 10.0          # the largest seek_weight the arbiter takes


def inhibition(seek: tuple) -> float:
    """I of a seek suggestion (S1, S2) or (S1, S2, I), clipped to 0..1 (0 without it)."""
    return min(max(float(seek[2]), 0.0), 1.0) if len(seek) > 2 else 0.0


@dataclass(frozen=True)
class Fusion:
    seek_weight: float = 0.1
    bias: float = 0.01
    max_wheel_speed: float = epuck.MAX_WHEEL_SPEED
    quiet: float = 0.05
    wander_weight: float = 1.0

    def _q(self, x: float) -> float:
        # Suggestions are about -1..1; clipping far outside that keeps the sum finite
        # whatever a layer sends, so the command is always finite and within the limits.
        return 0.0 if abs(x) < self.quiet else min(max(x, -MAX_SUGGESTION), MAX_SUGGESTION)

    def unit_wheels(self, avoid: tuple[float, float], seek: tuple,
                    wander: tuple[float, float] = (0.0, 0.0)) -> tuple[float, float]:
        """(left, right) scaled so that the larger magnitude is 1 (0, 0 if both are 0).
        `seek` is (S1, S2) or (S1, S2, I), I the avoidance inhibition; `wander` is (W1, W2)."""
        q = self._q
        keep = 1.0 - inhibition(seek)
        a1, a2 = keep * q(avoid[0]), keep * q(avoid[1])
        w = self.wander_weight if a1 == 0.0 and a2 == 0.0 else 0.0       # wander gives way to avoidance
        left = a1 + self.seek_weight * q(seek[0]) + w * q(wander[0]) + self.bias
        right = a2 + self.seek_weight * q(seek[1]) + w * q(wander[1]) + self.bias
        m = max(abs(left), abs(right))
        return (0.0, 0.0) if m == 0 else (left / m, right / m)

    def wheel_speeds(self, avoid, seek, wander=(0.0, 0.0)) -> tuple[float, float]:
        """(left, right) wheel speeds in rad/s."""
        left, right = self.unit_wheels(avoid, seek, wander)
        return left * self.max_wheel_speed, right * self.max_wheel_speed

    def twist(self, avoid, seek, wander=(0.0, 0.0)) -> tuple[float, float]:
        """(v m/s, omega rad/s) with the reference's diff-drive formulas."""
        return epuck.twist_from_wheels(*self.wheel_speeds(avoid, seek, wander))
