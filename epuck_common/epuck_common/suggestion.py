"""A layer's wheel-speed suggestion as a standard message: sensor_msgs/JointState.

JointState carries what a suggestion needs and nothing invented: the sensor frame's stamp
in `header.stamp`, and the two values with their names, `name = [left_wheel_joint,
right_wheel_joint]`, `velocity = [left, right]`.  The values are the network's outputs as
trained (unitless, about -1..1, the report's A and S); the arbiter turns them into wheel
speeds.  `ros2 topic echo avoid/wheels` shows them by name.

The seek layer's suggestion carries a third named value, `avoidance_inhibition` (0..1):
how much the avoidance layer is to be held back because what is near and ahead is the
target itself (the arbiter's fusion rule).  A suggestion without it inhibits nothing.
The avoidance layer's carries `caution` (0..1): how near the nearest obstacle in the
robot's way is (epuck_control/sweep.py), for the arbiter's safety reflex, and
`caution_out_of_view` (0..1), the same over what lies outside the camera's view, which the
seek layer's inhibition does not hold back.  Without them, 0.
"""
from __future__ import annotations

import math

from sensor_msgs.msg import JointState

from epuck_common.wire import WireMessage

WHEEL_NAMES = ("left_wheel_joint", "right_wheel_joint")
INHIBITION = "avoidance_inhibition"
CAUTION = "caution"
CAUTION_OUT_OF_VIEW = "caution_out_of_view"


def make(stamp, left: float, right: float, inhibition: float | None = None,
         caution: float | None = None, out_of_view: float | None = None) -> JointState:
    msg = JointState()
    msg.header.stamp = stamp
    extra = [(n, x) for n, x in ((INHIBITION, inhibition), (CAUTION, caution), (CAUTION_OUT_OF_VIEW, out_of_view))
             if x is not None]
    msg.name = list(WHEEL_NAMES) + [n for n, _ in extra]
    msg.velocity = [float(left), float(right)] + [float(x) for _, x in extra]
    return msg


class Writer:
    """One layer's suggestions, kept serialized: the same names in every frame, so only the
    stamp and the values are packed in place (`wire.WireMessage`); `serialized(...)` is what
    `publish` takes, the message `make` builds, to the byte but for CDR padding."""

    def __init__(self, inhibition: bool = False, caution: bool = False, out_of_view: bool = False) -> None:
        shares = ((INHIBITION, inhibition), (CAUTION, caution), (CAUTION_OUT_OF_VIEW, out_of_view))
        self.names = list(WHEEL_NAMES) + [n for n, on in shares if on]
        msg = JointState(name=self.names, velocity=[0.0] * len(self.names))
        self._wire = WireMessage(msg, {"stamp": ("header.stamp", "iI"),
                                       "values": ("velocity.0", "d" * len(self.names))})
        self._stamp, self._values = self._wire.slot("stamp"), self._wire.slot("values")

    def serialized(self, stamp, *values: float) -> bytes:
        """The suggestion of the frame of `stamp` (a builtin_interfaces/Time): left, right,
        then the named shares this writer carries, in `names` order."""
        self._stamp(stamp.sec, stamp.nanosec)
        self._values(*map(float, values))
        return self._wire.bytes()


def read_share(msg: JointState, name: str) -> float:
    """A suggestion's named value in 0..1 (INHIBITION, CAUTION, ...), clipped; 0 when absent or
    not finite."""
    values = dict(zip(msg.name, msg.velocity))
    x = values.get(name, 0.0)
    return min(max(x, 0.0), 1.0) if math.isfinite(x) else 0.0


def read_inhibition(msg: JointState) -> float:
    """The seek suggestion's avoidance inhibition, clipped to 0..1 (0 when absent or not finite)."""
    return read_share(msg, INHIBITION)


def read(msg: JointState) -> tuple[float, float]:
    """(left, right) from a suggestion; ValueError when it is not a finite one."""
    try:
        values = dict(zip(msg.name, msg.velocity, strict=True))
        left, right = values[WHEEL_NAMES[0]], values[WHEEL_NAMES[1]]
    except (KeyError, ValueError):
        raise ValueError(f"expected names {list(WHEEL_NAMES)} with one velocity each, got "
                         f"names {list(msg.name)} and {len(msg.velocity)} velocities") from None
    if not (math.isfinite(left) and math.isfinite(right)):
        raise ValueError(f"non-finite suggestion ({left}, {right})")
    return left, right
