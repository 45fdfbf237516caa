"""The live view's 3-D scene and transforms, as Foxglove messages (no ROS import).

Entities (foxglove.SceneUpdate on `/scene`):
  arena   in `world`:     the walls (grey boxes) and the blocks, in their colours and heights
  reach   in `world`:     where the robot's centre reaches the target (the target block grown
                          by the body radius and the reach distance), a green outline
  trail   in `world`:     the path driven so far (ground truth)
  robot   in `base_link`: the body (a cylinder of the e-puck's size) and its heading
  ir      in `base_link`: one ray per IR sensor, as long as its reading, red when near,
                          pale green when it sees nothing

The robot and its rays are drawn in `base_link`, so they follow the transform tree
(`/tf`: world -> odom -> base_link and the static sensor frames, epuck_common.tf_tree).
"""
from __future__ import annotations

import math

import foxglove.messages as fm
import numpy as np

from epuck_common import epuck, frames, tf_tree
from epuck_sim_node.geometry import grown, shape_corners
from epuck_sim_node.world import TARGET, WALL, World

TRAIL_STEP = 0.005           # m between two trail points
TRAIL_POINTS = 20_000        # at most (100 m of trail)


def _time(t_ns: int) -> fm.Timestamp:
    sec, nsec = divmod(int(t_ns), 1_000_000_000)
    return fm.Timestamp(sec, nsec)


def _pose(x: float = 0.0, y: float = 0.0, z: float = 0.0, yaw: float = 0.0) -> fm.Pose:
    return fm.Pose(position=fm.Vector3(x=x, y=y, z=z),
                   orientation=fm.Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)))


def _color(rgb, a: float = 1.0) -> fm.Color:
    r, g, b = (float(c) for c in rgb)
    return fm.Color(r=r, g=g, b=b, a=a)


def ir_color(distance: float) -> tuple[float, float, float, float]:
    """Red at contact, yellow half-way, pale green when nothing is within range."""
    if not math.isfinite(distance):
        return 0.3, 0.8, 0.3, 0.35
    f = min(max(distance / epuck.IR_MAX_RANGE, 0.0), 1.0)
    return 1.0, f, 0.0, 0.9


class RobotState:
    """What the scene knows of one robot: from its ground truth, odometry and IR."""

    def __init__(self, robot) -> None:
        self.name = robot.name
        self.prefix = f"{robot.name}/" if robot.name else ""       # its frame ids' prefix
        self.pose = tuple(map(float, robot.spec.pose))
        self.odom = (0.0, 0.0, 0.0)
        self.ranges = np.full(len(epuck.IR_NAMES), np.inf)
        self.trail: list[tuple[float, float]] = []
        self.color = robot.spec.color if robot.name else (0.25, 0.25, 0.3)


