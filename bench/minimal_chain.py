"""The transport's own limit: a chain of processes shaped like the project's sensor frame,
with no computation at all.  `bench_system.py` measures it in the same run as the project.

  source    publishes /clock, 8 Range (ps0..ps7) and a 52 x 39 rgb8 Image per frame, every
            64 ms (paced) or as soon as the frame's TwistStamped came back (lockstep)
  ranges    joins ps5 ps6 ps7 ps0 ps1 ps2 by stamp, publishes a JointState
  image     publishes a JointState per image
  both      (the wander layer's shape) joins the image and the six ranges by stamp,
            publishes a JointState
  pair      joins the JointStates by stamp (two, or three with --layers 3), publishes a
            TwistStamped on cmd_vel

The four processes source, ranges, image, pair are the report's two layers; with `both`
and `pair --layers 3` the chain has the five processes of today's system (three layers).

`--work`: the fair chain, each process doing the project's computation on its messages,
with the same plain classes called the same way, so that a ratio against it measures
what the project's nodes add beyond their work: the source steps the simulator
(`Simulation`: the frame's sensors, the command, the physics) and publishes its frames
(and the odometry); `ranges` runs the avoidance layer with the full controller's caution
memory over the six ranges and the odometry of a stamp, `image` the seek layer, `both`
the wander layer, `pair` the arbiter (full controller: reflex, seek weight 0.6), whose
command drives the source's robot.  Plain rclpy messages throughout (the project's nodes
read and write raw bytes).
python bench/minimal_chain.py ROLE [--lockstep] [--seconds S] [--layers N]; the source prints
`frames N wall T` at the end.  The same topic names and QoS as the project.
"""
from __future__ import annotations

import argparse
import sys
import time

from epuck_common.ros_env import keep_dds_local, private_domain

keep_dds_local(private_domain())


class WorkSource:
    """The fair chain's source: the project's simulation, stepped by the chain's commands."""

    def __init__(self, node) -> None:
        from nav_msgs.msg import Odometry

        from epuck_common import qos, topics
        from epuck_sim_node.simulation import Simulation
        from epuck_sim_node.world_config import load_world
        self.sim = Simulation(load_world(None), 0)
        self.odom = node.create_publisher(Odometry, topics.ODOM, qos.RELIABLE)
        self.msg = Odometry()
        self.frame = self.sim.frame()

    def ranges(self) -> list[float]:
        return self.frame.ir.range.tolist()

    def image(self) -> bytes:
        return self.frame.image.tobytes()

    def publish_odom(self, t) -> None:
        from epuck_common.conversions import yaw_zw
        x, y, yaw = self.frame.odom
        self.msg.header.stamp = t
        self.msg.pose.pose.position.x, self.msg.pose.pose.position.y = x, y
        self.msg.pose.pose.orientation.z, self.msg.pose.pose.orientation.w = yaw_zw(yaw)
        self.odom.publish(self.msg)

    def drive(self, v: float, omega: float) -> None:
        self.sim.command(v, omega)
        self.sim.step()
        self.frame = self.sim.frame()


