"""`python -m epuck_tools.graph` against a running system: the ros2 commands' answers."""
from __future__ import annotations

import math

import pytest
import yaml
from sensor_msgs.msg import Range

from epuck_tools.graph import hz_line, message_class, to_yaml


def test_messages_print_as_ros2_topic_echo_prints_them():
    m = Range(radiation_type=Range.INFRARED, field_of_view=0.1, min_range=0.0, max_range=0.07)
    m.header.frame_id = "ps0"
    m.range = math.inf
    doc = yaml.safe_load(to_yaml(m))
    assert doc["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "ps0"}
    assert doc["range"] == math.inf and doc["radiation_type"] == 1
    assert doc["field_of_view"] == pytest.approx(0.1)
    assert message_class("sensor_msgs/msg/Range") is Range
    with pytest.raises(ValueError):
        message_class("std_srvs/srv/Trigger")


def test_the_rate_line_is_ros2s():
    line = hz_line([0.0, 0.064, 0.128, 0.192])
    assert line == "average rate: 15.625\n\tmin: 0.064s max: 0.064s std dev: 0.00000s window: 4"
