"""The simulator as a ROS 2 node: World in, standard e-puck topics out.

The node owns time: every control period it steps the world, publishes `/clock`, then the
sensor frame (eight Range, the camera Image and CameraInfo, odometry, ground truth), all
stamped with the world's time.  Its own timer runs on the steady clock, paced by the
real-time factor, so it never waits for the clock it publishes.  It is the clock, so it
does not follow `/clock`: `use_sim_time: true` (a launch file's global setting, say) is
turned back to false with a warning at start, and refused at run time.
"""
from __future__ import annotations

import math
import time
from typing import Callable

from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rcl_interfaces.msg import SetParametersResult
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import CameraInfo, Image, Range
from std_msgs.msg import Bool, Float64, UInt32
from std_srvs.srv import SetBool, Trigger

from epuck_common import epuck, frames, qos, topics
from epuck_common.cdr import raw_subscription
from epuck_common.conversions import stamp, stamp_ns, yaw_zw
from epuck_common.node_main import run_node
from epuck_common.params import Params
from epuck_common.wire import WireMessage, shared_slot
from epuck_sim_node import topdown
from epuck_sim_node.odometry import DEFAULT_NOISE as DEFAULT_ODOMETRY_NOISE, pose_covariance_6x6, twist_covariance_6x6
from epuck_sim_node.simulation import Simulation
from epuck_sim_node.stepper import Action, StepperConfig
from epuck_sim_node.world import MAX_SEED, SimSettings, World, engine_problem
from epuck_sim_node.world_config import load_world
from safeio.errors import InputError

SIM_TIME_REASON = "this node is the clock (it publishes /clock, paced by wall time)"
# Lockstep: wall seconds before an unanswered frame is sent again.
LOCKSTEP_RESEND = 0.2
# Free-running at real_time_factor 0: wall seconds between steps (at most 64x real time).
FREE_RUN_PERIOD = 0.001


class EpuckSimNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("epuck_sim", **kwargs)
        p = Params(self)
        self.world_file = p.declare("world", "", "world file (YAML); empty: the packaged default world; a new "
                                    "value takes effect at the next sim/reset (same robot names)",
                                    check=self._world_problem, live=self._set_world)
        self.seed = p.declare("seed", 0, "seed of all randomness (sensor noise, generated worlds); "
                              "a new value takes effect at the next sim/reset", low=0, high=MAX_SEED,
                              live=self._set_seed)
        self.rtf = p.declare("real_time_factor", 1.0, "sim time per wall time, 0.01..1000; 0: as fast as "
                             "possible", low=0.0, high=1000.0,
                             check=lambda x: None if x == 0 or x >= 0.01 else "must be 0 or at least 0.01")
        lockstep = p.declare("lockstep", False, "advance only after the command answering the last sensor "
                             "frame arrived (always on at real_time_factor 0 unless free_run)")
        free_run = p.declare("free_run", False, "at real_time_factor 0: step without waiting for commands, "
                             "at most one step per millisecond of wall time (controllers may fall behind)")
        # As fast as possible means as fast as the slowest node answers: lockstep.
        self.lockstep = lockstep or (self.rtf == 0 and not free_run)
        self.lockstep_timeout = p.declare("lockstep_timeout", 1.0, "lockstep: wall seconds to wait for that "
                                          "command before stepping anyway", above=0.0, high=3600.0)
        stamped = p.declare("cmd_vel_stamped", False,
                            "take geometry_msgs/TwistStamped on cmd_vel (the Webots e-puck driver on Jazzy)")
        self.cmd_timeout = p.declare("cmd_timeout", epuck.COMMAND_TIMEOUT,
                                     "sim seconds without a command before the wheels stop", above=0.0, high=3600.0)
        self.topdown_period = p.declare("topdown_period", 1.0,
                                        "sim seconds between top-down images on sim/topdown; 0: never",
                                        low=0.0, high=3600.0, live=lambda v: setattr(self, "topdown_period", v))
        start_paused = p.declare("start_paused", False, "wait at t = 0 until sim/pause is called with false "
                                 "(lets a launcher start the run once every node is up)")
        self.settings = self._declare_settings(p)
        self.control_period = self.settings.control_period
        p.done()
        self._not_on_sim_time()
        self.config = load_world(self.world_file or None)
        self._next_config = None          # a world set at run time, for the next reset
        self._checked = ("", None)        # (path, config) of the last world file that passed its check
        self.sim = Simulation(self.config, self.seed, self.settings, StepperConfig(
            lockstep=self.lockstep, lockstep_timeout=self.lockstep_timeout, resend_period=LOCKSTEP_RESEND,
            cmd_timeout=self.cmd_timeout))
        self._make_endpoints(stamped)
        self._last_topdown_ns = -10**18
        self.paused = start_paused
        # called after each frame went out (the in-process runner records the run with it,
        # without polling the executor between messages)
        self.frame_observer: Callable[[], None] | None = None
        self._publish_frame()
        self._start_stepping()
        self.get_logger().info(
            f"world {self.config.file} (seed {self.seed}), control period {self.control_period * 1e3:.0f} ms, "
            f"real-time factor {self.rtf or 'max'}{', lockstep' if self.lockstep else ''}"
            f"{', paused until sim/pause false' if start_paused else ''}; "
            f"cmd_vel as {'TwistStamped' if stamped else 'Twist'}")

    @staticmethod
    def _declare_settings(p: Params) -> SimSettings:
        """The world's own settings: the period, the sensors' noise, their engine."""
        control_period = p.declare("control_period", epuck.CONTROL_PERIOD,
                                   "sim time per step and sensor frame, s", above=0.0, high=1.0)
        noise = p.declare("sensor_noise", True, "IR, odometry (and camera, if the world sets it) noise on/off")
        # in m after 1 m, not as the variance per metre k: a dump of 1e-06 would load back as
        # a string (rclpy reads YAML's 1.0e-06 as one), 0.001 as the float it is
        odometry_noise = p.declare("odometry_noise", math.sqrt(DEFAULT_ODOMETRY_NOISE),
                                   "m: the spread (standard deviation) of a wheel's measured travel after 1 m "
                                   "of it (0: exact); odom's covariance follows from it", low=0.0, high=0.1)
        engine = p.declare("engine", SimSettings.engine, "the sensors' rays: compiled (numba) or reference (pymunk's "
                           "and numpy's); the same frames either way",
                           check=engine_problem)
        return SimSettings(control_period=control_period, ir_noise=noise, camera_noise=noise,
                           odometry_noise=odometry_noise ** 2 if noise else 0.0, engine=engine)

    def _not_on_sim_time(self) -> None:
        if self.get_parameter("use_sim_time").value:
            self.set_parameters([Parameter("use_sim_time", value=False)])
            self.get_logger().warn(f"use_sim_time: true ignored: {SIM_TIME_REASON}")
        self.add_on_set_parameters_callback(self._refuse_sim_time)

    @staticmethod
    def _refuse_sim_time(params) -> SetParametersResult:
        if any(q.name == "use_sim_time" and q.value for q in params):
            return SetParametersResult(successful=False, reason=f"use_sim_time: {SIM_TIME_REASON}")
        return SetParametersResult(successful=True)

    @property
    def world(self):
        return self.sim.world

    def _make_endpoints(self, stamped: bool) -> None:
        self.pub_clock = self.create_publisher(ClockMsg, topics.CLOCK, qos.CLOCK,
                                               event_callbacks=qos.no_event_handlers_pub())
        self._clock_wire = WireMessage(ClockMsg(), {"clock": ("clock", "iI")})
        self._set_clock = self._clock_wire.slot("clock")
        self.pub_topdown = self.create_publisher(Image, topics.SIM_TOPDOWN, qos.RELIABLE,
                                                 event_callbacks=qos.no_event_handlers_pub())
        self.stamped = stamped
        self.robots = [RobotIO(self, i, robot.name, stamped) for i, robot in enumerate(self.world.robots)]
        self.create_service(Trigger, topics.SIM_RESET, self._on_reset)
        self.create_service(SetBool, topics.SIM_PAUSE, self._on_pause)

    def _start_stepping(self) -> None:
        """Pace the steps on the steady clock: at real time x rtf; as fast as possible in
        lockstep, a step the moment each answer arrives (the timer only resends and times
        out); free-running at rtf 0, one step per FREE_RUN_PERIOD."""
        if self.rtf > 0:
            period = self.control_period / self.rtf
        elif self.lockstep:
            period = LOCKSTEP_RESEND / 4
        else:
            period = FREE_RUN_PERIOD
        self.timer = self.create_timer(period, self.tick, clock=Clock(clock_type=ClockType.STEADY_TIME))

    # ---- state -----------------------------------------------------------------------
    def _set_seed(self, seed: int) -> None:
        self.seed = seed

    def _world_problem(self, path: str) -> str | None:
        """Why the world file cannot replace the current world at the next reset, or None
        (then it is kept for that reset).  At start the file is read after the parameters."""
        if not hasattr(self, "sim"):
            return None
        try:
            config = load_world(path or None)
            # `random: {robots: N}` makes its robots when the world is built
            robots = World(config, seed=self.seed).robots if config.random else config.robots
            names = [r.name for r in robots]
        except InputError as err:
            return str(err)
        mine = [io.name for io in self.robots]
        if names != mine:
            def shown(ns):
                return ", ".join(n or "(unnamed)" for n in ns)
            return (f"{config.file} has the robots {shown(names)}, this simulator {shown(mine)}: their "
                    f"topics are made at start, restart the node")
        self._checked = (path, config)      # taken by _set_world unless the whole change is refused
        return None

    def _set_world(self, path: str) -> None:
        checked_path, config = self._checked
        self._next_config = config if checked_path == path else load_world(path or None)
        self.world_file = path
        self.get_logger().info(f"world {self._next_config.file} from the next sim/reset on")

    def reset(self) -> str:
        """Back to the start of the world (the one set last), with the noise of `seed`; the
        first frame goes out at once."""
        config, self._next_config = self._next_config, None
        if config is not None:
            self.config = config
        self.sim.reset(self.seed, config)
        self._last_topdown_ns = -10**18
        self._publish_frame()
        return f"reset to the start of {self.config.file} with seed {self.seed}"

    def pause(self, paused: bool) -> str:
        """Hold the simulation at the current frame (True) or go on (False)."""
        was_paused, self.paused = self.paused, paused
        if was_paused and not self.paused:
            # Whoever joined during the pause missed the current frame: send it again, and
            # give the lockstep answer its full time from now.
            self._resend()
            self.sim.stepper.resumed(time.monotonic())
        return "paused" if self.paused else "running"

    # ---- inputs ----------------------------------------------------------------------
    def _on_cmd(self, msg, robot: int = 0) -> None:
        twist = msg.twist if self.stamped else msg
        try:
            answered = self.sim.command(twist.linear.x, twist.angular.z,
                                        stamp_ns(msg.header.stamp) if self.stamped else None, robot)
        except ValueError as err:
            self.get_logger().warn(f"ignoring a command on {self.robots[robot].cmd_topic}: {err}",
                                   throttle_duration_sec=2.0)
            return
        if answered and self.rtf == 0:
            self.tick()             # as fast as possible: step the moment the answer is in

    def _on_reset(self, request, response):
        response.success, response.message = True, self.reset()
        self.get_logger().info(response.message)
        return response

    def _on_pause(self, request, response):
        response.success, response.message = True, self.pause(bool(request.data))
        self.get_logger().info(f"simulation {response.message} at t = {self.world.time:.3f} s")
        return response

    # ---- stepping --------------------------------------------------------------------
    def tick(self) -> None:
        if self.paused:
            # the current frame again now and then, so whoever joins sees where things stand
            if self.sim.stepper.resend_due(time.monotonic()):
                self._resend()
            return
        action = self.sim.stepper.next_action(time.monotonic())
        if action is Action.WAIT:
            return
        if action is Action.RESEND:
            self._resend()           # a controller that joined late missed it
            return
        if action is Action.STEP_LATE:
            self.get_logger().warn(f"lockstep: no command for the frame at t = {self.world.time:.3f} s "
                                   f"within {self.lockstep_timeout} s; stepping anyway",
                                   throttle_duration_sec=5.0)
        if self.sim.step():
            hint = "; at real_time_factor 0 leave free_run off to wait for them" if self.rtf == 0 else ""
            self.get_logger().warn(f"no command for {self.cmd_timeout:g} s of sim time: wheels stopped (the "
                                   f"controllers are falling behind, or gone){hint}", throttle_duration_sec=5.0)
        self._publish_frame()

    def _resend(self) -> None:
        """The last frame again, same stamp and data (no new noise is drawn)."""
        self.pub_clock.publish(self._clock_wire.bytes())
        for io in self.robots:
            io.publish()
        self.sim.stepper.resent(time.monotonic())

    def _publish_frame(self) -> None:
        now = divmod(self.world.time_ns, 1_000_000_000)        # (sec, nanosec)
        # The sensors are read (and the noise drawn) before anything goes out: once the
        # clock has ticked, the frame follows it at once.
        frames = self.sim.frames()
        self._set_clock(*now)
        self.pub_clock.publish(self._clock_wire.bytes())
        for io, frame in zip(self.robots, frames):
            io.write(frame, now)
            io.publish()
        if (self.topdown_period > 0 and self.world.time_ns - self._last_topdown_ns >= self.topdown_period * 1e9
                and self.pub_topdown.get_subscription_count() > 0):
            self._last_topdown_ns = self.world.time_ns
            self.pub_topdown.publish(self._topdown(stamp(self.world.time_ns)))
        self.sim.stepper.frame_sent(time.monotonic())
        if self.frame_observer is not None:
            self.frame_observer()

    # ---- messages --------------------------------------------------------------------
    def _topdown(self, now) -> Image:
        pic = topdown.render(self.world, px_per_m=200)
        img = Image()
        img.header.stamp, img.header.frame_id = now, frames.WORLD
        img.height, img.width = pic.shape[:2]
        img.encoding, img.step = "rgb8", 3 * pic.shape[1]
        img.data = pic.tobytes()
        return img


