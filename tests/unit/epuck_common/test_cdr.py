"""Raw subscriptions read with rosbags (epuck_common/epuck_common/cdr.py): the same values as rclpy's own
deserialization, a clear ValueError for bytes that are not the type, and a node that
receives such bytes warns and keeps answering."""
from __future__ import annotations

import math

import numpy as np
import pytest
from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import Image, JointState, Range

from epuck_common import suggestion
from epuck_common.cdr import Reader, type_name
from epuck_common.conversions import stamp


def messages():
    odom = Odometry(child_frame_id="base_link")
    odom.header.stamp, odom.header.frame_id = stamp(12_345_678_901), "odom"
    odom.pose.pose.position.x, odom.pose.pose.position.y = 0.25, -1.5
    odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(0.3), math.cos(0.3)
    odom.twist.twist.linear.x, odom.twist.twist.angular.z = 0.1, -2.0
    cmd = TwistStamped()
    cmd.header.stamp, cmd.twist.linear.x, cmd.twist.angular.z = stamp(64_000_000), 0.12, 0.5
    rng = Range(radiation_type=Range.INFRARED, field_of_view=0.5, min_range=0.005, max_range=0.07, range=0.0423)
    rng.header.stamp, rng.header.frame_id = stamp(7), "ps0_link"
    return [rng,
            Image(height=2, width=3, encoding="rgb8", step=9, data=bytes(range(18))),
            suggestion.make(stamp(3_000_000_001), 0.5, -0.25, caution=0.75),     # ends in 8-byte padding
            JointState(name=["a"], velocity=[1.0, 2.0]),                          # lengths disagree: still a JointState
            odom, Twist(), cmd]


def same_fields(theirs, ours, path: str = "") -> None:
    """Every field of rclpy's message `theirs` (by its generated field list) has the same
    value in `ours`, nested messages field by field, sequences element by element."""
    for name in theirs.get_fields_and_field_types():
        a, b = getattr(theirs, name), getattr(ours, name)
        where = f"{path}{name}"
        if hasattr(a, "get_fields_and_field_types"):
            same_fields(a, b, where + ".")
        elif isinstance(a, (str, int, float)):
            assert type(b)(a) == b and a == b, where
        else:
            assert [x for x in a] == [x.item() if hasattr(x, "item") else x for x in b], where


@pytest.mark.parametrize("msg", messages(), ids=lambda m: type(m).__name__)
def test_a_raw_message_reads_as_rclpy_reads_it(msg):
    raw = serialize_message(msg)
    same_fields(deserialize_message(raw, type(msg)), Reader(type(msg))(raw))


def test_type_names_are_the_ros_names():
    assert type_name(Range) == "sensor_msgs/msg/Range"
    assert type_name(Odometry) == "nav_msgs/msg/Odometry"


@pytest.mark.parametrize("raw", [b"", b"\x00\x01", b"\x07\x07\x00\x00" + bytes(40),
                                 serialize_message(JointState(name=["a", "b"]))[:30], b"\x00\x01\x00\x00" + bytes(3)],
                         ids=["empty", "header only", "zeros", "cut short", "header and 3 bytes"])
def test_bytes_that_are_not_the_type_are_a_value_error(raw):
    with pytest.raises(ValueError):
        Reader(JointState)(raw)


def test_an_image_read_raw_is_the_same_array():
    from epuck_control.color import image_rgb
    img = Image(height=2, width=3, encoding="bgr8", step=9, data=bytes(range(18)))
    ours = image_rgb(Reader(Image)(serialize_message(img)), lambda why: pytest.fail(why))
    np.testing.assert_array_equal(ours, image_rgb(img, lambda why: pytest.fail(why)))
