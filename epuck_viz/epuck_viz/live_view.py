"""The live view: a Foxglove WebSocket server of the running system (what foxglove_bridge
does on a full ROS install), with foxglove-sdk.

- every ROS topic passed through as it is, cdr with its ros2msg schema (the camera image
  shows in an Image panel, the ranges and commands in a Plot panel);
- `/scene` (foxglove.SceneUpdate): the arena, the blocks, the robot, its IR rays, the trail
  and the target's reach region (see scene.py);
- `/tf` (foxglove.FrameTransforms): world -> odom -> base_link -> ps0..ps7, camera.

It binds 127.0.0.1 unless another address is asked for.  Open it in Foxglove with
"Open connection" -> ws://127.0.0.1:8765, and the layout in docs/foxglove_layout.json.
"""
from __future__ import annotations

import argparse
import math
import sys

import foxglove
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import Range

from epuck_common import topics
from epuck_common.conversions import planar_pose, stamp_ns
from epuck_common.epuck import IR_NAMES
from epuck_common.node_main import run_node
from epuck_common.ros_env import DEFAULT_DOMAIN, keep_dds_local
from epuck_sim_node.world import World
from epuck_sim_node.world_config import load_world
from epuck_tools import bag
from epuck_tools.topic_tap import TopicTap
from epuck_viz.scene import Scene
from safeio.errors import InputError

DEFAULT_PORT = 8765            # foxglove_bridge's
DEFAULT_HOST = "127.0.0.1"
SCENE_PERIOD = 0.1             # wall s between scene and transform updates
SCENE_TOPIC = "/scene"
TF_TOPIC = "/tf"


class LiveView(Node):
    def __init__(self, world, port: int = DEFAULT_PORT, host: str = DEFAULT_HOST, **kwargs) -> None:
        """`world`: the epuck_sim_node World the simulator built (same file and seed)."""
        super().__init__("epuck_live_view", **kwargs)
        self.scene = Scene(world)
        self.store = bag.typestore()
        self.fox = foxglove.Context()
        self.server = foxglove.start_server(name="epuck-ann", host=host, port=port, context=self.fox)
        self.port = self.server.port
        self.scene_channel = foxglove.channels.SceneUpdateChannel(SCENE_TOPIC, context=self.fox)
        self.tf_channel = foxglove.channels.FrameTransformsChannel(TF_TOPIC, context=self.fox)
        self.channels: dict[str, foxglove.Channel] = {}
        self.tap = TopicTap(self, self._on_message, self._on_topic)
        # topic -> (robot, what it is): each robot's topics, under its name in a world of several
        self.routes: dict[str, tuple[int, str, int]] = {}
        for k, robot in enumerate(world.robots):
            prefix = f"{robot.name}/" if robot.name else ""
            self.routes[self.tap.resolve(prefix + topics.SIM_GROUND_TRUTH)] = (k, "truth", 0)
            self.routes[self.tap.resolve(prefix + topics.ODOM)] = (k, "odom", 0)
            for i, n in enumerate(IR_NAMES):
                self.routes[self.tap.resolve(prefix + topics.IR[n])] = (k, "ir", i)
        self._ranges = [[math.inf] * len(IR_NAMES) for _ in world.robots]
        self.create_timer(SCENE_PERIOD, self._publish_scene, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"Foxglove live view on ws://{host}:{self.port} (Open connection in Foxglove)")

    def _on_topic(self, topic: str, type_name: str, publishers: list) -> bool:
        if topic in (SCENE_TOPIC, TF_TOPIC) or type_name not in self.store.types:
            return False
        msgdef, _ = self.store.generate_msgdef(type_name, ros_version=2)
        self.channels[topic] = foxglove.Channel(
            topic, message_encoding="cdr", context=self.fox,
            schema=foxglove.Schema(name=type_name, encoding="ros2msg", data=msgdef.encode()))
        return True

    def _on_message(self, topic: str, type_name: str, raw: bytes) -> None:
        channel = self.channels[topic]
        if channel.has_sinks():
            channel.log(raw)
        route = self.routes.get(topic)
        if route is None:
            return
        robot, kind, i = route
        if kind == "ir":
            self._ranges[robot][i] = deserialize_message(raw, Range).range
            return
        msg = deserialize_message(raw, Odometry)
        pose = planar_pose(msg.pose.pose)
        t = stamp_ns(msg.header.stamp)
        if kind == "truth":
            self.scene.update(t, truth=pose, ranges=self._ranges[robot], robot=robot)
        else:
            self.scene.update(t, odom=pose, robot=robot)

    def _publish_scene(self) -> None:
        if self.scene_channel.has_sinks():
            self.scene_channel.log(self.scene.scene_update())
        if self.tf_channel.has_sinks():
            self.tf_channel.log(self.scene.transforms())

    def destroy_node(self):
        self.server.stop()
        return super().destroy_node()


def build_parser():
    p = argparse.ArgumentParser(prog="python -m epuck_viz.live_view",
                                description="Serve a running system to Foxglove (the launcher's --foxglove, standalone).")
    p.add_argument("--world", help="the world file the simulator runs (default: the packaged default world)")
    p.add_argument("--seed", type=int, default=0, help="the simulator's seed (places a random world's blocks)")
    p.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"WebSocket port (default {DEFAULT_PORT}; 0: any free one)")
    p.add_argument("--host", default=DEFAULT_HOST, help=f"address to bind (default {DEFAULT_HOST}: this machine only)")
    p.add_argument("--namespace", default="", help="the robot's namespace, e.g. /robot1")
    return p


def check_port(port: int, option: str = "--foxglove") -> None:
    if not 0 <= port <= 65535:
        raise InputError(f"a port is 0..65535 (0: any free one), got {port}", file=option)


def start(world_file: str | None, seed: int, port: int, host: str, namespace: str = "", context=None) -> LiveView:
    """A LiveView of the world the simulator builds from (world_file, seed); InputError for
    a bad world or an address that cannot be served."""
    world = World(load_world(world_file), seed=seed)
    try:
        return LiveView(world, port=port, host=host, namespace=namespace or None, context=context)
    except Exception as err:          # foxglove raises its own error types for bind failures
        raise InputError(f"cannot serve the Foxglove live view there: {err}", file=f"ws://{host}:{port}") from None


def main(argv=None) -> int:

    args = build_parser().parse_args(argv)
    try:
        check_port(args.port, "--port")
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    keep_dds_local(DEFAULT_DOMAIN)
    return run_node(lambda: start(args.world, args.seed, args.port, args.host, args.namespace))


if __name__ == "__main__":
    sys.exit(main())