class RobotIO:
    """One robot's topics on the simulator node, and its frame's messages, built once and
    kept serialized (`WireMessage`): each frame only writes its numbers into them, and a
    resend sends the same bytes again.

    A robot with a name has its topics under it (`epuck1/ps0`, `epuck1/cmd_vel`, ...) and
    its frame ids prefixed (`epuck1/base_link`); the one robot of a world without
    `robots:` has neither.
    """

    def __init__(self, node: EpuckSimNode, index: int, name: str, stamped: bool) -> None:
        self.node, self.index, self.name = node, index, name
        prefix = f"{name}/" if name else ""
        self.cmd_topic = prefix + topics.CMD_VEL
        raw_subscription(node, TwistStamped if stamped else Twist, self.cmd_topic,
                         lambda msg: node._on_cmd(msg, index), qos.RELIABLE)
        self.messages: list[tuple[object, WireMessage]] = []

        def wire(msg, topic: str, frame_id: str | None, **fields) -> WireMessage:
            """msg's publisher on topic, its frame id set, the message kept serialized."""
            if frame_id is not None:
                msg.header.frame_id = frame_id if frame_id == frames.WORLD else prefix + frame_id
                fields["stamp"] = ("header.stamp", "iI")
            tpl = WireMessage(msg, fields)
            pub = node.create_publisher(type(msg), prefix + topic, qos.RELIABLE,
                                        event_callbacks=qos.no_event_handlers_pub())
            self.messages.append((pub, tpl))
            return tpl

        # Published in the order of these calls: first what the layers wait for (the image:
        # seek and wander; the odometry and the six front ranges: avoid), so that each layer
        # can start on its frame while the rest goes out.
        n_bytes = 3 * epuck.CAMERA_WIDTH * epuck.CAMERA_HEIGHT
        image = wire(Image(height=epuck.CAMERA_HEIGHT, width=epuck.CAMERA_WIDTH, encoding="rgb8", is_bigendian=0,
                           step=3 * epuck.CAMERA_WIDTH, data=bytes(n_bytes)),
                     topics.CAMERA_IMAGE, frames.CAMERA, data=("data", f"{n_bytes}s"))
        odom_fields = dict(xy=("pose.pose.position.x", "dd"), zw=("pose.pose.orientation.z", "dd"),
                           vx=("twist.twist.linear.x", "d"), wz=("twist.twist.angular.z", "d"))
        odom = wire(Odometry(child_frame_id=prefix + frames.BASE_LINK), topics.ODOM, frames.ODOM, **odom_fields,
                    pose_cov=("pose.covariance.0", "d" * 36), twist_cov=("twist.covariance.0", "d" * 36))
        front_first = epuck.FRONT_SIX + tuple(n for n in epuck.IR_NAMES if n not in epuck.FRONT_SIX)
        ranges = {n: wire(Range(radiation_type=Range.INFRARED, field_of_view=epuck.IR_APERTURE,
                                min_range=float(epuck.IR_TABLE_DISTANCE[0]), max_range=epuck.IR_MAX_RANGE),
                          topics.IR[n], frames.ir(n), range=("range", "f")) for n in front_first}
        self.ranges = [ranges[n] for n in epuck.IR_NAMES]               # ps0..ps7, as the frame holds them
        info = wire(camera_info(node.world.camera), topics.CAMERA_INFO, frames.CAMERA)
        truth = wire(Odometry(child_frame_id=prefix + frames.BASE_LINK), topics.SIM_GROUND_TRUTH, frames.WORLD,
                     **{**odom_fields, "vx": ("twist.twist.linear.x", "dd")})
        collisions = wire(UInt32(), topics.SIM_COLLISIONS, None, data=("data", "I"))
        distance = wire(Float64(), topics.SIM_TARGET_DISTANCE, None, data=("data", "d"))
        reached = wire(Bool(), topics.SIM_TARGET_REACHED, None, data=("data", "?"))
        self._stamp = shared_slot([tpl for _, tpl in self.messages if "stamp" in tpl], "stamp")
        self._ranges = [tpl.slot("range") for tpl in self.ranges]
        self._image = image.slot("data")
        self._odom = [odom.slot(k) for k in ("xy", "zw", "vx", "wz", "pose_cov", "twist_cov")]
        self._truth = [truth.slot(k) for k in ("xy", "zw", "vx", "wz")]
        self._collisions, self._distance, self._reached = (m.slot("data") for m in (collisions, distance, reached))

    def write(self, f, now: tuple[int, int]) -> None:
        """This frame's values into the messages; `now` is (sec, nanosec)."""
        robot = self.node.world.robots[self.index]
        self._stamp(*now)
        for set_range, r in zip(self._ranges, f.ir.range.tolist()):
            set_range(r)
        self._image(f.image)                  # (39, 52, 3) C-contiguous uint8, copied once into the message
        for slot, values in zip(self._odom, odometry(robot)):
            slot(*values)
        for slot, values in zip(self._truth, ground_truth(robot)):
            slot(*values)
        self._collisions(robot.collisions)
        self._distance(f.target_distance)
        self._reached(f.target_reached)

    def publish(self) -> None:
        """The frame as the last write left it (a resend sends it again)."""
        for pub, tpl in self.messages:
            pub.publish(tpl.bytes())


