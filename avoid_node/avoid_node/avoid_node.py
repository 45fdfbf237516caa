"""avoid_node: six IR ranges in, the avoidance network's wheel suggestion out.

A thin adapter: the ranges of one frame are joined by stamp (`RangeFrame`), and the rule is
`AvoidanceLayer` (layer.py).
"""
from __future__ import annotations

import math

import numpy as np
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import JointState

from epuck_common import qos, suggestion, topics
from epuck_common.cdr import raw_subscription
from epuck_common.conversions import planar_pose
from epuck_common.node_main import run_node
from epuck_common.params import Params
from epuck_common.range_frame import RangeFrame
from epuck_control import learned
from epuck_control.avoid import INPUTS, AvoidanceLayer
from epuck_control.ir import DEFAULT_THRESHOLD
from epuck_control.networks import packaged
from epuck_control.settings import REFLEX
from epuck_control.sweep import REFLEX_MEMORY, Sweep
from safeio.errors import InputError

ODOM = "odom"                 # the frame's odometry pose, a part of the join beside the six ranges


class AvoidNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("avoid_node", **kwargs)
        params = Params(self)
        kind = params.declare("layer", "report", "which avoidance layer: report (the report's network over "
                              "thresholded IR, with the caution) or learned (the learned controller's, over "
                              "analog IR: epuck_gym.learn)", check=learned.layer_problem)
        path = params.declare("network", packaged("avoidance"),
                              "trained avoidance network (6 inputs, 2 outputs); default: the shipped one "
                              "(with layer learned: ann_core/networks/learned/avoid.net.yml)")
        threshold = params.declare("threshold", DEFAULT_THRESHOLD, "raw IR value above which a sensor counts "
                                   "as 1 (the report's 100, about 0.061 m); a change takes effect at the next frame",
                                   above=0.0, high=4095.0, live=self._set_threshold)
        d = Sweep(memory=REFLEX_MEMORY if REFLEX else 0.0)   # the full controller's (the report's: 0)
        sweep = Sweep(far=params.declare("caution_far", d.far, "m of free way ahead at which the caution "
                                         "starts rising from 0 (the arbiter's safety reflex)", above=0.0, high=1.0),
                      near=params.declare("caution_near", d.near, "m of free way ahead at which the caution "
                                          "is 1 (below caution_far)", low=0.0, high=1.0),
                      margin=params.declare("caution_margin", d.margin, "m added to the body radius: the "
                                            "band that driving straight ahead sweeps", low=0.0, high=0.1),
                      memory=params.declare("caution_memory", d.memory, "s of frames whose ray points the "
                                            "caution remembers, moved by the odom topic (0: none; then "
                                            "odom is not read)", low=0.0, high=10.0))
        params.done()
        problem = sweep.problem()
        if problem:
            raise InputError(problem, file=f"{self.get_name()} parameters", path="caution_near")
        if kind == "learned":
            path = path if path != packaged("avoidance") else learned.learned_path("avoid")
            self.layer = learned.LearnedAvoid(learned.load("avoid", path))
            sweep = Sweep(memory=0.0)              # no caution: every decision the networks'
        else:
            self.layer = AvoidanceLayer.from_file(path, threshold, sweep)
        # a frame: the six ranges of one stamp, and with memory the odometry of that stamp
        self.odom = sweep.memory > 0.0
        self.frames = RangeFrame(self, INPUTS, (ODOM,) if self.odom else (), self._on_frame)
        self.learned = kind == "learned"
        self.writer = suggestion.Writer(caution=not self.learned, out_of_view=not self.learned)
        self.pub = self.create_publisher(JointState, topics.AVOID_SUGGESTION, qos.RELIABLE,
                                         event_callbacks=qos.no_event_handlers_pub())
        if self.odom:
            raw_subscription(self, Odometry, topics.ODOM, self._on_odom, qos.RELIABLE,
                             event_callbacks=qos.no_event_handlers_sub())
        if self.learned:
            self.get_logger().info(f"learned layer: network {path}; inputs {' '.join(INPUTS)} as analog nearness")
        else:
            self.get_logger().info(f"network {path}; inputs {' '.join(INPUTS)} (raw IR > {threshold:g} is 1)"
                                   + (f"; the caution remembers {sweep.memory:g} s of ray points (odom)"
                                      if self.odom else ""))

    def _set_threshold(self, threshold: float) -> None:
        self.layer.threshold = threshold
        self.get_logger().info(f"raw IR > {threshold:g} is 1 from the next frame")

    def _on_odom(self, msg) -> None:
        pose = planar_pose(msg.pose.pose)
        if not all(math.isfinite(v) for v in pose):
            self.get_logger().warn(f"non-finite pose on {topics.ODOM}; frame skipped", throttle_duration_sec=2.0)
            return
        self.frames.offer(msg.header.stamp, ODOM, pose)

    def _on_frame(self, stamp, t: int, ranges: np.ndarray, parts: dict) -> None:
        try:
            left, right = self.layer.suggest(ranges)
            extra = () if self.learned else self.layer.caution.both(ranges, t, parts.get(ODOM))
        except ValueError as err:
            self.get_logger().warn(f"no suggestion for this frame: {err}", throttle_duration_sec=2.0)
            return
        self.pub.publish(self.writer.serialized(stamp, left, right, *extra))


def main(args=None) -> int:
    return run_node(AvoidNode, args)
