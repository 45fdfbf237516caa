"""The safety reflex: the caution of the avoidance layer's ranges (epuck_control/epuck_control/sweep.py) and
the arbiter's use of it (epuck_control/epuck_control/reflex.py), without ROS and through the nodes."""

import pytest
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Twist
from sensor_msgs.msg import JointState, Range

from avoid_node.avoid_node import AvoidNode
from epuck_common import epuck, qos, suggestion

from ros_helpers import arbiter, first, ranges, repeat_until, report_rule


def test_avoid_node_sends_the_caution_and_the_arbiter_node_acts_on_it(add_node, spin_until):
    add_node(AvoidNode, parameter_overrides=report_rule("avoid_node"))
    arbiter(add_node, reflex=True)
    probe = add_node("probe")
    pubs = ranges(probe)
    seek = probe.create_publisher(JointState, "seek/wheels", qos.RELIABLE)
    t = Time(sec=3)
    wheels = first(probe, JointState, "avoid/wheels")
    cmd = first(probe, Twist, "cmd_vel")

    def send():
        for name in epuck.FRONT_SIX:
            msg = Range()
            msg.header.stamp = t
            msg.radiation_type = Range.INFRARED
            msg.range = 0.005 if name in ("ps7", "ps0") else float("inf")     # a wall 5 mm ahead
            pubs[name].publish(msg)
        seek.publish(suggestion.make(t, 0.0, 0.0, inhibition=0.0))
    [msg] = spin_until(wheels, timeout=10.0, on_tick=repeat_until(wheels, send))
    assert suggestion.read_share(msg, suggestion.CAUTION) == 1.0
    assert suggestion.read_share(msg, suggestion.CAUTION_OUT_OF_VIEW) == 0.0    # the wall is in view
    [twist] = spin_until(cmd, timeout=10.0, on_tick=repeat_until(cmd, send))
    assert twist.linear.x == pytest.approx(0.0, abs=1e-12) and twist.angular.z != 0.0
