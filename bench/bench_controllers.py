"""Benchmark: per-frame cost of each controller node, next to its network's forward pass.

In-process: each node's own callbacks are called with ready-made serialized messages, read
as its subscriptions read them (epuck_common/epuck_common/cdr.py), so the figure is the node's work for
one sensor frame from the bytes in to the message published (reading, preprocessing,
network, fusion, publish), without the DDS transport.  Run with `make bench`.
"""
from __future__ import annotations

import time

from epuck_common.ros_env import keep_dds_local, private_domain

keep_dds_local(private_domain())

import numpy as np  # noqa: E402
import rclpy  # noqa: E402
from builtin_interfaces.msg import Time  # noqa: E402
from rclpy.context import Context  # noqa: E402
from rclpy.serialization import serialize_message  # noqa: E402
from sensor_msgs.msg import Image, JointState, Range  # noqa: E402

from ann_core import serialize  # noqa: E402
from arbiter_node.arbiter_node import ArbiterNode  # noqa: E402
from avoid_node.avoid_node import AvoidNode  # noqa: E402
from epuck_common import epuck, suggestion  # noqa: E402
from epuck_common.cdr import reader  # noqa: E402
from epuck_control.networks import packaged  # noqa: E402
from seek_node.seek_node import SeekNode  # noqa: E402

import results  # noqa: E402

N = 3000


def per_call_us(fn, n=N) -> float:
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        for k in range(n):
            fn(k)
        best = min(best, (time.perf_counter() - t0) / n)
    return best * 1e6


def main() -> None:
    from nav_msgs.msg import Odometry
    from rclpy.parameter import Parameter

    from epuck_bringup.system import SYSTEM, RunOptions
    from wander_node.wander_node import WanderNode

    ctx = Context()
    rclpy.init(context=ctx)
    run = RunOptions(rtf=0.0, lockstep=True)         # the full controller, as the launcher runs it

    def make(cls, name):
        spec = next(s for s in SYSTEM if s.name == name)
        params = {k: v for k, v in spec.parameters(run).items() if k != "use_sim_time"}
        return cls(context=ctx, parameter_overrides=[Parameter(k, value=v) for k, v in params.items()])
    avoid, seek = make(AvoidNode, "avoid_node"), make(SeekNode, "seek_node")
    wander, arb = make(WanderNode, "wander_node"), make(ArbiterNode, "arbiter_node")
    try:
        def stamp(k):
            return Time(sec=k // 15, nanosec=(k % 15) * 64_000_000)

        # What each subscription hands its callback: the message as bytes (the nodes take
        # them raw), read here as in the node (epuck_common/epuck_common/cdr.py); N frames made up front.
        read_range, read_image, read_odom, read_js = (reader(t) for t in (Range, Image, Odometry, JointState))
        range_raw, odom_raw, image_raw, suggestion_raw = [], [], [], []
        rgb = np.full((epuck.CAMERA_HEIGHT, epuck.CAMERA_WIDTH, 3), 200, dtype=np.uint8)
        rgb[14:26, 12:31] = (26, 204, 26)                     # a green block, sectors 1 and 2
        for k in range(N):
            t = stamp(k)
            frame = []
            for name in epuck.FRONT_SIX:
                r = Range(range=0.03 if name in ("ps7", "ps0") else float("inf"))
                r.header.stamp = t
                frame.append(serialize_message(r))
            range_raw.append(frame)
            odom = Odometry()
            odom.header.stamp, odom.pose.pose.position.x = t, 0.001 * (k % 100)
            odom_raw.append(serialize_message(odom))
            img = Image(height=epuck.CAMERA_HEIGHT, width=epuck.CAMERA_WIDTH, encoding="rgb8",
                        step=3 * epuck.CAMERA_WIDTH, data=rgb.tobytes())
            img.header.stamp = t
            image_raw.append(serialize_message(img))
            suggestion_raw.append([serialize_message(m) for m in (suggestion.make(t, 1.0, 0.9, inhibition=0.0),
                                                                   suggestion.make(t, 0.0, 0.0),
                                                                   suggestion.make(t, 0.0, 0.0, caution=0.2, out_of_view=0.1))])

        def avoid_frame(k):
            avoid._on_odom(read_odom(odom_raw[k]))
            for i, raw in enumerate(range_raw[k]):
                avoid.frames._on_range(i, read_range(raw))

        def seek_frame(k):
            seek._on_image(read_image(image_raw[k]))

        def wander_frame(k):
            wander._on_image(read_image(image_raw[k]))
            for i, raw in enumerate(range_raw[k]):
                wander.frames._on_range(i, read_range(raw))

        def arbiter_frame(k):
            seek_raw, wander_raw, avoid_raw = suggestion_raw[k]
            arb._on_seek(read_js(seek_raw))
            arb._on_wander(read_js(wander_raw))
            arb._on_avoid(read_js(avoid_raw))

        nets = {name: serialize.load(packaged(name)) for name in ("avoidance", "seek", "wander")}
        x6, x5, x4 = np.array([0, 0, 1, 1, 0, 0.0]), np.array([0, 1, 1, 0, 0.0]), np.array([0, 1, 0, 0.0])
        rows = [("avoid_node", per_call_us(avoid_frame), per_call_us(lambda k: nets["avoidance"].run(x6))),
                ("seek_node", per_call_us(seek_frame), per_call_us(lambda k: nets["seek"].run(x5))),
                ("wander_node", per_call_us(wander_frame), per_call_us(lambda k: nets["wander"].run(x4))),
                ("arbiter_node", per_call_us(arbiter_frame), None)]
        print(f"per sensor frame, best of 3 x {N} frames, the full controller's parameters")
        print(f"{'node':<14} {'frame in -> out':>16} {'network alone':>14} {'node / network':>15}")
        for name, node_us, net_us in rows:
            net = f"{net_us:>11.1f} us" if net_us else f"{'-':>14}"
            ratio = f"{node_us / net_us:>14.1f}x" if net_us else f"{'-':>15}"
            print(f"{name:<14} {node_us:>13.1f} us {net} {ratio}")
        results.write("controllers", {name: {"frame_us": round(node_us, 2),
                                             "network_us": round(net_us, 2) if net_us else None}
                                      for name, node_us, net_us in rows})
    finally:
        for node in (arb, wander, seek, avoid):
            node.destroy_node()
        rclpy.try_shutdown(context=ctx)


if __name__ == "__main__":
    main()
