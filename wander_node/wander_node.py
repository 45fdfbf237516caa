"""wander_node: camera image in, the wander network's suggestion out (layer 3).

A thin adapter: the image message becomes an RGB array, the rule is `WanderLayer`
(layer.py), its clock the image's stamp.
"""
from __future__ import annotations

from rclpy.node import Node
from sensor_msgs.msg import Image, JointState

from epuck_common import qos, suggestion, topics
from epuck_common.conversions import stamp_ns
from epuck_common.networks import packaged
from epuck_common.node_main import run_node
from epuck_common.params import Params
from seek_node.preprocess import DEFAULT_THRESHOLD, color_problem, image_rgb

from .layer import WanderLayer, WanderTiming


class WanderNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("wander_node", **kwargs)
        p = Params(self)
        d = WanderTiming()
        path = p.declare("network", packaged("wander"),
                         "trained wander network (2 inputs, 2 outputs); default: the shipped one")
        color = p.declare("target_color", "green", "the colour that counts as the target in view (as seek_node's)",
                          check=color_problem)
        threshold = p.declare("threshold", DEFAULT_THRESHOLD, "relative colour value V (0..255) above which "
                              "the target is in view", low=0.0, high=255.0)
        look = p.declare("look_time", d.look, "sim s of turning on the spot each time it looks around",
                         above=0.0, high=60.0)
        explore = p.declare("explore_time", d.explore, "sim s of driving on between two looks",
                            low=0.0, high=600.0)
        p.done()
        self.layer = WanderLayer.from_file(path, color, threshold, WanderTiming(look, explore))
        self.pub = self.create_publisher(JointState, topics.WANDER_SUGGESTION, qos.RELIABLE,
                                         event_callbacks=qos.no_event_handlers_pub())
        self.create_subscription(Image, topics.CAMERA_IMAGE, self._on_image, qos.SENSOR_SUBSCRIBE,
                                 event_callbacks=qos.no_event_handlers_sub())
        self.get_logger().info(f"network {path}; with {color} out of view, looks around for {look:g} s "
                               f"every {look + explore:g} s")

    def _warn(self, text: str) -> None:
        self.get_logger().warn(f"ignoring an image on {topics.CAMERA_IMAGE}: {text}", throttle_duration_sec=2.0)

    def _on_image(self, msg: Image) -> None:
        rgb = image_rgb(msg, self._warn)
        if rgb is None:
            return
        try:
            left, right = self.layer.suggest(stamp_ns(msg.header.stamp), rgb)
        except ValueError as err:
            self.get_logger().warn(f"no suggestion for this image: {err}", throttle_duration_sec=2.0)
            return
        self.pub.publish(suggestion.make(msg.header.stamp, left, right))


def main(args=None) -> int:
    return run_node(WanderNode, args)
