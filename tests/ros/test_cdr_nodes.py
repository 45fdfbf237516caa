"""Raw subscriptions read with rosbags (epuck_common/epuck_common/cdr.py): the same values as rclpy's own
deserialization, a clear ValueError for bytes that are not the type, and a node that
receives such bytes warns and keeps answering."""
from __future__ import annotations

import math

import pytest
from geometry_msgs.msg import Twist
from sensor_msgs.msg import JointState, Range

from epuck_control.fusion import Fusion
from avoid_node.avoid_node import AvoidNode
from epuck_control.avoid import INPUTS
from epuck_common import qos, suggestion, topics
from epuck_common.conversions import stamp

from ros_helpers import arbiter, first, repeat_until, report_rule


def test_a_layer_given_undecodable_bytes_warns_and_answers_the_next_frame(add_node, spin_until, capfd):
    """Bytes published raw under a topic's type are what a peer with another definition of
    the type sends: the node logs it and answers the next good frame."""
    add_node(AvoidNode, parameter_overrides=report_rule("avoid_node"))
    probe = add_node("probe")
    pubs = {n: probe.create_publisher(Range, topics.IR[n], qos.RELIABLE) for n in INPUTS}
    out = first(probe, JointState, topics.AVOID_SUGGESTION)
    frame = [0]

    def send():
        frame[0] += 1
        pubs["ps0"].publish(b"\x00\x01\x00\x00\x01")                  # truncated: not a Range
        for pub in pubs.values():
            msg = Range(range=0.07)
            msg.header.stamp = stamp(frame[0] * 64_000_000)
            pub.publish(msg)
    [msg] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, send))
    assert all(math.isfinite(v) for v in msg.velocity)
    err = capfd.readouterr().err
    assert f"ignoring a message on {topics.IR['ps0']}: does not decode as sensor_msgs/msg/Range" in err


def test_the_arbiter_given_undecodable_bytes_warns_and_fuses_the_next_pair(add_node, spin_until, capfd):
    arbiter(add_node)
    probe = add_node("probe")
    avoid = probe.create_publisher(JointState, topics.AVOID_SUGGESTION, qos.RELIABLE)
    seek = probe.create_publisher(JointState, topics.SEEK_SUGGESTION, qos.RELIABLE)
    out = first(probe, Twist, topics.CMD_VEL)

    def send():
        avoid.publish(b"\x00\x01\x00\x00" + bytes(3))                 # not a JointState
        seek.publish(suggestion.make(stamp(5_000_000_000), 1.0, 0.3))
        avoid.publish(suggestion.make(stamp(5_000_000_000), 0.0, 0.0))
    [cmd] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, send))
    assert (cmd.linear.x, cmd.angular.z) == pytest.approx(Fusion().twist((0.0, 0.0), (1.0, 0.3)))
    err = capfd.readouterr().err
    assert f"ignoring a message on {topics.AVOID_SUGGESTION}: does not decode as sensor_msgs/msg/JointState" in err
