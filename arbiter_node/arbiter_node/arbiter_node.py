"""arbiter_node: the layers' suggestions in, one velocity command per sensor frame out.

A thin adapter over `Arbiter` (pairing, staleness, resynchronisation, watchdog: see
arbiter.py) and `Fusion` (the report's rule: see fusion.py).

Each frame is answered once, with one exception that only a node can see: a command that
went out before some subscriber of `cmd_vel` had matched (the simulator, a recorder that
joined while the system started up) reached fewer readers than there are now.  When that
frame comes again (the simulator resends a frame it has no answer for), its command is
sent again; otherwise the first command of a run could be lost for good, and a lockstep
simulator would wait for it until its timeout.

The watchdog on sim time is checked at the clock's ticks (a callback on each forward jump
of the node's clock, at most every `watchdog_period` s of it), not by a sim-time timer:
sim time only moves at the ticks, so a timer fires at them too, and on the events executor
a timer on the ROS clock costs some 10 % of a frame in one process even when it is not due
(measured: 50.6 against 45.6x real time in one process, medians of five 200 s runs).  On
wall time (use_sim_time false) it is an ordinary timer.
"""
from __future__ import annotations

from geometry_msgs.msg import Twist, TwistStamped
from rclpy.clock import JumpThreshold
from rclpy.duration import Duration
from rclpy.node import Node
from sensor_msgs.msg import JointState

from epuck_common import epuck, qos, suggestion, topics
from epuck_common.cdr import raw_subscription
from epuck_common.conversions import stamp_ns
from epuck_common.node_main import run_node
from epuck_common.params import Params
from epuck_common.wire import WireMessage
from epuck_control import learned
from epuck_control.arbiter import Arbiter, ArbiterConfig, replaced
from epuck_control.fusion import MAX_SEEK_WEIGHT, Fusion
from epuck_control.reflex import ReflexConfig
from epuck_control.settings import REFLEX, SEEK_WEIGHT

# The node's defaults are the full controller (the launcher's); the report's rule is
# config/report_rule.yaml of epuck_bringup away (reflex false, seek_weight 0.1, no wander layer).
DEFAULTS = ArbiterConfig(fusion=Fusion(seek_weight=SEEK_WEIGHT), reflex=ReflexConfig(enabled=REFLEX))

# The parameters a running arbiter takes (`ros2 param set`), from the next frame: each the
# field of ArbiterConfig it sets.  The others (wander_layer, watchdog_period,
# cmd_vel_stamped) shape the node's topics and timers, and are read-only.
LIVE = {"seek_weight": ("fusion", "seek_weight"), "bias": ("fusion", "bias"),
        "max_wheel_speed": ("fusion", "max_wheel_speed"), "quiet": ("fusion", "quiet"),
        "wander_weight": ("fusion", "wander_weight"), "avoid_timeout": ("avoid_timeout",),
        "seek_timeout": ("seek_timeout",), "wander_timeout": ("wander_timeout",),
        "inhibit_limit": ("inhibit_limit",), "reflex": ("reflex", "enabled"), "reflex_hold": ("reflex", "hold"),
        "reflex_turn": ("reflex", "turn"), "reflex_spot": ("reflex", "spot")}


