"""avoid_node: six IR ranges in, the avoidance network's wheel suggestion out."""
from __future__ import annotations

import math

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState, Range

from epuck_common import epuck, qos, suggestion, topics
from epuck_common.conversions import stamp_ns
from epuck_common.networks import load_layer_network, packaged
from epuck_common.node_main import run_node
from epuck_common.params import declare

from .preprocess import DEFAULT_THRESHOLD, binary_inputs

# Frames older than this many stamps behind the newest are dropped unfinished.
PENDING_FRAMES = 8


class AvoidNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("avoid_node", **kwargs)
        path = declare(self, "network", packaged("avoidance"),
                       "trained avoidance network (6 inputs, 2 outputs); default: the shipped one")
        self.threshold = declare(self, "threshold", DEFAULT_THRESHOLD,
                                 "raw IR value above which a sensor counts as 1 (the report's 100, about 0.061 m)")
        self.net = load_layer_network(path, len(epuck.FRONT_SIX), 2, "avoidance")
        self.pub = self.create_publisher(JointState, topics.AVOID_SUGGESTION, qos.COMMAND,
                                         event_callbacks=qos.no_event_handlers_pub())
        self._pending: dict[int, dict[int, float]] = {}     # stamp ns -> {sensor index: range}
        for i, name in enumerate(epuck.FRONT_SIX):
            self.create_subscription(Range, topics.IR[name], lambda m, i=i: self._on_range(i, m),
                                     qos.SENSOR_SUBSCRIBE, event_callbacks=qos.no_event_handlers_sub())
        self.get_logger().info(f"network {path}; inputs {' '.join(epuck.FRONT_SIX)} "
                               f"(raw IR > {self.threshold:g} is 1)")

    def _on_range(self, index: int, msg: Range) -> None:
        if math.isnan(msg.range):
            self.get_logger().warn(f"NaN range on {topics.IR[epuck.FRONT_SIX[index]]}; frame skipped",
                                   throttle_duration_sec=2.0)
            return
        t = stamp_ns(msg.header.stamp)
        frame = self._pending.setdefault(t, {})
        frame[index] = msg.range
        if len(frame) < len(epuck.FRONT_SIX):
            if len(self._pending) > PENDING_FRAMES:          # a sensor went quiet: forget old frames
                del self._pending[min(self._pending)]
            return
        # A complete frame; older incomplete ones will never complete.
        for old in [s for s in self._pending if s <= t]:
            del self._pending[old]
        ranges = np.array([frame[i] for i in range(len(epuck.FRONT_SIX))])
        left, right = self.net.run(binary_inputs(ranges, self.threshold))
        self.pub.publish(suggestion.make(msg.header.stamp, left, right))


def main(args=None) -> int:
    return run_node(AvoidNode, args)
