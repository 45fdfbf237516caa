"""Small message helpers shared by the nodes (numbers in, ROS message fields out)."""
from __future__ import annotations

import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Quaternion


def stamp(ns: int) -> Time:
    t = Time()
    t.sec, t.nanosec = divmod(int(ns), 1_000_000_000)
    return t


def stamp_ns(t: Time) -> int:
    return t.sec * 1_000_000_000 + t.nanosec


def yaw_quaternion(yaw: float) -> Quaternion:
    q = Quaternion()
    set_yaw(q, yaw)
    return q


def yaw_zw(yaw: float) -> tuple[float, float]:
    """(z, w) of the quaternion of a rotation about z (x = y = 0)."""
    return math.sin(yaw / 2), math.cos(yaw / 2)


def set_yaw(q: Quaternion, yaw: float) -> None:
    """Write a rotation about z into an existing quaternion (no new message object)."""
    q.x = q.y = 0.0
    q.z, q.w = yaw_zw(yaw)


def quaternion_yaw(q: Quaternion) -> float:
    """The yaw of a rotation about z (the inverse of yaw_quaternion)."""
    return 2.0 * math.atan2(q.z, q.w)


def planar_pose(pose) -> tuple[float, float, float]:
    """(x, y, yaw) of a geometry_msgs/Pose (an Odometry's pose.pose)."""
    return pose.position.x, pose.position.y, quaternion_yaw(pose.orientation)
