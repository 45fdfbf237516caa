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
python bench/minimal_chain.py ROLE [--lockstep] [--seconds S] [--layers N]; the source prints
`frames N wall T` at the end.  The same topic names and QoS as the project.
"""
from __future__ import annotations

import argparse
import sys
import time

from epuck_common.ros_env import keep_dds_local, private_domain

keep_dds_local(private_domain())


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("role", choices=["source", "ranges", "image", "both", "pair"])
    p.add_argument("--layers", type=int, default=2, choices=[2, 3], help="pair: how many suggestions per frame")
    p.add_argument("--lockstep", action="store_true")
    p.add_argument("--seconds", type=float, default=30.0)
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

        def send():
            t = stamp(state["frame"] * 64_000_000)
            clock.publish(Clock(clock=t))
            for pub, msg in zip(ir, ranges):
                msg.header.stamp = t
                msg.range = float("inf")
                pub.publish(msg)
            img.header.stamp = t
            cam.publish(img)
            state["answered"] = False

        def on_twist(msg):
            if stamp_ns(msg.header.stamp) == state["frame"] * 64_000_000 and not state["answered"]:
                state["answered"] = True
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
                state["frame"] += 1
                send()
        wall = time.perf_counter() - state["started"]
        print(f"frames {state['frame'] - first} wall {wall:.3f}", flush=True)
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

        if args.role == "ranges":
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