class Scene:
    """The scene of one world; update() with each robot's ground-truth pose, odometry and
    IR reading.  In a world of several robots the robots' entities are named after them
    (`epuck1/robot`, `epuck1/ir`, `epuck1/trail`) and drawn in their prefixed frames."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.robots = [RobotState(r) for r in world.robots]
        self.t_ns = 0
        self._arena = self._arena_entities()

    @property
    def trail(self) -> list[tuple[float, float]]:
        return self.robots[0].trail

    def _arena_entities(self) -> list[fm.SceneEntity]:
        cubes, reach = [], []
        for shape, surface in self.world.surfaces.items():
            corners = shape_corners(shape)                         # (4, 2) box corners in world
            centre = corners.mean(axis=0)
            edge0, edge1 = corners[1] - corners[0], corners[2] - corners[1]
            yaw = math.atan2(edge0[1], edge0[0])
            size = fm.Vector3(x=float(np.hypot(*edge0)), y=float(np.hypot(*edge1)), z=surface.height)
            cubes.append(fm.CubePrimitive(pose=_pose(float(centre[0]), float(centre[1]), surface.height / 2, yaw),
                                          size=size, color=_color(surface.color, 0.9 if surface.kind != WALL else 0.6)))
            if surface.kind == TARGET:
                outline = grown(corners, epuck.BODY_RADIUS + self.world.config.reach_distance)
                reach.append(fm.LinePrimitive(type=fm.LinePrimitiveLineType.LineLoop, thickness=0.004,
                                              points=[fm.Point3(x=float(x), y=float(y), z=0.001) for x, y in outline],
                                              color=_color((0.0, 0.6, 0.0))))
        out = [fm.SceneEntity(frame_id=frames.WORLD, id="arena", cubes=cubes)]
        if reach:
            out.append(fm.SceneEntity(frame_id=frames.WORLD, id="reach", lines=reach))
        return out

    def update(self, t_ns: int, truth: tuple[float, float, float] | None = None,
               odom: tuple[float, float, float] | None = None, ranges=None, robot: int = 0) -> None:
        r = self.robots[robot]
        self.t_ns = max(self.t_ns, int(t_ns))
        if truth is not None:
            r.pose = truth
            x, y = truth[0], truth[1]
            if not r.trail or math.hypot(x - r.trail[-1][0], y - r.trail[-1][1]) >= TRAIL_STEP:
                r.trail.append((x, y))
                del r.trail[:-TRAIL_POINTS]
        if odom is not None:
            r.odom = odom
        if ranges is not None:
            r.ranges = np.asarray(ranges, dtype=float)

    def scene_update(self) -> fm.SceneUpdate:
        stamp = _time(self.t_ns)
        entities = list(self._arena)                # static: the same objects every time
        for r in self.robots:
            entities += self._robot_entities(r, stamp)
        return fm.SceneUpdate(entities=entities)

    def _robot_entities(self, r: RobotState, stamp) -> list[fm.SceneEntity]:
        name = r.name + "/" if r.name else ""
        trail = [fm.Point3(x=x, y=y, z=0.002) for x, y in r.trail]
        out = [fm.SceneEntity(timestamp=stamp, frame_id=frames.WORLD, id=name + "trail", lines=[
            fm.LinePrimitive(type=fm.LinePrimitiveLineType.LineStrip, thickness=0.003, points=trail,
                             color=_color((0.85, 0.2, 0.6)))] if len(trail) > 1 else None)]
        body = fm.CylinderPrimitive(pose=_pose(z=epuck.BODY_HEIGHT / 2),
                                    size=fm.Vector3(x=2 * epuck.BODY_RADIUS, y=2 * epuck.BODY_RADIUS, z=epuck.BODY_HEIGHT),
                                    bottom_scale=1.0, top_scale=1.0, color=_color(r.color, 0.8))
        heading = fm.ArrowPrimitive(pose=_pose(z=epuck.BODY_HEIGHT + 0.002), shaft_length=0.03, shaft_diameter=0.006,
                                    head_length=0.015, head_diameter=0.014, color=_color((1.0, 1.0, 1.0)))
        base = r.prefix + frames.BASE_LINK
        out.append(fm.SceneEntity(timestamp=stamp, frame_id=base, id=name + "robot", frame_locked=True,
                                  cylinders=[body], arrows=[heading]))
        rays = []
        for sensor, distance in zip(epuck.IR_SENSORS, r.ranges):
            length = float(distance) if math.isfinite(distance) else epuck.IR_MAX_RANGE
            c, s = math.cos(sensor.heading), math.sin(sensor.heading)
            a = fm.Point3(x=sensor.x, y=sensor.y, z=epuck.IR_HEIGHT)
            b = fm.Point3(x=sensor.x + c * length, y=sensor.y + s * length, z=epuck.IR_HEIGHT)
            cr, cg, cb, ca = ir_color(float(distance))
            rays.append(fm.LinePrimitive(type=fm.LinePrimitiveLineType.LineList, thickness=0.003, points=[a, b],
                                         color=fm.Color(r=cr, g=cg, b=cb, a=ca)))
        out.append(fm.SceneEntity(timestamp=stamp, frame_id=base, id=name + "ir", frame_locked=True, lines=rays))
        return out

    def transforms(self) -> fm.FrameTransforms:
        """world -> odom -> base_link of every robot now, and the static sensor frames."""
        stamp = _time(self.t_ns)
        out = []
        for r in self.robots:
            for tr in tf_tree.dynamic_transforms(r.odom, r.pose, r.prefix) + tf_tree.static_transforms(r.prefix):
                qx, qy, qz, qw = tr.quaternion
                out.append(fm.FrameTransform(timestamp=stamp, parent_frame_id=tr.parent, child_frame_id=tr.child,
                                             translation=fm.Vector3(x=tr.x, y=tr.y, z=tr.z),
                                             rotation=fm.Quaternion(x=qx, y=qy, z=qz, w=qw)))
        return fm.FrameTransforms(transforms=out)
