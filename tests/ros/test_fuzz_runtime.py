"""Run-time fuzzing: random malformed and extreme messages published into a running
in-process system.  Every cmd_vel stays finite and within the e-puck's wheel limits, no
callback raises, and afterwards every node still answers."""
from __future__ import annotations

import math
import time

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Twist
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image, JointState, Range

from arbiter_node.arbiter_node import ArbiterNode
from avoid_node.avoid_node import AvoidNode
from epuck_common import epuck, qos, topics
from epuck_sim_node.sim_node import EpuckSimNode
from seek_node.seek_node import SeekNode

EXTREME = [math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e308, -1e308, 5e-324, 0.03, 0.07, 1e9]


def random_stamp(rng) -> Time:
    choice = rng.integers(4)
    if choice == 0:
        return Time(sec=int(rng.integers(0, 2**31 - 1)), nanosec=int(rng.integers(0, 10**9)))   # far future
    if choice == 1:
        return Time(sec=0, nanosec=int(rng.integers(0, 10**9)))                               # the past
    return Time(sec=int(rng.integers(0, 5)), nanosec=int(rng.integers(0, 15)) * 64_000_000)   # plausible


def garbage_range(rng) -> Range:
    m = Range()
    m.header.stamp = random_stamp(rng)
    m.range = float(rng.choice(EXTREME)) if rng.random() < 0.7 else float(rng.normal(0.03, 0.05))
    return m


def garbage_image(rng) -> Image:
    m = Image()
    m.header.stamp = random_stamp(rng)
    m.width, m.height = int(rng.integers(0, 8)), int(rng.integers(0, 8))
    m.encoding = str(rng.choice(["rgb8", "bgr8", "rgba8", "bgra8", "mono8", "", "rgb16"]))
    bpp = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4}.get(m.encoding, 1)
    m.step = max(0, m.width * bpp + int(rng.integers(-1, 3))) if rng.random() < 0.8 else int(rng.integers(0, 4000))
    n = max(0, m.step * m.height + (0 if rng.random() < 0.7 else int(rng.integers(-3, 4))))
    m.data = rng.integers(0, 256, size=min(n, 10_000), dtype=np.uint8).tobytes()
    return m


def garbage_suggestion(rng) -> JointState:
    m = JointState()
    m.header.stamp = random_stamp(rng)
    names = ["left_wheel_joint", "right_wheel_joint"]
    m.name = names if rng.random() < 0.7 else list(rng.choice(names + ["x", ""], size=int(rng.integers(0, 4))))
    m.velocity = [float(rng.choice(EXTREME)) if rng.random() < 0.5 else float(rng.normal(0, 1e6))
                  for _ in range(int(rng.integers(0, 4)) if rng.random() < 0.3 else 2)]
    return m


def within_limits(cmd: Twist) -> bool:
    v, w = cmd.linear.x, cmd.angular.z
    if not (math.isfinite(v) and math.isfinite(w)):
        return False
    left, right = epuck.wheels_from_twist(v, w)
    return max(abs(left), abs(right)) <= epuck.MAX_WHEEL_SPEED + 1e-9


def test_garbage_in_never_gives_a_bad_command_and_every_node_answers_after(add_node, executor):
    sim_time = [Parameter("use_sim_time", value=True)]
    add_node(EpuckSimNode, parameter_overrides=[Parameter("real_time_factor", value=4.0)])
    for cls in (AvoidNode, SeekNode, ArbiterNode):
        add_node(cls, parameter_overrides=sim_time)
    probe = add_node("fuzz_probe")
    ranges = [probe.create_publisher(Range, topics.IR[n], qos.RELIABLE) for n in epuck.FRONT_SIX]
    image = probe.create_publisher(Image, topics.CAMERA_IMAGE, qos.RELIABLE)
    avoid = probe.create_publisher(JointState, topics.AVOID_SUGGESTION, qos.RELIABLE)
    seek = probe.create_publisher(JointState, topics.SEEK_SUGGESTION, qos.RELIABLE)
    cmds, clocks = [], []
    probe.create_subscription(Twist, topics.CMD_VEL, cmds.append, qos.RELIABLE)
    probe.create_subscription(Clock, topics.CLOCK, clocks.append, qos.CLOCK)
    rng = np.random.default_rng(1234)
    sent = 0
    t_end = time.monotonic() + 6.0
    while time.monotonic() < t_end:
        for _ in range(5):
            kind = rng.integers(4)
            if kind == 0:
                ranges[int(rng.integers(6))].publish(garbage_range(rng))
            elif kind == 1:
                image.publish(garbage_image(rng))
            else:
                (avoid if kind == 2 else seek).publish(garbage_suggestion(rng))
            sent += 1
        executor.spin_once(timeout_sec=0.005)            # any exception in a callback fails here
    assert sent > 1000 and cmds, (sent, len(cmds))
    bad = [c for c in cmds if not within_limits(c)]
    assert not bad, bad[:3]
    # Afterwards the system runs on by itself: new clock ticks, new commands, all good.
    n_cmds, n_clock = len(cmds), len(clocks)
    t_end = time.monotonic() + 3.0
    while time.monotonic() < t_end and (len(cmds) < n_cmds + 10 or len(clocks) < n_clock + 10):
        executor.spin_once(timeout_sec=0.05)
    assert len(clocks) >= n_clock + 10 and len(cmds) >= n_cmds + 10
    assert all(within_limits(c) for c in cmds)
