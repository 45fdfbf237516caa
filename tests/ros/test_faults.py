"""Faults at run time, one by one: narrow images, huge suggestions, a reset, a node stuck
in a callback."""
from __future__ import annotations

import math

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
from avoid_node.avoid_node import AvoidNode
from epuck_common import qos, suggestion, topics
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