class ArbiterNode(Node):
    # Long on purpose: one declaration per parameter (name, default, description, bounds),
    # the list `ros2 param describe` shows, then the topics.
    def __init__(self, **kwargs) -> None:
        super().__init__("arbiter_node", **kwargs)
        f = DEFAULTS.fusion
        p = Params(self)
        fusion = Fusion(
            seek_weight=p.declare("seek_weight", f.seek_weight, "weight of the seek layer (the report's 0.1)",
                                  low=0.0, high=MAX_SEEK_WEIGHT),
            bias=p.declare("bias", f.bias, "added to both wheels: drive straight when both layers are quiet",
                           low=-1.0, high=1.0),
            max_wheel_speed=p.declare("max_wheel_speed", f.max_wheel_speed,
                                      "rad/s of the faster wheel (the e-puck's 6.28, its limit)",
                                      above=0.0, high=epuck.MAX_WHEEL_SPEED),
            quiet=p.declare("quiet", f.quiet, "network outputs smaller than this count as 0 "
                                              "(a quiet layer); 0: the report's rule to the letter", low=0.0, high=1.0),
            wander_weight=p.declare("wander_weight", f.wander_weight, "weight of the wander layer (layer 3)",
                                    low=0.0, high=10.0))
        config = ArbiterConfig(
            fusion=fusion,
            avoid_timeout=p.declare("avoid_timeout", DEFAULTS.avoid_timeout,
                                    "sim s without an avoidance suggestion before the robot is stopped",
                                    above=0.0, high=60.0),
            seek_timeout=p.declare("seek_timeout", DEFAULTS.seek_timeout,
                                   "sim s without a seek suggestion before driving on avoidance alone",
                                   above=0.0, high=60.0),
            wander=p.declare("wander_layer", DEFAULTS.wander, "wait for the wander layer's suggestion (layer 3); "
                             "false: the report's two layers"),
            wander_timeout=p.declare("wander_timeout", DEFAULTS.wander_timeout,
                                     "sim s without a wander suggestion before driving on without it",
                                     above=0.0, high=60.0),
            inhibit_limit=p.declare("inhibit_limit", DEFAULTS.inhibit_limit,
                                    "sim s the seek layer may hold avoidance back in one go (a look-alike "
                                    "block is not the target)", above=0.0, high=60.0),
            reflex=ReflexConfig(
                enabled=p.declare("reflex", DEFAULTS.reflex.enabled,
                                  "safety reflex: take forward speed away as the avoidance layer's caution "
                                  "rises, turning one held way (not in the report)"),
                hold=p.declare("reflex_hold", DEFAULTS.reflex.hold,
                               "sim s the reflex holds its turn direction after the way is clear",
                               low=0.0, high=60.0),
                turn=p.declare("reflex_turn", DEFAULTS.reflex.turn,
                               "least turn of the reflex at full caution, a share of full wheel speed",
                               low=0.0, high=1.0),
                spot=p.declare("reflex_spot", DEFAULTS.reflex.spot,
                               "while the direction is held, a command whose forward part is below this "
                               "share of its turn (a turn on the spot) turns the held way", low=0.0, high=10.0)))
        kind = p.declare("fusion", "report", "how the suggestions become the wheels: report (the report's rule "
                         "and the parameters above) or learned (the learned controller's fusion network, "
                         "fusion_network; no reflex, no wander layer)", check=learned.layer_problem)
        fusion_path = p.declare("fusion_network", learned.learned_path("fusion"),
                                "the learned fusion network (6 inputs: both suggestions and its last output; "
                                "2 outputs), with fusion learned")
        watchdog = p.declare("watchdog_period", 0.05, "s between watchdog checks (on sim time: at the /clock "
                             "ticks, at most this often)", above=0.0, high=10.0)
        self.stamped = p.declare("cmd_vel_stamped", False,
                                 "publish geometry_msgs/TwistStamped (the Webots e-puck driver on Jazzy)")
        for name in LIVE:
            p.make_live(name, self._retune(name))
        p.done()
        net = None
        if kind == "learned":
            config = replaced(replaced(config, ("wander",), False), ("reflex", "enabled"), False)
            net = learned.LearnedFusion(learned.load("fusion", fusion_path))
            self.get_logger().info(f"learned fusion: network {fusion_path} (no reflex, no wander layer)")
        self.arbiter = Arbiter(config, log=self._log, learned=net)
        # the last frame's command: (stamp ns, serialized message, how many subscribers had matched)
        self._answer: tuple[int, object, int] | None = None
        self.pub = self.create_publisher(TwistStamped if self.stamped else Twist, topics.CMD_VEL, qos.RELIABLE,
                                         event_callbacks=qos.no_event_handlers_pub())
        # the command kept serialized (epuck_common/wire.py): each frame packs its numbers in place
        twist = "twist." if self.stamped else ""
        self._cmd = WireMessage(TwistStamped() if self.stamped else Twist(),
                                {"v": (twist + "linear.x", "d"), "omega": (twist + "angular.z", "d"),
                                 **({"stamp": ("header.stamp", "iI")} if self.stamped else {})})
        self._cmd_v, self._cmd_omega = self._cmd.slot("v"), self._cmd.slot("omega")
        self._cmd_stamp = self._cmd.slot("stamp") if self.stamped else None
        raw_subscription(self, JointState, topics.AVOID_SUGGESTION, self._on_avoid, qos.RELIABLE)
        raw_subscription(self, JointState, topics.SEEK_SUGGESTION, self._on_seek, qos.RELIABLE)
        if config.wander:
            raw_subscription(self, JointState, topics.WANDER_SUGGESTION, self._on_wander, qos.RELIABLE)
        self._watch(watchdog)
        if net is not None:
            return
        self.get_logger().info(f"wheel = (1 - I) A + {fusion.seek_weight:g} S"
                               f"{f' + {fusion.wander_weight:g} W' if config.wander else ''} + {fusion.bias:g} "
                               f"(output 1 -> left wheel), stop after {config.avoid_timeout:g} s without "
                               f"avoidance; cmd_vel as {'TwistStamped' if self.stamped else 'Twist'}"
                               f"{'; safety reflex on' if config.reflex.enabled else ''}")

    def _retune(self, name: str):
        """The `live` of parameter `name`: its field of the arbiter's config, from the next frame."""
        def apply(value) -> None:
            self.arbiter.reconfigure(replaced(self.arbiter.config, LIVE[name], value))
            self.get_logger().info(f"{name} = {value} from the next frame")
        return apply

    def _log(self, level: str, text: str) -> None:
        # one call site per severity: rclpy refuses to change a call site's severity
        if level == "warn":
            self.get_logger().warn(text)
        else:
            self.get_logger().info(text)

    def _read(self, msg, topic: str):
        try:
            return suggestion.read(msg)
        except ValueError as err:
            self.get_logger().warn(f"ignoring a suggestion on {topic}: {err}", throttle_duration_sec=2.0)
            return None

    def _on_avoid(self, msg) -> None:
        values = self._read(msg, topics.AVOID_SUGGESTION)
        if values is not None:
            values = (*values, suggestion.read_share(msg, suggestion.CAUTION),
                      suggestion.read_share(msg, suggestion.CAUTION_OUT_OF_VIEW))
            t = stamp_ns(msg.header.stamp)
            command = self.arbiter.avoid(t, values, self.get_clock().now().nanoseconds)
            if command is None and self._answer is not None and self._answer[0] == t:
                self._send_again()
            self._send(t, command)

    def _on_seek(self, msg) -> None:
        values = self._read(msg, topics.SEEK_SUGGESTION)
        if values is not None:
            values = (*values, suggestion.read_inhibition(msg))
            t = stamp_ns(msg.header.stamp)
            self._send(t, self.arbiter.seek(t, values))

    def _on_wander(self, msg) -> None:
        values = self._read(msg, topics.WANDER_SUGGESTION)
        if values is not None:
            t = stamp_ns(msg.header.stamp)
            self._send(t, self.arbiter.wander(t, values))

    def _watch(self, period: float) -> None:
        """The watchdog checked every `period` s of the node's clock (use_sim_time read once)."""
        if not self.get_parameter("use_sim_time").value:
            self.create_timer(period, self._watchdog)
            return
        self._watch_period_ns, self._checked_ns = round(period * 1e9), None
        # every forward jump of sim time (each /clock tick); the handle keeps the callback alive
        self._tick_handle = self.get_clock().create_jump_callback(
            JumpThreshold(min_forward=Duration(nanoseconds=1), min_backward=None, on_clock_change=False),
            post_callback=self._on_tick)

    def _on_tick(self, jump) -> None:
        now = self.get_clock().now().nanoseconds
        last = self._checked_ns
        if last is None or now - last >= self._watch_period_ns or now < last:     # (now < last: a new run)
            self._checked_ns = now
            self._watchdog(now)

    def _watchdog(self, now: int | None = None) -> None:
        now = self.get_clock().now().nanoseconds if now is None else now
        if self.arbiter.watchdog(now):
            self._send(now, (0.0, 0.0), frame=False)

    def _send_again(self) -> None:
        """The last frame came again: resend its command if a reader has matched since."""
        t, msg, readers = self._answer
        now = self.pub.get_subscription_count()
        if now > readers:
            self.get_logger().info(f"cmd_vel has {now} reader(s), {readers} when the command for the frame at "
                                   f"t = {t * 1e-9:.3f} s went out: sending it again")
            self.pub.publish(msg)
        self._answer = (t, msg, max(now, readers))

    def _send(self, t: int, command: tuple[float, float] | None, frame: bool = True) -> None:
        if command is None:
            return
        if self.stamped:
            self._cmd_stamp(*divmod(t, 1_000_000_000))
        self._cmd_v(float(command[0]))
        self._cmd_omega(float(command[1]))
        msg = self._cmd.bytes()
        self.pub.publish(msg)
        if frame:
            self._answer = (t, msg, self.pub.get_subscription_count())


def main(args=None) -> int:
    return run_node(ArbiterNode, args)
