"""wander_node: camera image and six IR ranges in, the wander network's suggestion out (layer 3).

A thin adapter: the image and the ranges of one frame are joined by stamp (`RangeFrame`),
the image becomes an RGB array, and the rule is `WanderLayer` (layer.py), its clock the
frame's stamp.
"""
from __future__ import annotations

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import Image, JointState

from epuck_common import qos, suggestion, topics
from epuck_common.cdr import raw_subscription
from epuck_common.node_main import run_node
from epuck_common.params import Params
from epuck_common.range_frame import RangeFrame
from epuck_control.avoid import INPUTS as IR_INPUTS
from epuck_control.color import DEFAULT_COLOR, DEFAULT_THRESHOLD, color_problem, image_rgb
from epuck_control.ir import DEFAULT_THRESHOLD as IR_THRESHOLD
from epuck_control.networks import packaged
from epuck_control.wander import INPUTS, WanderLayer, WanderTiming

IMAGE = "image"               # the frame's camera image, a part of the join beside the six ranges


class WanderNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("wander_node", **kwargs)
        p = Params(self)
        d = WanderTiming()
        path = p.declare("network", packaged("wander"),
                         f"trained wander network ({len(INPUTS)} inputs, 2 outputs); default: the shipped one")
        threshold = p.declare("threshold", DEFAULT_THRESHOLD, "relative colour value V (0..255) above which "
                              "the target is in view; a change takes effect at the next frame", low=0.0, high=255.0,
                              check=self._threshold_problem, live=lambda v: setattr(self.layer, "threshold", v))
        color = p.declare("target_color", DEFAULT_COLOR, "the colour that counts as the target in view (as seek_node's; "
                          "a change takes effect at the next frame)",
                          check=lambda text: color_problem(text, self.layer.threshold if hasattr(self, "layer")
                                                           else threshold), live=self._set_color)
        ir_threshold = p.declare("ir_threshold", IR_THRESHOLD, "raw IR value above which a sensor sees a wall "
                                 "(as avoid_node's threshold); a change takes effect at the next frame",
                                 above=0.0, high=4095.0, live=lambda v: setattr(self.layer, "ir_threshold", v))
        look = p.declare("look_time", d.look, "sim s of turning on the spot each time it looks around "
                         "(1.3: one whole turn at full speed)", above=0.0, high=60.0)
        explore = p.declare("explore_time", d.explore, "sim s of driving on between two looks",
                            low=0.0, high=600.0)
        follow = p.declare("follow_time", d.follow, "sim s a wall seen on one side is followed after the IR "
                           "last saw it (0: only while it is seen)", low=0.0, high=600.0)
        p.done()
        self.layer = WanderLayer.from_file(path, color, threshold, WanderTiming(look, explore, follow), ir_threshold)
        self.frames = RangeFrame(self, IR_INPUTS, (IMAGE,), self._on_frame)
        self.writer = suggestion.Writer()
        self.pub = self.create_publisher(JointState, topics.WANDER_SUGGESTION, qos.RELIABLE,
                                         event_callbacks=qos.no_event_handlers_pub())
        raw_subscription(self, Image, topics.CAMERA_IMAGE, self._on_image, qos.SENSOR_SUBSCRIBE,
                         event_callbacks=qos.no_event_handlers_sub())
        self.get_logger().info(f"network {path}; with {color} out of view, looks around for {look:g} s "
                               f"every {look + explore:g} s and follows a wall for {follow:g} s after it "
                               f"was last seen")

    def _threshold_problem(self, threshold: float) -> str | None:
        # at start the colour's own check sees the threshold; at run time the colour sought must stay visible
        return color_problem(self.layer.target_color, threshold) if hasattr(self, "layer") else None

    def _set_color(self, color: str) -> None:
        if color == self.layer.target_color:
            return
        self.layer.set_target(color)
        self.get_logger().info(f"{color} now counts as the target in view")

    def _warn(self, text: str) -> None:
        self.get_logger().warn(f"ignoring an image on {topics.CAMERA_IMAGE}: {text}", throttle_duration_sec=2.0)

    def _on_image(self, msg) -> None:
        rgb = image_rgb(msg, self._warn)
        if rgb is not None:
            self.frames.offer(msg.header.stamp, IMAGE, rgb)

    def _on_frame(self, stamp, t: int, ranges: np.ndarray, parts: dict) -> None:
        try:
            left, right = self.layer.suggest(t, parts[IMAGE], ranges)
        except ValueError as err:
            self.get_logger().warn(f"no suggestion for this frame: {err}", throttle_duration_sec=2.0)
            return
        self.pub.publish(self.writer.serialized(stamp, left, right))


def main(args=None) -> int:
    return run_node(WanderNode, args)
