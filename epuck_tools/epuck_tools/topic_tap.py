"""Serialized copies of every topic in the graph, as `ros2 bag record -a` takes them.

The recorder and the live view both need "each message of each topic, as bytes, with its
type": a TopicTap finds the topics (again every 0.2 s, so late publishers are caught),
subscribes to each with `raw=True` (no deserialisation), with a QoS that every publisher
matches, and hands (topic, type, bytes) to a callback.
"""
from __future__ import annotations

import importlib
from typing import Callable, Iterable

from rclpy.clock import Clock, ClockType
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

# Topics no user wants in a recording or a view: every node's parameter changes.
SKIP = ("/parameter_events",)
DEPTH = 1000                 # messages each subscription buffers: a recorder must not lose any
DISCOVERY_PERIOD = 0.2       # wall s between looks at the graph


def message_class(type_name: str):
    """'sensor_msgs/msg/Range' -> the Python class (only message packages are imported)."""
    package, kind, name = type_name.split("/")
    if kind != "msg" or not package.replace("_", "").isalnum():
        raise ValueError(f"not a message type: {type_name}")
    return getattr(importlib.import_module(f"{package}.msg"), name)


class TopicTap:
    """Raw subscriptions, on `node`, to every topic (or only `topics`, names relative to the
    node's namespace or absolute).

    on_topic(topic, type_name, publishers_info) -> bool is asked once per new topic (False:
    leave it alone); on_message(topic, type_name, raw_bytes) gets every message.
    """

    def __init__(self, node, on_message: Callable[[str, str, bytes], None],
                 on_topic: Callable[[str, str, list], bool] | None = None,
                 topics: Iterable[str] | None = None) -> None:
        self.node = node
        self.on_message, self.on_topic = on_message, on_topic or (lambda *_: True)
        self.wanted = None if topics is None else {self.resolve(t) for t in topics}
        self.types: dict[str, str] = {}          # topic -> type of every subscription made
        self.subscriptions: dict[str, object] = {}
        self.refused: set[str] = set()
        # A steady timer: the node may be on sim time, and /clock may not be there yet.
        self.timer = node.create_timer(DISCOVERY_PERIOD, self.discover, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def resolve(self, topic: str) -> str:
        if topic.startswith("/"):
            return topic
        ns = self.node.get_namespace().rstrip("/")
        return f"{ns}/{topic}"

    def discover(self) -> None:
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self.subscriptions or topic in self.refused or topic in SKIP:
                continue
            if self.wanted is not None and topic not in self.wanted:
                continue
            publishers = self.node.get_publishers_info_by_topic(topic)
            if not publishers or len(types) != 1:
                continue                          # nobody publishes yet, or types disagree
            type_name = types[0]
            try:
                cls = message_class(type_name)
            except (ValueError, ImportError, AttributeError):
                self.refused.add(topic)
                self.node.get_logger().warn(f"{topic}: type {type_name} is not installed here; not taken")
                continue
            if not self.on_topic(topic, type_name, publishers):
                self.refused.add(topic)
                continue
            self.types[topic] = type_name
            self.subscriptions[topic] = self.node.create_subscription(
                cls, topic, lambda raw, t=topic, n=type_name: self.on_message(t, n, raw),
                matching_qos(publishers), raw=True)

    def ready(self, topics: Iterable[str]) -> bool:
        """True once every one of `topics` is subscribed and matched with its publishers."""
        for t in topics:
            sub = self.subscriptions.get(self.resolve(t))
            if sub is None or sub.get_publisher_count() == 0:
                return False
        return True


def matching_qos(publishers: list) -> QoSProfile:
    """A reader QoS every publisher of the topic is compatible with, as rosbag2 picks it:
    reliable only if all offer reliable, transient local only if all offer it."""
    reliable = all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers)
    latched = all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers)
    return QoSProfile(depth=DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
