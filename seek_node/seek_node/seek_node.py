"""seek_node: camera image in, the seek network's wheel suggestion out.

A thin adapter: the image message becomes an RGB array, the rule is `SeekLayer` (layer.py).
"""
from __future__ import annotations

from rclpy.node import Node
from sensor_msgs.msg import Image, JointState

from epuck_common import qos, suggestion, topics
from epuck_common.cdr import raw_subscription
from epuck_common.node_main import run_node
from epuck_common.conversions import stamp_ns
from epuck_common.params import Params
from epuck_control import learned
from epuck_control.color import DEFAULT_COLOR, DEFAULT_THRESHOLD, color_problem, image_rgb
from epuck_control.networks import packaged
from epuck_control.seek import SeekLayer
from epuck_control.learned import layer_problem


class SeekNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("seek_node", **kwargs)
        params = Params(self)
        kind = params.declare("layer", "report", "which seek layer: report (the report's network over five "
                              "thresholded sectors) or learned (the learned controller's, over eight column "
                              "shares and their trace: epuck_gym.learn)", check=layer_problem)
        path = params.declare("network", packaged("seek"),
                              "trained seek network (5 inputs, 2 outputs); default: the shipped one (with "
                              "layer learned: ann_core/networks/learned/seek.net.yml, 16 inputs)")
        threshold = params.declare("threshold", DEFAULT_THRESHOLD, "relative colour value V (0..255) above "
                                   "which an image sector counts as 1; a change takes effect at the next image",
                                   low=0.0, high=255.0, check=self._threshold_problem, live=self._set_threshold)
        color = params.declare("target_color", DEFAULT_COLOR, "colour to drive to: a name (green, red, blue, "
                               "yellow, cyan, magenta) or 'r,g,b' in 0..1; a change takes effect at the next image",
                               check=lambda text: color_problem(text, self.layer.threshold if hasattr(self, "layer")
                                                                else threshold), live=self._set_color)
        params.done()
        self.learned = kind == "learned"
        if self.learned:
            path = path if path != packaged("seek") else learned.learned_path("seek")
            self.layer = learned.LearnedSeek(learned.load("seek", path), color, threshold)
        else:
            self.layer = SeekLayer.from_file(path, color, threshold)
        self.writer = suggestion.Writer(inhibition=not self.learned)
        self.pub = self.create_publisher(JointState, topics.SEEK_SUGGESTION, qos.RELIABLE,
                                         event_callbacks=qos.no_event_handlers_pub())
        raw_subscription(self, Image, topics.CAMERA_IMAGE, self._on_image, qos.SENSOR_SUBSCRIBE,
                         event_callbacks=qos.no_event_handlers_sub())
        self.get_logger().info(f"network {path}; seeking {color} "
                               f"(V = rgb . {self.layer.weights.round(3).tolist()} > {threshold:g})")

    def _threshold_problem(self, threshold: float) -> str | None:
        # at start the colour's own check sees the threshold; at run time the colour sought must stay visible
        return color_problem(self.layer.target_color, threshold) if hasattr(self, "layer") else None

    def _set_threshold(self, threshold: float) -> None:
        self.layer.threshold = threshold
        self.get_logger().info(f"V > {threshold:g} counts from the next image")

    def _set_color(self, color: str) -> None:
        if color == self.layer.target_color:
            return
        self.layer.set_target(color)
        self.get_logger().info(f"seeking {color} (V = rgb . {self.layer.weights.round(3).tolist()})")

    def _warn(self, text: str) -> None:
        self.get_logger().warn(f"ignoring an image on {topics.CAMERA_IMAGE}: {text}", throttle_duration_sec=2.0)

    def _on_image(self, msg) -> None:
        rgb = image_rgb(msg, self._warn)
        if rgb is None:
            return
        try:
            values = self.layer.suggest(rgb, stamp_ns(msg.header.stamp)) if self.learned else self.layer.suggest_all(rgb)
        except ValueError as err:
            self.get_logger().warn(f"no suggestion for this image: {err}", throttle_duration_sec=2.0)
            return
        self.pub.publish(self.writer.serialized(msg.header.stamp, *values))


def main(args=None) -> int:
    return run_node(SeekNode, args)