def camera_info(cam) -> CameraInfo:
    info = CameraInfo()
    info.width, info.height = cam.width, cam.height
    f, cx, cy = cam.focal_px, cam.width / 2, cam.height / 2
    info.distortion_model = "plumb_bob"
    info.d = [0.0] * 5
    info.k = [f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0]
    info.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    info.p = [f, 0.0, cx, 0.0, 0.0, f, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return info


def odometry(robot) -> tuple[tuple[float, ...], ...]:
    """(x, y), (qz, qw), (v,), (omega,) and the pose's and the twist's covariances (36
    each) of the wheel odometry.  REP 105: the odom frame starts where the robot started
    (Robot.odometry_pose)."""
    th0, th = robot.spec.pose[2], robot.odom[2]
    x, y, _ = robot.odometry_pose()
    v, omega = robot.odom_twist
    return (x, y), yaw_zw(th - th0), (v,), (omega,), pose_covariance_6x6(robot.odom_cov), \
        twist_covariance_6x6(*robot.odom_twist_cov)


def ground_truth(robot) -> tuple[tuple[float, ...], ...]:
    """(x, y), (qz, qw), (vx, vy), (omega,) of the true pose, the twist in the child frame
    (body axes), as nav_msgs/Odometry specifies."""
    x, y, th = robot.pose
    vx, vy, wz = robot.velocity
    c, s = math.cos(th), math.sin(th)
    return (x, y), yaw_zw(th), (c * vx + s * vy, -s * vx + c * vy), (wz,)


def main(args=None) -> int:
    return run_node(EpuckSimNode, args)
