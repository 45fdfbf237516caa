"""arbiter_node: the two layers' suggestions in, one velocity command per sensor frame out.

Pairing: suggestions of the same sensor frame carry the same stamp.  A frame's command goes
out as soon as both have arrived; when the seek layer is stale (no suggestion for
`seek_timeout` s of sim time, or none at all for that long since the first frame) it goes
out on the avoidance suggestion alone (S = 0).

Safety beyond the report: when the avoidance layer has said nothing for `avoid_timeout` s
of sim time the robot must not drive, so the arbiter commands a stop (again every
`watchdog_period`), warns once, and resumes as soon as the layer is back.
"""
from __future__ import annotations

from geometry_msgs.msg import Twist, TwistStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState

from epuck_common import epuck, qos, suggestion, topics
from epuck_common.conversions import stamp_ns
from epuck_common.node_main import run_node
from epuck_common.params import declare

from .fusion import Fusion

NO_SEEK = (0.0, 0.0)
PENDING_FRAMES = 8


class ArbiterNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("arbiter_node", **kwargs)
        self.fusion = Fusion(
            seek_weight=declare(self, "seek_weight", 0.1, "weight of the seek layer (the report's 0.1)"),
            bias=declare(self, "bias", 0.01, "added to both wheels: drive straight when both layers are quiet"),
            max_wheel_speed=declare(self, "max_wheel_speed", epuck.MAX_WHEEL_SPEED,
                                    "rad/s of the faster wheel (the e-puck's 6.28)"),
            quiet=declare(self, "quiet", 0.05, "network outputs smaller than this count as 0 "
                                               "(a quiet layer); 0: the report's rule to the letter"))
        self.avoid_timeout = declare(self, "avoid_timeout", 0.5,
                                     "sim s without an avoidance suggestion before the robot is stopped")
        self.seek_timeout = declare(self, "seek_timeout", 0.5,
                                    "sim s without a seek suggestion before driving on avoidance alone")
        watchdog = declare(self, "watchdog_period", 0.05, "sim s between watchdog checks")
        self.stamped = declare(self, "cmd_vel_stamped", False,
                               "publish geometry_msgs/TwistStamped (the Webots e-puck driver on Jazzy)")
        self.pub = self.create_publisher(TwistStamped if self.stamped else Twist, topics.CMD_VEL, qos.COMMAND,
                                         event_callbacks=qos.no_event_handlers_pub())
        self._avoid: dict[int, tuple] = {}             # stamp ns -> (stamp msg, (A1, A2))
        self._seek: dict[int, tuple[float, float]] = {}
        self._last_avoid_ns: int | None = None         # stamp of the newest avoidance suggestion
        self._last_seek_ns: int | None = None
        self._first_avoid_ns: int | None = None
        self._last_sent_ns: int | None = None
        self.stopped = False
        self.create_subscription(JointState, topics.AVOID_SUGGESTION, self._on_avoid, qos.COMMAND)
        self.create_subscription(JointState, topics.SEEK_SUGGESTION, self._on_seek, qos.COMMAND)
        self.create_timer(watchdog, self._watchdog)
        self.get_logger().info(f"wheel = A + {self.fusion.seek_weight:g} S + {self.fusion.bias:g} "
                               f"(output 1 -> left wheel), stop after {self.avoid_timeout:g} s without "
                               f"avoidance; cmd_vel as {'TwistStamped' if self.stamped else 'Twist'}")

    # ---- inputs ----------------------------------------------------------------------
    def _read(self, msg: JointState, topic: str):
        try:
            return suggestion.read(msg)
        except ValueError as err:
            self.get_logger().warn(f"ignoring a suggestion on {topic}: {err}", throttle_duration_sec=2.0)
            return None

    def _on_avoid(self, msg: JointState) -> None:
        values = self._read(msg, topics.AVOID_SUGGESTION)
        if values is None:
            return
        t = stamp_ns(msg.header.stamp)
        if self._first_avoid_ns is None:
            self._first_avoid_ns = t
        self._last_avoid_ns = t if self._last_avoid_ns is None else max(t, self._last_avoid_ns)
        if self.stopped:
            self.stopped = False
            self.get_logger().info("the avoidance layer is back: driving on")
        self._avoid[t] = (msg.header.stamp, values)
        self._try(t)

    def _on_seek(self, msg: JointState) -> None:
        values = self._read(msg, topics.SEEK_SUGGESTION)
        if values is None:
            return
        t = stamp_ns(msg.header.stamp)
        self._last_seek_ns = t if self._last_seek_ns is None else max(t, self._last_seek_ns)
        self._seek[t] = values
        self._try(t)

    # ---- fusion ----------------------------------------------------------------------
    def _seek_stale(self, t: int) -> bool:
        # A seek layer never heard from gets the same grace, counted from the first frame:
        # so the first frames of a run wait for it too, and a run is the same every time.
        last = self._last_seek_ns if self._last_seek_ns is not None else self._first_avoid_ns
        return t - last > self.seek_timeout * 1e9

    def _try(self, t: int) -> None:
        if t not in self._avoid or (self._last_sent_ns is not None and t <= self._last_sent_ns):
            self._trim()
            return
        if t in self._seek:
            seek = self._seek[t]
        elif self._seek_stale(t):
            seek = NO_SEEK
        else:
            self._trim()
            return                                     # the seek layer's answer is on its way
        stamp, avoid = self._avoid[t]
        self._send(stamp, *self.fusion.twist(avoid, seek))
        self._last_sent_ns = t
        for d in (self._avoid, self._seek):
            for old in [s for s in d if s <= t]:
                del d[old]

    def _trim(self) -> None:
        for d in (self._avoid, self._seek):
            while len(d) > PENDING_FRAMES:
                del d[min(d)]

    def _send(self, stamp, v: float, omega: float) -> None:
        if self.stamped:
            msg = TwistStamped()
            msg.header.stamp = stamp
            twist = msg.twist
        else:
            msg = twist = Twist()
        twist.linear.x, twist.angular.z = float(v), float(omega)
        self.pub.publish(msg)

    def _watchdog(self) -> None:
        now = self.get_clock().now().nanoseconds
        if self._last_avoid_ns is not None and now - self._last_avoid_ns <= self.avoid_timeout * 1e9:
            return
        if self._last_avoid_ns is None and now <= self.avoid_timeout * 1e9:
            return                                     # just started: give the layer its time
        if not self.stopped:
            self.stopped = True
            age = "no avoidance suggestion yet" if self._last_avoid_ns is None else \
                f"no avoidance suggestion for {(now - self._last_avoid_ns) * 1e-9:.2f} s"
            self.get_logger().warn(f"{age} (timeout {self.avoid_timeout:g} s): stopping the robot")
        self._send(self.get_clock().now().to_msg(), 0.0, 0.0)


def main(args=None) -> int:
    return run_node(ArbiterNode, args)
