"""Layer 3, wander: its inputs, its trained network, the three-layer fusion, the node."""
from __future__ import annotations

import numpy as np
import pytest
from sensor_msgs.msg import Image, JointState, Range

from epuck_common import qos, topics
from epuck_control.avoid import INPUTS
from helpers import FREE, front_ranges

BLANK = np.zeros((39, 52, 3), dtype=np.uint8)


def test_the_node_joins_image_and_ranges_by_stamp_and_answers_with_the_layers_rule(add_node, spin_until):
    from rclpy.task import Future

    from epuck_common import suggestion
    from wander_node.wander_node import WanderNode
    add_node(WanderNode)
    probe = add_node("probe")
    got = {3: Future(), 6: Future()}                        # stamp s -> the suggestion for it

    def on_suggestion(msg):
        f = got.get(msg.header.stamp.sec)
        if f is not None and not f.done():
            f.set_result(msg)
    probe.create_subscription(JointState, topics.WANDER_SUGGESTION, on_suggestion, qos.RELIABLE)
    image_pub = probe.create_publisher(Image, topics.CAMERA_IMAGE, qos.RELIABLE)
    range_pubs = [probe.create_publisher(Range, topics.IR[name], qos.RELIABLE) for name in INPUTS]

    def publish_frame(sec: int, r: np.ndarray) -> None:
        img = Image(height=39, width=52, encoding="rgb8", step=156, data=BLANK.tobytes())
        img.header.stamp.sec = sec
        image_pub.publish(img)
        for pub, value in zip(range_pubs, r):
            m = Range(radiation_type=Range.INFRARED, min_range=0.0, max_range=0.07, range=float(value))
            m.header.stamp.sec = sec
            pub.publish(m)
    first = spin_until(got[3], timeout=10, on_tick=lambda: publish_frame(3, FREE))
    assert list(first.name) == ["left_wheel_joint", "right_wheel_joint"]
    assert suggestion.read(first) == pytest.approx((-1.0, 1.0), abs=0.05)      # the first frame: look around
    second = spin_until(got[6], timeout=10, on_tick=lambda: publish_frame(6, front_ranges(ps6=0.03)))
    assert suggestion.read(second) == pytest.approx((0.15, 0.3), abs=0.01)     # 3 s on, a wall on the left