def work_layer(node, role: str, layers: int) -> None:
    """The fair chain's layer or pair: the project's plain classes on plain messages."""
    import numpy as np
    from nav_msgs.msg import Odometry
    from geometry_msgs.msg import TwistStamped
    from sensor_msgs.msg import Image, JointState, Range

    from epuck_common import epuck, qos, topics
    from epuck_common.conversions import planar_pose, stamp_ns
    from epuck_control.arbiter import Arbiter, ArbiterConfig
    from epuck_control.avoid import FRONT, AvoidanceLayer
    from epuck_control.fusion import Fusion
    from epuck_control.reflex import ReflexConfig
    from epuck_control.seek import SeekLayer
    from epuck_control.settings import REFLEX, SEEK_WEIGHT
    from epuck_control.sweep import REFLEX_MEMORY, Sweep
    from epuck_control.wander import WanderLayer
    index = {n: i for i, n in enumerate(epuck.IR_NAMES)}
    pending: dict[int, dict] = {}

    def offer(msg, name, value, parts, done):
        t = stamp_ns(msg.header.stamp)
        frame = pending.setdefault(t, {})
        frame[name] = value
        if len(frame) == parts:
            del pending[t]
            done(msg.header, t, frame)

    def ranges8(frame):
        r = np.full(8, np.inf)
        for n in epuck.FRONT_SIX:
            r[index[n]] = frame[n]
        return r

    def rgb(msg):
        return np.frombuffer(msg.data, dtype=np.uint8).reshape(msg.height, msg.width, 3)

    def publisher(topic):
        pub = node.create_publisher(JointState, topic, qos.RELIABLE)
        return lambda header, values: pub.publish(JointState(header=header, velocity=[float(v) for v in values]))

    def on_ranges(parts, done):
        for n in epuck.FRONT_SIX:
            node.create_subscription(Range, topics.IR[n], lambda m, n=n: offer(m, n, m.range, parts, done),
                                     qos.SENSOR_SUBSCRIBE)

    if role == "ranges":
        layer, send = AvoidanceLayer.from_file(None, sweep=Sweep(memory=REFLEX_MEMORY)), publisher(topics.AVOID_SUGGESTION)
        done = lambda header, t, f: send(header, layer.suggest_all(ranges8(f), t, f["odom"]))
        on_ranges(7, done)
        node.create_subscription(Odometry, topics.ODOM, lambda m: offer(m, "odom", planar_pose(m.pose.pose), 7, done),
                                 qos.RELIABLE)
    elif role == "image":
        layer, send = SeekLayer.from_file(None), publisher(topics.SEEK_SUGGESTION)
        node.create_subscription(Image, topics.CAMERA_IMAGE, lambda m: send(m.header, layer.suggest_all(rgb(m))),
                                 qos.SENSOR_SUBSCRIBE)
    elif role == "both":
        layer, send = WanderLayer.from_file(None), publisher(topics.WANDER_SUGGESTION)
        done = lambda header, t, f: send(header, layer.suggest(t, f["image"], ranges8(f)[FRONT]))
        on_ranges(7, done)
        node.create_subscription(Image, topics.CAMERA_IMAGE, lambda m: offer(m, "image", rgb(m), 7, done),
                                 qos.SENSOR_SUBSCRIBE)
    else:
        arbiter = Arbiter(ArbiterConfig(fusion=Fusion(seek_weight=SEEK_WEIGHT), reflex=ReflexConfig(enabled=REFLEX),
                                        wander=layers == 3))
        pub = node.create_publisher(TwistStamped, topics.CMD_VEL, qos.RELIABLE)

        def answer(msg, twist):
            if twist is not None:
                out = TwistStamped()
                out.header.stamp = msg.header.stamp
                out.twist.linear.x, out.twist.angular.z = twist
                pub.publish(out)
        t_of = lambda m: stamp_ns(m.header.stamp)
        node.create_subscription(JointState, topics.AVOID_SUGGESTION, lambda m: answer(
            m, arbiter.avoid(t_of(m), tuple(m.velocity), now=t_of(m))), qos.RELIABLE)
        node.create_subscription(JointState, topics.SEEK_SUGGESTION, lambda m: answer(
            m, arbiter.seek(t_of(m), tuple(m.velocity))), qos.RELIABLE)
        if layers == 3:
            node.create_subscription(JointState, topics.WANDER_SUGGESTION, lambda m: answer(
                m, arbiter.wander(t_of(m), tuple(m.velocity))), qos.RELIABLE)


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("role", choices=["source", "ranges", "image", "both", "pair"])
    p.add_argument("--layers", type=int, default=2, choices=[2, 3], help="pair: how many suggestions per frame")
    p.add_argument("--lockstep", action="store_true")
    p.add_argument("--seconds", type=float, default=30.0)
    p.add_argument("--work", action="store_true", help="do the project's computation (the fair chain)")
    args = p.parse_args()

    import rclpy
    from geometry_msgs.msg import TwistStamped
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Image, JointState, Range

    from epuck_common import epuck, qos, topics
    from epuck_common.conversions import stamp, stamp_ns
    from epuck_common.node_main import make_executor

    rclpy.init()
    node = rclpy.create_node(f"chain_{args.role}")
    ex = make_executor()
    ex.add_node(node)
    deadline = time.monotonic() + args.seconds + 20

    if args.role == "source":
        clock = node.create_publisher(Clock, topics.CLOCK, qos.CLOCK)
        ir = [node.create_publisher(Range, topics.IR[n], qos.RELIABLE) for n in epuck.IR_NAMES]
        cam = node.create_publisher(Image, topics.CAMERA_IMAGE, qos.RELIABLE)
        ranges = [Range() for _ in ir]
        img = Image(height=epuck.CAMERA_HEIGHT, width=epuck.CAMERA_WIDTH, encoding="rgb8",
                    step=3 * epuck.CAMERA_WIDTH, data=bytes(3 * epuck.CAMERA_WIDTH * epuck.CAMERA_HEIGHT))
        state = {"frame": 0, "answered": True, "started": None}
        world = WorkSource(node) if args.work else None

        def send():
            t = stamp(state["frame"] * 64_000_000)
            clock.publish(Clock(clock=t))
            values = world.ranges() if world else [float("inf")] * len(ir)
            for pub, msg, r in zip(ir, ranges, values):
                msg.header.stamp = t
                msg.range = r
                pub.publish(msg)
            if world:
                world.publish_odom(t)
                img.data = world.image()
            img.header.stamp = t
            cam.publish(img)
            state["answered"] = False

        def on_twist(msg):
            if stamp_ns(msg.header.stamp) == state["frame"] * 64_000_000 and not state["answered"]:
                state["answered"] = True
                if world and state["started"] is not None:
                    world.drive(msg.twist.linear.x, msg.twist.angular.z)
                if args.lockstep and state["started"] is not None:
                    state["frame"] += 1
                    send()
        node.create_subscription(TwistStamped, topics.CMD_VEL, on_twist, qos.RELIABLE)
        # Wait until the chain is connected: the first frame is answered.
        while time.monotonic() < deadline:
            send()
            for _ in range(20):
                ex.spin_once(timeout_sec=0.01)
                if state["answered"]:
                    break
            if state["answered"]:
                break
        state["started"] = time.perf_counter()
        first = state["frame"]
        if args.lockstep:
            state["frame"] += 1
            send()
            while time.perf_counter() - state["started"] < args.seconds:
                ex.spin_once(timeout_sec=0.1)
        else:
            nxt = time.perf_counter()
            while time.perf_counter() - state["started"] < args.seconds:
                nxt += 0.064
                while time.perf_counter() < nxt:
                    ex.spin_once(timeout_sec=max(0.0, nxt - time.perf_counter()))
                if world and not state["answered"]:
                    world.drive(0.0, 0.0)                 # a frame without its command: stand
                state["frame"] += 1
                send()
        wall = time.perf_counter() - state["started"]
        moved = f" robot at {world.sim.world.pose[0]:.3f} {world.sim.world.pose[1]:.3f}" if world else ""
        print(f"frames {state['frame'] - first} wall {wall:.3f}{moved}", flush=True)
    else:
        def join(parts: int, publish):
            """A callback that counts a frame's messages by stamp and calls publish(msg)
            with its last one once `parts` have come."""
            pending: dict[int, int] = {}

            def on_part(msg):
                t = stamp_ns(msg.header.stamp)
                pending[t] = pending.get(t, 0) + 1
                if pending[t] == parts:
                    del pending[t]
                    publish(msg)
            return on_part

        def suggest(topic: str):
            pub = node.create_publisher(JointState, topic, qos.RELIABLE)
            return lambda m: pub.publish(JointState(header=m.header, name=["l", "r"], velocity=[0.0, 0.0]))

        def subscribe_ranges(cb):
            for n in epuck.FRONT_SIX:
                node.create_subscription(Range, topics.IR[n], cb, qos.SENSOR_SUBSCRIBE)

        if args.work:
            work_layer(node, args.role, args.layers)
        elif args.role == "ranges":
            subscribe_ranges(join(6, suggest(topics.AVOID_SUGGESTION)))
        elif args.role == "image":
            node.create_subscription(Image, topics.CAMERA_IMAGE, suggest(topics.SEEK_SUGGESTION), qos.SENSOR_SUBSCRIBE)
        elif args.role == "both":
            on_part = join(7, suggest(topics.WANDER_SUGGESTION))
            subscribe_ranges(on_part)
            node.create_subscription(Image, topics.CAMERA_IMAGE, on_part, qos.SENSOR_SUBSCRIBE)
        else:
            pub = node.create_publisher(TwistStamped, topics.CMD_VEL, qos.RELIABLE)

            def command(msg):
                out = TwistStamped()
                out.header.stamp = msg.header.stamp
                pub.publish(out)
            on_half = join(args.layers, command)
            for topic in [topics.AVOID_SUGGESTION, topics.SEEK_SUGGESTION, topics.WANDER_SUGGESTION][: args.layers]:
                node.create_subscription(JointState, topic, on_half, qos.RELIABLE)
    if args.role != "source":
        try:
            while time.monotonic() < deadline:
                ex.spin_once(timeout_sec=0.1)
        except KeyboardInterrupt:
            pass
    ex.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
