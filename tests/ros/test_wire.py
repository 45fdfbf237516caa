"""WireMessage: a message kept serialized, its numbers rewritten in place, against rclpy's
own serialization of the same message built field by field (the oracle)."""
import math

import numpy as np
import pytest
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image, Range
from std_msgs.msg import Bool, Float64, UInt32

from epuck_common.wire import WireMessage, shared_slot


def same(tpl, msg):
    """The template's bytes read back are msg as rclpy sends it (float32 fields rounded;
    the bytes themselves may differ in CDR padding, which the serializer leaves uncleared)."""
    return deserialize_message(tpl.bytes(), type(msg)) == deserialize_message(serialize_message(msg), type(msg))


def test_an_unchanged_template_reads_back_as_the_message():
    msg = Range(radiation_type=Range.INFRARED, field_of_view=0.3, max_range=0.07)
    msg.header.frame_id = "epuck1/ps3"
    tpl = WireMessage(msg, {"stamp": ("header.stamp", "iI"), "range": ("range", "f")})
    assert same(tpl, msg)
    assert len(tpl.bytes()) == len(serialize_message(msg))


@pytest.mark.parametrize("frame_id", ["", "ps0", "a/b/c/longer_frame_name"])
def test_range_fields_land_where_rclpy_puts_them(frame_id):
    msg = Range(radiation_type=Range.INFRARED, field_of_view=0.3, min_range=0.005, max_range=0.07)
    msg.header.frame_id = frame_id
    tpl = WireMessage(msg, {"stamp": ("header.stamp", "iI"), "range": ("range", "f")})
    set_stamp, set_range = tpl.slot("stamp"), tpl.slot("range")
    for sec, nsec, r in [(0, 0, 0.0), (12, 64_000_000, 0.0421), (2**31 - 1, 999_999_999, math.inf)]:
        set_stamp(sec, nsec)
        set_range(r)
        msg.header.stamp.sec, msg.header.stamp.nanosec, msg.range = sec, nsec, r
        assert same(tpl, msg)
        back = deserialize_message(tpl.bytes(), Range)
        assert (back.header.stamp.sec, back.header.stamp.nanosec, back.header.frame_id) == (sec, nsec, frame_id)


def test_image_data_and_odometry_fields():
    rng = np.random.default_rng(0)
    img = Image(height=39, width=52, encoding="rgb8", step=156, data=bytes(6084))
    img.header.frame_id = "camera"
    tpl = WireMessage(img, {"stamp": ("header.stamp", "iI"), "data": ("data", "6084s")})
    pixels = rng.integers(0, 256, (39, 52, 3), dtype=np.uint8)
    tpl.slot("data")(pixels)                     # the array itself, or its bytes
    img.data = pixels.tobytes()
    assert same(tpl, img)
    tpl.slot("data")(pixels[::-1].tobytes())
    img.data = pixels[::-1].tobytes()
    assert same(tpl, img)
    with pytest.raises(ValueError, match="6000 bytes for a field of 6084"):
        tpl.slot("data")(bytes(6000))
    assert same(tpl, img)                          # nothing written

    odom = Odometry(child_frame_id="base_link")
    odom.header.frame_id = "odom"
    tpl = WireMessage(odom, {"xy": ("pose.pose.position.x", "dd"), "zw": ("pose.pose.orientation.z", "dd"),
                             "v": ("twist.twist.linear.x", "dd"), "wz": ("twist.twist.angular.z", "d")})
    tpl.slot("xy")(0.25, -0.125)
    tpl.slot("zw")(math.sin(0.3), math.cos(0.3))
    tpl.slot("v")(0.05, -0.01)
    tpl.slot("wz")(1.5)
    odom.pose.pose.position.x, odom.pose.pose.position.y = 0.25, -0.125
    odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(0.3), math.cos(0.3)
    odom.twist.twist.linear.x, odom.twist.twist.linear.y, odom.twist.twist.angular.z = 0.05, -0.01, 1.5
    assert same(tpl, odom)


@pytest.mark.parametrize("msg, code, values", [(UInt32(), "I", [0, 7, 2**32 - 1]), (Float64(), "d", [0.0, -3.5, math.inf]),
                                               (Bool(), "?", [True, False, True])])
def test_scalar_messages(msg, code, values):
    tpl = WireMessage(msg, {"data": ("data", code)})
    for v in values:
        tpl.slot("data")(v)
        msg.data = v
        assert same(tpl, msg)


def test_the_clock():
    msg = Clock()
    tpl = WireMessage(msg, {"clock": ("clock", "iI")})
    tpl.slot("clock")(3, 200_000_000)
    msg.clock.sec, msg.clock.nanosec = 3, 200_000_000
    assert same(tpl, msg)


def test_a_field_that_cannot_be_found_is_refused():
    img = Image(data=bytes(10))
    with pytest.raises(ValueError, match="holds 10 bytes"):
        WireMessage(img, {"data": ("data", "12s")})
    with pytest.raises(ValueError, match="no sentinel"):
        WireMessage(UInt32(), {"data": ("data", "H")})


def test_one_stamp_into_several_messages():
    msgs = [Range(), Image(data=bytes(12)), Odometry()]
    for m, frame_id in zip(msgs, ["ps0", "camera", "odom"]):
        m.header.frame_id = frame_id
    tpls = [WireMessage(m, {"stamp": ("header.stamp", "iI")}) for m in msgs]
    shared_slot(tpls, "stamp")(5, 123_456_789)
    for m, tpl in zip(msgs, tpls):
        m.header.stamp.sec, m.header.stamp.nanosec = 5, 123_456_789
        assert same(tpl, m)
    with pytest.raises(ValueError, match="disagree"):
        shared_slot([WireMessage(Float64(), {"x": ("data", "d")}), WireMessage(UInt32(), {"x": ("data", "I")})], "x")


@pytest.mark.parametrize("shares", [{}, {"inhibition": 0.25}, {"caution": 1.0}, {"inhibition": 0.5, "caution": 0.0},
                                    {"caution": 0.75, "out_of_view": 0.5}])
def test_a_serialized_suggestion_is_the_one_make_builds(shares):
    from builtin_interfaces.msg import Time
    from sensor_msgs.msg import JointState

    from epuck_common import suggestion
    writer = suggestion.Writer(**{k: True for k in shares})
    for k, (left, right) in enumerate([(0.5, -0.25), (1e-9, 3.0), (-1.0, 0.0)]):
        t = Time(sec=k, nanosec=64_000_000 * k)
        data = writer.serialized(t, left, right, *shares.values())
        want = suggestion.make(t, left, right, **shares)
        got = deserialize_message(data, JointState)
        assert got == deserialize_message(serialize_message(want), JointState)
        assert suggestion.read(got) == (left, right)
