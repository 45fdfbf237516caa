"""avoid_node: six IR ranges in, the avoidance network's wheel suggestion out.

A thin adapter: the ranges of one frame are joined by stamp (`StampJoin`), and the rule is
`AvoidanceLayer` (layer.py).
"""
from __future__ import annotations

import math

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState, Range

from epuck_common import qos, suggestion, topics
from epuck_common.conversions import stamp_ns
from epuck_common.networks import packaged
from epuck_common.node_main import run_node
from epuck_common.params import Params
from epuck_common.stamp_join import StampJoin
from safeio.errors import InputError

from .layer import INPUTS, AvoidanceLayer
from .preprocess import DEFAULT_THRESHOLD
from .sweep import Sweep


class AvoidNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("avoid_node", **kwargs)
        params = Params(self)
        path = params.declare("network", packaged("avoidance"),
                              "trained avoidance network (6 inputs, 2 outputs); default: the shipped one")
        threshold = params.declare("threshold", DEFAULT_THRESHOLD, "raw IR value above which a sensor counts "
                                   "as 1 (the report's 100, about 0.061 m)", above=0.0, high=4095.0)
        d = Sweep()
        sweep = Sweep(far=params.declare("caution_far", d.far, "m of free way ahead at which the caution "
                                         "starts rising from 0 (the arbiter's safety reflex)", above=0.0, high=1.0),
                      near=params.declare("caution_near", d.near, "m of free way ahead at which the caution "
                                          "is 1 (below caution_far)", low=0.0, high=1.0),
                      margin=params.declare("caution_margin", d.margin, "m added to the body radius: the "
                                            "band that driving straight ahead sweeps", low=0.0, high=0.1))
        params.done()
        problem = sweep.problem()
        if problem:
            raise InputError(problem, file=f"{self.get_name()} parameters", path="caution_near")
        self.layer = AvoidanceLayer.from_file(path, threshold, sweep)
        self.join = StampJoin(parts=len(INPUTS))
        self.pub = self.create_publisher(JointState, topics.AVOID_SUGGESTION, qos.RELIABLE,
                                         event_callbacks=qos.no_event_handlers_pub())
        for i, name in enumerate(INPUTS):
            self.create_subscription(Range, topics.IR[name], lambda m, i=i: self._on_range(i, m),
                                     qos.SENSOR_SUBSCRIBE, event_callbacks=qos.no_event_handlers_sub())
        self.get_logger().info(f"network {path}; inputs {' '.join(INPUTS)} (raw IR > {threshold:g} is 1)")

    def _on_range(self, index: int, msg: Range) -> None:
        if math.isnan(msg.range):
            self.get_logger().warn(f"NaN range on {topics.IR[INPUTS[index]]}; frame skipped",
                                   throttle_duration_sec=2.0)
            return
        t = stamp_ns(msg.header.stamp)
        if not self.join.complete(self.join.add(t, index, msg.range)):
            return
        frame = self.join.take(t)
        try:
            ranges = np.array([frame[i] for i in range(len(INPUTS))])
            left, right = self.layer.suggest(ranges)
            caution = self.layer.caution(ranges)
        except ValueError as err:
            self.get_logger().warn(f"no suggestion for this frame: {err}", throttle_duration_sec=2.0)
            return
        self.pub.publish(suggestion.make(msg.header.stamp, left, right, caution=caution))


def main(args=None) -> int:
    return run_node(AvoidNode, args)
