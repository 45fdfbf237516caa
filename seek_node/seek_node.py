"""seek_node: camera image in, the seek network's wheel suggestion out."""
from __future__ import annotations

from rclpy.node import Node
from sensor_msgs.msg import Image, JointState

from ann_core.errors import AnnInputError
from epuck_common import qos, suggestion, topics
from epuck_common.networks import load_layer_network, packaged
from epuck_common.node_main import run_node
from epuck_common.params import declare

from .preprocess import DEFAULT_THRESHOLD, SECTORS, ImageError, binary_inputs, color_weights, parse_color, to_rgb


class SeekNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("seek_node", **kwargs)
        path = declare(self, "network", packaged("seek"),
                       "trained seek network (5 inputs, 2 outputs); default: the shipped one")
        color = declare(self, "target_color", "green", "colour to drive to: a name (green, red, blue, "
                                                       "yellow, cyan, magenta) or 'r,g,b' in 0..1")
        self.threshold = declare(self, "threshold", DEFAULT_THRESHOLD,
                                 "relative colour value V (0..255) above which an image sector counts as 1")
        try:
            self.weights = color_weights(parse_color(color))
        except ValueError as err:
            raise AnnInputError(str(err), file="parameters", path="target_color") from None
        self.net = load_layer_network(path, SECTORS, 2, "seek")
        self.pub = self.create_publisher(JointState, topics.SEEK_SUGGESTION, qos.COMMAND,
                                         event_callbacks=qos.no_event_handlers_pub())
        self.create_subscription(Image, topics.CAMERA_IMAGE, self._on_image, qos.SENSOR_SUBSCRIBE,
                                 event_callbacks=qos.no_event_handlers_sub())
        self.get_logger().info(f"network {path}; seeking {color} (V = rgb . {self.weights.round(3).tolist()} "
                               f"> {self.threshold:g})")

    def _on_image(self, msg: Image) -> None:
        try:
            rgb = to_rgb(msg.data, msg.width, msg.height, msg.step, msg.encoding)
        except ImageError as err:
            self.get_logger().warn(f"ignoring an image on {topics.CAMERA_IMAGE}: {err}", throttle_duration_sec=2.0)
            return
        left, right = self.net.run(binary_inputs(rgb, self.weights, self.threshold))
        self.pub.publish(suggestion.make(msg.header.stamp, left, right))


def main(args=None) -> int:
    return run_node(SeekNode, args)
