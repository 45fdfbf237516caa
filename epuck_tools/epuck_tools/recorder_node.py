"""The recorder node: every topic into a rosbag2 (MCAP) bag, plus `/tf` and `/tf_static`.

Messages are taken serialized (TopicTap) and written as they came, so the bag holds the
very bytes the nodes sent.  Each is stamped with the time it arrived (as rosbag2 does): on
sim time, the last /clock the recorder took from its own /clock subscription, in the same
queue as every other topic (the node's TimeSource reads /clock with depth 1 and falls
behind a fast simulator); so a command is stamped with the time of the frame it answered.  The transform tree
(epuck_common.tf_tree) is computed from `odom` and `sim/ground_truth`: one `/tf` message per
frame, and `/tf_static` once.  There is no tf2_msgs wheel, so the transforms cannot go out
over DDS; the bag is where ROS tools find them.
"""
from __future__ import annotations

import time
from pathlib import Path
from typing import Iterable

from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock

from epuck_common import tf_tree, topics
from epuck_common.cdr import reader
from epuck_common.conversions import planar_pose, stamp_ns
from epuck_tools import bag
from epuck_tools.topic_tap import TopicTap

# --duration: once the recorder's clock has passed the end, the messages of the last frames
# before it can still be on their way (a recorder behind a fast simulator on a loaded
# machine was seen three frames behind its clock); for this many wall seconds more the
# messages stamped at or before the end are still written, and nothing later.
DRAIN_S = 0.3


class Recorder(Node):
    def __init__(self, path: str | Path, topic_names: Iterable[str] | None = None,
                 duration: float | None = None, sim_time: bool = True, **kwargs) -> None:
        super().__init__("epuck_recorder", **kwargs)
        self.sim_time = sim_time
        self.clock_ns = 0                        # the last /clock taken (sim time)
        self.bag = bag.BagWriter(path)           # raises InputError for a bad folder
        self.duration_ns = None if duration is None else int(duration * 1e9)
        self.first_ns: int | None = None
        self.end_ns: int | None = None           # --duration: the clock passed this
        self._drain_until: float | None = None   # wall time the recorder stops, once ended
        self._seen: set[str] = set()
        self.tap = TopicTap(self, self._on_message, self._on_topic, topic_names)
        # per robot (its topic prefix: "" or "/epuck1"): the newest odometry and truth poses
        self._poses: dict[tuple[str, str], tuple[int, tuple[float, float, float]]] = {}
        self._last_tf_ns: dict[str, int] = {}
        self._frame_prefix: dict[str, str] = {}
        self._closed = False
        self.get_logger().info(f"recording to {self.bag.path} "
                               f"({'all topics' if topic_names is None else ', '.join(sorted(self.tap.wanted))})")

    def _on_topic(self, topic: str, type_name: str, publishers: list) -> bool:
        offered = [bag.qos(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE,
                           p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL, p.qos_profile.depth or 10)
                   for p in publishers]
        if not self.bag.add_topic(topic, type_name, offered):
            self.get_logger().warn(f"{topic}: no definition of {type_name} to write into the bag; not recorded")
            return False
        self.get_logger().info(f"recording {topic} [{type_name}]")
        return True

    @property
    def finished(self) -> bool:
        """run_node stops when True: DRAIN_S after the clock passed --duration."""
        return self._drain_until is not None and time.monotonic() >= self._drain_until

    def _on_message(self, topic: str, type_name: str, raw: bytes) -> None:
        if self._closed:
            return
        if topic == topics.CLOCK and self.sim_time:
            self.clock_ns = stamp_ns(deserialize_message(raw, Clock).clock)
        now = self.clock_ns if self.sim_time else self.get_clock().now().nanoseconds
        if self.end_ns is not None and not self._before_end(type_name, raw):
            return
        if self.first_ns is None:
            # --duration counts from the first message, or, with topics named, from when
            # every one of them has delivered one
            self._seen.add(topic)
            if self.tap.wanted is None or self._seen >= self.tap.wanted:
                self.first_ns = now
        self.bag.write(topic, now, raw)
        for kind in (topics.ODOM, topics.SIM_GROUND_TRUTH):
            if topic.endswith("/" + kind):
                self._pose(topic[: -len(kind) - 1], kind, raw)
        if (self.end_ns is None and self.duration_ns is not None and self.first_ns is not None
                and now - self.first_ns >= self.duration_ns):
            self.end_ns = self.first_ns + self.duration_ns
            # (on wall time the stamps are the simulator's, not the recorder's clock: no drain)
            self._drain_until = time.monotonic() + (DRAIN_S if self.sim_time else 0.0)

    def _before_end(self, type_name: str, raw: bytes) -> bool:
        """After the end: a message stamped at or before it (one of the last frames, still on
        its way when the clock passed the end) is written; one without a stamp is not."""
        try:
            header = getattr(reader(type_name)(raw), "header", None)
        except ValueError:
            return False
        return header is not None and stamp_ns(header.stamp) <= self.end_ns

    def _pose(self, robot: str, kind: str, raw: bytes) -> None:
        """Pair a robot's odometry and ground truth of one frame into that frame's /tf."""
        msg = deserialize_message(raw, Odometry)
        t = stamp_ns(msg.header.stamp)
        self._poses[robot, kind] = (t, planar_pose(msg.pose.pose))
        if kind == topics.ODOM:
            # the frame ids the simulator gave the robot: 'epuck1/base_link' in a world of several
            self._frame_prefix[robot] = tf_tree.frame_prefix(msg.child_frame_id)
        odom, truth = self._poses.get((robot, topics.ODOM)), self._poses.get((robot, topics.SIM_GROUND_TRUTH))
        last = self._last_tf_ns.get(robot, -1)
        if odom is None or truth is None or odom[0] != truth[0] or t <= last:
            return                               # the other half not there yet, or a frame sent again
        prefix = self._frame_prefix.get(robot, "")
        if last < 0:
            self.bag.write_tf(t, tf_tree.static_transforms(prefix), static=True)
        self._last_tf_ns[robot] = t
        self.bag.write_tf(t, tf_tree.dynamic_transforms(odom[1], truth[1], prefix))

    def ready(self, topic_names: Iterable[str]) -> bool:
        """Every one of `topic_names` subscribed and matched with its publishers."""
        return self.tap.ready(topic_names)

    def heard(self, topic_names: Iterable[str]) -> bool:
        """A message of every one of `topic_names` written (a match seen from this side does
        not yet mean the publisher sends here)."""
        return all(self.bag.counts.get(self.tap.resolve(t), 0) > 0 for t in topic_names)

    def close(self) -> Path | None:
        """Finish the bag; returns its folder (None if it was closed before)."""
        if self._closed:
            return None
        self._closed = True
        counts = self.bag.counts
        path = self.bag.close()
        self.get_logger().info(f"wrote {sum(counts.values())} messages on {len(counts)} topics to {path}")
        return path

    def destroy_node(self):
        self.close()
        return super().destroy_node()
