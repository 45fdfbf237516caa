"""The e-puck's transform tree (REP 105), as plain numbers: no ROS import.

    world -> odom -> base_link -> ps0 .. ps7, camera

`base_link` is the body centre on the floor.  `odom -> base_link` is the wheel odometry
(nav_msgs/Odometry on `odom`); `world -> odom` is what makes `world -> base_link` equal the
simulator's ground truth (`sim/ground_truth`), i.e. the odometry's drift, as a localiser's
`map -> odom` would be.  The sensors' transforms are static, from the e-puck's geometry.

The recorder writes these as tf2_msgs/TFMessage on `/tf` and `/tf_static`; the live view
sends them as Foxglove frame transforms.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from epuck_common import epuck, frames


@dataclass(frozen=True)
class Transform:
    """child's pose in parent's frame: translation (m) and a rotation about z (rad)."""
    parent: str
    child: str
    x: float
    y: float
    z: float
    yaw: float

    @property
    def quaternion(self) -> tuple[float, float, float, float]:
        """(x, y, z, w) of the rotation about z."""
        return 0.0, 0.0, math.sin(self.yaw / 2), math.cos(self.yaw / 2)


def compose(a: tuple[float, float, float], b: tuple[float, float, float]) -> tuple[float, float, float]:
    """Planar poses (x, y, yaw): b expressed in a's frame, returned in a's parent's frame."""
    ax, ay, at = a
    bx, by, bt = b
    c, s = math.cos(at), math.sin(at)
    return ax + c * bx - s * by, ay + s * bx + c * by, _wrap(at + bt)


def inverse(a: tuple[float, float, float]) -> tuple[float, float, float]:
    x, y, t = a
    c, s = math.cos(t), math.sin(t)
    return -c * x - s * y, s * x - c * y, _wrap(-t)


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


def static_transforms(prefix: str = "") -> list[Transform]:
    """base_link -> each IR sensor (its frame is its name) and -> camera; `prefix` is a
    robot's frame prefix in a world with several (`epuck1/`)."""
    base = prefix + frames.BASE_LINK
    out = [Transform(base, prefix + frames.ir(s.name), s.x, s.y, epuck.IR_HEIGHT, float(s.heading))
           for s in epuck.IR_SENSORS]
    cx, cy, cz = epuck.CAMERA_POSITION
    out.append(Transform(base, prefix + frames.CAMERA, cx, cy, cz, 0.0))
    return out


def dynamic_transforms(odom: tuple[float, float, float], truth: tuple[float, float, float],
                       prefix: str = "") -> list[Transform]:
    """world -> odom and odom -> base_link for one frame, from the odometry pose (x, y, yaw
    in `odom`) and the ground-truth pose (in `world`)."""
    world_odom = compose(truth, inverse(odom))
    return [Transform(frames.WORLD, prefix + frames.ODOM, world_odom[0], world_odom[1], 0.0, world_odom[2]),
            Transform(prefix + frames.ODOM, prefix + frames.BASE_LINK, odom[0], odom[1], 0.0, odom[2])]


def frame_prefix(base_link_frame: str) -> str:
    """'epuck1/base_link' -> 'epuck1/'; 'base_link' -> ''."""
    return base_link_frame[: -len(frames.BASE_LINK)] if base_link_frame.endswith(frames.BASE_LINK) else ""
