"""Faults at run time, one by one: narrow images, huge suggestions, a reset, a node stuck
in a callback."""
from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.task import Future
from sensor_msgs.msg import Image, JointState
from std_srvs.srv import Trigger

from arbiter_node.arbiter_node import ArbiterNode
from epuck_control.fusion import Fusion
from avoid_node.avoid_node import AvoidNode
from epuck_common import epuck, qos, suggestion, topics
from epuck_sim_node.sim_node import EpuckSimNode
from epuck_control.seek import SeekLayer
from seek_node.seek_node import SeekNode


def test_an_image_narrower_than_the_sectors_still_gives_a_suggestion(add_node, spin_until):
    add_node(SeekNode)
    probe = add_node("probe")
    pub = probe.create_publisher(Image, topics.CAMERA_IMAGE, qos.RELIABLE)
    got = Future()
    probe.create_subscription(JointState, topics.SEEK_SUGGESTION, lambda m: got.done() or got.set_result(m),
                              qos.RELIABLE)
    img = Image(width=3, height=2, encoding="rgb8", step=9, data=bytes([0, 200, 0] * 6))
    msg = spin_until(got, timeout=10.0, on_tick=lambda: pub.publish(img))
    assert all(math.isfinite(v) for v in msg.velocity)
    layer = SeekLayer.from_file()
    assert layer.suggest(np.zeros((2, 3, 3), dtype=np.uint8)) == layer.suggest(np.zeros((39, 52, 3), dtype=np.uint8))


def test_huge_finite_suggestions_give_a_finite_command_within_the_limits():
    f = Fusion()
    for a, s in [((1e308, 1e308), (1e308, -1e308)), ((-1e308, 1e308), (0.0, 0.0)), ((5e-324, 0.0), (1e300, 1e300))]:
        v, w = f.twist(a, s)
        left, right = epuck.wheels_from_twist(v, w)
        assert math.isfinite(v) and math.isfinite(w)
        assert max(abs(left), abs(right)) <= epuck.MAX_WHEEL_SPEED + 1e-9


def test_after_a_reset_the_robot_drives_on_at_once(add_node, spin_until, executor):
    sim_time = [Parameter("use_sim_time", value=True)]
    sim = add_node(EpuckSimNode, parameter_overrides=[Parameter("real_time_factor", value=4.0)])
    for cls in (AvoidNode, SeekNode, ArbiterNode):
        add_node(cls, parameter_overrides=sim_time)
    probe = add_node("probe")
    truth = []
    probe.create_subscription(Odometry, topics.SIM_GROUND_TRUTH, truth.append, QoSProfile(depth=100))

    def moving_after(t0: float):
        fut = Future()

        def check():
            fresh = [m for m in truth if m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 > t0]
            if not fut.done() and len(fresh) > 5 and fresh[-1].twist.twist.linear.x > 0.05:
                fut.set_result(fresh[-1].header.stamp)
        return fut, check

    fut, check = moving_after(2.0)                 # drive for 2 s of sim time
    spin_until(fut, timeout=20.0, on_tick=check)
    client = probe.create_client(Trigger, topics.SIM_RESET)
    assert client.wait_for_service(timeout_sec=5.0)
    assert spin_until(client.call_async(Trigger.Request())).success
    assert sim.world.time < 0.5
    truth.clear()
    # back at t = 0: the robot must be moving again well within a second of sim time,
    # not sit still until sim time catches up with where it was before the reset
    fut, check = moving_after(0.0)
    stamp = spin_until(fut, timeout=10.0, on_tick=check)
    assert stamp.sec + stamp.nanosec * 1e-9 < 1.0


STUCK_NODE = """
import time
from rclpy.node import Node
from epuck_common.node_main import run_node

class Stuck(Node):
    def __init__(self):
        super().__init__("stuck")
        self.create_timer(0.05, self.work)

    def work(self):
        print("working", flush=True)
        time.sleep(60)            # a callback that does not come back

raise SystemExit(run_node(Stuck))
"""


def test_a_node_stuck_in_a_callback_still_stops_on_a_signal():
    for sig in (signal.SIGINT, signal.SIGTERM):
        proc = subprocess.Popen([sys.executable, "-c", STUCK_NODE], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=dict(os.environ))
        try:
            assert proc.stdout.readline().strip() == "working"
            t0 = time.monotonic()
            proc.send_signal(sig)
            _, err = proc.communicate(timeout=15)
            took = time.monotonic() - t0
        finally:
            proc.kill()
        assert proc.returncode == 1 and took < 6.0, (proc.returncode, took)
        assert err.strip().splitlines() == ["error: still busy in a callback 3 s after the signal: exiting"]


def test_the_arbiter_resynchronises_with_a_log_line(add_node, wait_until, capfd):
    add_node(ArbiterNode, parameter_overrides=[Parameter("wander_layer", value=False)])
    probe = add_node("probe")
    avoid = probe.create_publisher(JointState, topics.AVOID_SUGGESTION, qos.RELIABLE)
    seek = probe.create_publisher(JointState, topics.SEEK_SUGGESTION, qos.RELIABLE)
    cmds = []
    probe.create_subscription(Twist, topics.CMD_VEL, cmds.append, qos.RELIABLE)

    def pair(sec: int):
        for pub in (seek, avoid):
            pub.publish(suggestion.make(Time(sec=sec), 0.0, 0.0))
    for sec in (100, 0):                           # a frame far on, then time back at 0
        n = len(cmds)
        wait_until(lambda: len(cmds) > n, timeout=10.0, action=lambda: pair(sec))
    assert "stamps went back" in capfd.readouterr().err
