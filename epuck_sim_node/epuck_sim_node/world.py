"""The simulated world: a pymunk space with an arena, blocks and an e-puck.  No ROS here.

One `step()` advances one control period (64 ms by default) in fixed physics sub-steps,
independent of wall time.  The robot is a dynamic disc driven as a differential drive the
way pymunk's tank example drives its tank: a kinematic "control body" is given the
velocity the wheels ask for, and a pivot joint (velocity only, bounded force) and a gear
joint pull the robot along.  So the robot follows its wheels in free space, but pushes
against walls and blocks with a bounded force instead of passing through them.

Everything random - sensor noise, the placement of a generated world - comes from one
numpy Generator seeded with `seed`: the same world file and seed give the same run, bit
for bit.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk

from epuck_common import epuck
from epuck_sim_node import physics
from epuck_sim_node.camera import CameraModel, to_uint8
from epuck_sim_node.odometry import DEFAULT_NOISE as DEFAULT_ODOMETRY_NOISE, ZERO as ZERO_COVARIANCE, as_matrix, noisy_travel, propagate, twist_covariance
from epuck_sim_node.raycast import PolygonCaster
from epuck_sim_node.world_config import Block, WorldConfig, with_seed_layout

# Collision types.  Each robot has a filter category bit of its own, so that its rays see
# everything but its own body (other robots included).
ROBOT, WALL, BLOCK, TARGET = 1, 2, 3, 4
ROBOT_CATEGORY = 0b1                 # the first robot's
RAY_FILTER = pymunk.ShapeFilter(mask=pymunk.ShapeFilter.ALL_MASKS() ^ ROBOT_CATEGORY)


# Seeds are ROS integer parameters: int64.
MAX_SEED = 2**63 - 1
ENGINES = ("reference", "compiled")    # pymunk's and numpy's rays, or compiled.py's
TRAIL_STEP = 0.002                   # m between the trail's points
TRAIL_POINTS = 20_000                # 40 m of driving at TRAIL_STEP, then thinned
ODOMETRY_STREAM = 0x0D0                # the odometry noise's generator: [seed, this, robot index]


def engine_problem(engine: str) -> str | None:
    """Why `engine` is not one (the simulator's parameter, the env's argument), or None."""
    return None if engine in ENGINES else f"must be one of {', '.join(ENGINES)}, got {engine!r}"


_SET_VELOCITY = pymunk.Body.velocity.fset
_SET_ANGULAR_VELOCITY = pymunk.Body.angular_velocity.fset


@dataclass(frozen=True)
class SimSettings:
    control_period: float = epuck.CONTROL_PERIOD      # s per step()
    physics_dt: float = 0.008                          # s per pymunk sub-step (at most): 1 mm at full speed
    ir_noise: bool = True
    camera_noise: bool = True                          # the world file gives its size
    odometry_noise: float = DEFAULT_ODOMETRY_NOISE     # m, k of odometry.py (0: exact wheel odometry)
    engine: str = "compiled"                           # the sensors' rays: ENGINES (compiled.py)


def _wall_box(a, b, half: float, outward: bool) -> list[tuple[float, float]]:
    """Corners (counter-clockwise) of a wall of half-thickness `half` along a -> b.

    A free wall is centred on a -> b and extends by `half` past its ends.  An arena wall
    (`outward`) lies entirely outside the counter-clockwise arena edge a -> b and extends
    by its full thickness past both ends, so that the four walls close the corners.
    """
    (ax, ay), (bx, by) = a, b
    dx, dy = bx - ax, by - ay
    n = math.hypot(dx, dy)
    ux, uy = dx / n, dy / n                  # along the wall
    nx, ny = uy, -ux                         # right of a -> b: outside a ccw arena
    if outward:
        ext, inner, outer = 2 * half, 0.0, 2 * half
    else:
        ext, inner, outer = half, -half, half
    a0 = (ax - ext * ux, ay - ext * uy)
    b0 = (bx + ext * ux, by + ext * uy)
    pts = [(a0[0] + inner * nx, a0[1] + inner * ny), (a0[0] + outer * nx, a0[1] + outer * ny),
           (b0[0] + outer * nx, b0[1] + outer * ny), (b0[0] + inner * nx, b0[1] + inner * ny)]
    return pts


@dataclass(frozen=True)
class IrReading:
    raw: np.ndarray              # (8,) raw values ps0..ps7, 0..4095
    range: np.ndarray            # (8,) float32 m, +inf when nothing is within range (Range's precision)
    true_distance: np.ndarray    # (8,) m, the ray's exact hit distance (inf: none)


@dataclass
class Surface:
    """What a ray or a contact needs to know about a shape."""
    kind: int
    color: np.ndarray        # (3,) 0..1
    height: float            # m
    name: str


class Robot:
    """One e-puck of the world: its body, wheels, odometry, contacts and trail."""

    def __init__(self, world: "World", spec, index: int) -> None:
        self.spec, self.index, self.world = spec, index, world
        x, y, yaw = spec.pose
        r = epuck.BODY_RADIUS
        self.category = 1 << index
        self.ray_filter = pymunk.ShapeFilter(mask=pymunk.ShapeFilter.ALL_MASKS() ^ self.category)
        self.body = pymunk.Body(epuck.BODY_MASS, pymunk.moment_for_circle(epuck.BODY_MASS, 0, r))
        self.body.position = (x, y)
        self.body.angle = yaw
        self.shape = pymunk.Circle(self.body, r)
        self.shape.collision_type = ROBOT
        self.shape.filter = pymunk.ShapeFilter(categories=self.category)
        self.shape.friction = 0.2
        self.surface = Surface(ROBOT, np.asarray(spec.color, dtype=float), epuck.BODY_HEIGHT, spec.name or "robot")
        self.control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.control.position = (x, y)
        self.control.angle = yaw
        pivot = pymunk.PivotJoint(self.control, self.body, (0, 0), (0, 0))
        pivot.max_bias = 0.0               # velocity matching only: no spring toward the control body
        pivot.max_force = 3.0              # N: what the wheels can push with
        gear = pymunk.GearJoint(self.control, self.body, 0.0, 1.0)
        gear.error_bias = 0.0
        gear.max_bias = 20.0               # rad/s to correct a heading error
        gear.max_force = 0.05              # N m
        world.space.add(self.body, self.shape, self.control, pivot, gear)
        self.target_shape = next((s for s, f in world.surfaces.items() if spec.target is not None
                                  and f.name == spec.target), None)
        self.wheels = np.zeros(2)          # commanded (left, right), rad/s
        self.odom = tuple(map(float, spec.pose))   # wheel odometry x, y, yaw
        self.odom_twist = (0.0, 0.0)       # v, omega from the wheels (as measured)
        self._odom_cov = ZERO_COVARIANCE   # of the odometry's x, y, yaw in the odom frame (odometry.py)
        self.odom_twist_cov = (0.0, 0.0, 0.0)      # var v, var omega, cov (this frame's)
        # a stream of its own: the other noise draws are the same with and without it
        self._odom_rng = np.random.default_rng([world.seed, ODOMETRY_STREAM, index])
        self.collisions = 0                # with walls, blocks and other robots
        self.touching: set[pymunk.Shape] = set()
        self.begun: set[pymunk.Shape] = set()
        self.trail: list[tuple[float, float]] = [self.pose[:2]]

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def odom_cov(self) -> np.ndarray:
        """(3, 3) covariance of the odometry's x, y, yaw in the odom frame."""
        return as_matrix(self._odom_cov)

    @property
    def pose(self) -> tuple[float, float, float]:
        x, y = self.body.position
        return float(x), float(y), float(self.body.angle)

    @property
    def velocity(self) -> tuple[float, float, float]:
        """World-frame vx, vy (m/s) and yaw rate (rad/s)."""
        vx, vy = self.body.velocity
        return float(vx), float(vy), float(self.body.angular_velocity)

    def target_distance(self) -> float:
        """Distance (m) from the body edge to the robot's target block; inf without one."""
        if self.target_shape is None:
            return math.inf
        d = self.target_shape.point_query(self.body.position).distance
        return max(0.0, d - epuck.BODY_RADIUS)

    def set_wheel_speeds(self, left: float, right: float) -> None:
        m = epuck.MAX_WHEEL_SPEED
        # min/max, not np.clip (a tenth of the cost for two numbers); NaN stays NaN as in np.clip
        self.wheels = np.array([min(max(float(left), -m), m), min(max(float(right), -m), m)])

    def odometry_pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the wheel odometry as the `odom` topic carries it: REP 105, the odom
        frame starts where the robot started, yaw read back from its quaternion (so a
        controller given this sees, to the bit, what one reading the message sees)."""
        x0, y0, th0 = self.spec.pose
        x, y, th = self.odom
        c, s = math.cos(-th0), math.sin(-th0)
        h = (th - th0) / 2
        return c * (x - x0) - s * (y - y0), s * (x - x0) + c * (y - y0), 2.0 * math.atan2(math.sin(h), math.cos(h))

    def before_step(self) -> None:
        self.twist = epuck.twist_from_wheels(*self.wheels)      # v, omega the wheels drive this frame
        self._touching_before = set(self.touching)
        self.begun.clear()
        self.odom_twist = self.twist
        k = self.world.settings.odometry_noise
        if k > 0.0:
            self._measure(k, self.world.settings.control_period)

    def _measure(self, k: float, period: float) -> None:
        """The frame's wheel travels as the encoders count them, and the covariance grown."""
        r = epuck.WHEEL_RADIUS
        dl, dr = noisy_travel(float(self.wheels[0]) * r * period, float(self.wheels[1]) * r * period, k,
                              self._odom_rng)
        self.odom_twist = ((dr + dl) / (2 * period), (dr - dl) / (epuck.AXLE_LENGTH * period))
        self._odom_cov = propagate(self._odom_cov, self.odom[2] - self.spec.pose[2], dl, dr, k)
        self.odom_twist_cov = twist_covariance(dl, dr, k, period)

    def drive(self, dt: float) -> None:
        """One physics sub-step's drive: the control body moves along the robot's heading
        (a diff drive moves along its own x axis), from the gear joint's target; then the
        odometry integrates the wheels."""
        v, omega = self.twist
        heading = self.control.angle
        # the properties' setters called directly: pymunk's typing mixin wraps every attribute
        # assignment in a Python __setattr__, a microsecond per call, eight sub-steps a frame
        _SET_VELOCITY(self.control, (v * math.cos(heading), v * math.sin(heading)))
        _SET_ANGULAR_VELOCITY(self.control, omega)
        self.integrate_odometry(dt)

    def integrate_odometry(self, dt: float) -> None:
        """The odometry over one sub-step of the wheels' measured twist."""
        x, y, th = self.odom
        v, omega = self.odom_twist          # as measured
        mid = th + omega * dt / 2          # midpoint rule: exact for arcs up to O(dt^3)
        self.odom = (x + v * dt * math.cos(mid), y + v * dt * math.sin(mid), th + omega * dt)

    def after_step(self) -> None:
        # A contact counts once: when it begins in a step without having been there before.
        new = {s for s in self.begun if s not in self._touching_before}
        self.collisions += sum(1 for s in new if self.world.surface(s).kind in (WALL, BLOCK, ROBOT))
        self._extend_trail()

    def _extend_trail(self) -> None:
        """The path driven, for pictures: a point every TRAIL_STEP of driving; past
        TRAIL_POINTS every other point is dropped, so that an hour's run keeps its whole
        path, coarser, in bounded memory."""
        x, y = self.pose[:2]
        last = self.trail[-1]
        if math.hypot(x - last[0], y - last[1]) < TRAIL_STEP:
            return
        self.trail.append((x, y))
        if len(self.trail) > TRAIL_POINTS:
            self.trail = self.trail[::-2][::-1]            # the newest point kept


class World:
    def __init__(self, config: WorldConfig, seed: int = 0, settings: SimSettings = SimSettings()) -> None:
        problem = engine_problem(settings.engine)
        if problem:
            raise ValueError(f"engine {problem}")
        self.seed = seed
        self.settings = settings
        self.rng = np.random.default_rng(seed)
        self.config = with_seed_layout(config, self.rng)
        self.camera = CameraModel()
        self._angles = self.camera.column_angles()
        self._cos_angles = np.cos(self._angles)
        self._camera_reach = math.hypot(self.config.arena_width, self.config.arena_height) + 0.2
        self._floor = np.asarray(self.config.floor_color, dtype=float)
        self._background = np.asarray(self.config.background_color, dtype=float)
        self.substeps = max(1, math.ceil(settings.control_period / settings.physics_dt - 1e-9))
        self.dt = settings.control_period / self.substeps
        self.period_ns = round(settings.control_period * 1e9)
        self.steps = 0
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.damping = 0.02          # floor friction for pushed blocks: keep 2 % of speed per s
        self.surfaces: dict[pymunk.Shape, Surface] = {}        # walls and blocks (polygons)
        self.targets: set[str] = {r.target for r in self.config.robots if r.target is not None}
        self._build_arena()
        self.robots = [Robot(self, spec, i) for i, spec in enumerate(self.config.robots)]
        self._robot_of = {r.shape: r for r in self.robots}
        # The camera's caster: every polygon (walls, blocks), with its colour and height;
        # other robots are added as discs per camera (camera_image).
        polys = list(self.surfaces)
        self._caster = PolygonCaster(polys)
        self._heights = np.array([self.surfaces[p].height for p in polys] + [epuck.BODY_HEIGHT] * len(self.robots))
        self._colors = np.array([self.surfaces[p].color for p in polys] + [r.spec.color for r in self.robots])
        for kind in (WALL, BLOCK, TARGET, ROBOT):
            self.space.on_collision(ROBOT, kind, begin=self._on_begin, separate=self._on_separate)
        self._kernels = None
        if settings.engine == "compiled":
            from epuck_sim_node import compiled     # heavy: numba
            self._kernels = compiled
            self._static, self._moving = _split_static(polys)

    # The first robot's state, as a one-robot world has it.
    body = property(lambda self: self.robots[0].body)
    shape = property(lambda self: self.robots[0].shape)
    control = property(lambda self: self.robots[0].control)
    wheels = property(lambda self: self.robots[0].wheels)
    odom = property(lambda self: self.robots[0].odom)
    odom_twist = property(lambda self: self.robots[0].odom_twist)
    collisions = property(lambda self: self.robots[0].collisions)
    trail = property(lambda self: self.robots[0].trail)
    target_shape = property(lambda self: self.robots[0].target_shape)

    # What a batch of worlds (batch.py) reads to cast and paint for them.
    compiled = property(lambda self: self._kernels is not None)
    camera_reach = property(lambda self: self._camera_reach)      # m: the camera's rays' length
    heights = property(lambda self: self._heights)    # (shapes,) m: the polygons', then the robots'
    colors = property(lambda self: self._colors)      # (shapes, 3) 0..1, in the same order
    cos_angles = property(lambda self: self._cos_angles)          # (52,) of the camera's columns
    column_angles = property(lambda self: self._angles)           # (52,) rad, positive to the left
    backdrop = property(lambda self: np.stack([self._background, self._floor]))   # (2, 3) 0..1

    def surface(self, shape: pymunk.Shape) -> Surface:
        """What a ray hit: a wall, a block or a robot."""
        s = self.surfaces.get(shape)
        return s if s is not None else self._robot_of[shape].surface

    # ---- construction --------------------------------------------------------------
    def _add_surface(self, shape: pymunk.Shape, kind: int, color, height: float, name: str) -> None:
        shape.collision_type = kind
        shape.friction = 0.4
        shape.elasticity = 0.0
        self.surfaces[shape] = Surface(kind, np.asarray(color, dtype=float), height, name)

    def _build_arena(self) -> None:
        c = self.config
        hw, hh, r = c.arena_width / 2, c.arena_height / 2, c.wall_thickness / 2
        static = self.space.static_body
        corners = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
        segments = [(corners[i], corners[(i + 1) % 4], r, c.wall_color) for i in range(4)]
        segments += [((w.x0, w.y0), (w.x1, w.y1), w.thickness / 2, w.color) for w in c.walls]
        for k, (a, b, half, color) in enumerate(segments):
            # The arena walls' inner faces stand exactly on the arena's edge.
            box = _wall_box(a, b, half, outward=k < 4)
            wall = pymunk.Poly(static, box)
            self._add_surface(wall, WALL, color, c.wall_height, f"wall{k}")
            self.space.add(wall)
        for block in c.blocks:
            self._add_block(block)

    def _add_block(self, b: Block) -> None:
        kind = TARGET if b.name in self.targets else BLOCK
        if b.movable:
            body = pymunk.Body(b.mass, pymunk.moment_for_box(b.mass, (b.sx, b.sy)))
        else:
            body = pymunk.Body(body_type=pymunk.Body.STATIC)
        body.position = (b.x, b.y)
        body.angle = b.theta
        shape = pymunk.Poly.create_box(body, (b.sx, b.sy))
        self._add_surface(shape, kind, b.color, b.height, b.name)
        self.space.add(body, shape)

    # ---- contacts ------------------------------------------------------------------
    def _on_begin(self, arbiter: pymunk.Arbiter, space, data) -> None:
        a, b = arbiter.shapes
        for me, other in ((a, b), (b, a)):
            robot = self._robot_of.get(me)
            if robot is not None:
                robot.begun.add(other)
                robot.touching.add(other)

    def _on_separate(self, arbiter: pymunk.Arbiter, space, data) -> None:
        a, b = arbiter.shapes
        for me, other in ((a, b), (b, a)):
            robot = self._robot_of.get(me)
            if robot is not None:
                robot.touching.discard(other)

    # ---- stepping ------------------------------------------------------------------
    def set_wheel_speeds(self, left: float, right: float, robot: int = 0) -> None:
        """Command a robot's wheels (rad/s); clamped to the e-puck's max speed."""
        self.robots[robot].set_wheel_speeds(left, right)

    def step(self) -> None:
        """Advance one control period (every robot)."""
        for r in self.robots:
            r.before_step()
        if self._kernels is not None and physics.direct_ok(self.space):
            physics.substeps(self.space, self.robots, self.substeps, self.dt)
        else:
            for _ in range(self.substeps):
                for r in self.robots:
                    r.drive(self.dt)
                self.space.step(self.dt)
        self.steps += 1
        for r in self.robots:
            r.after_step()

    def _other_robots(self, me: int, origin, angles: np.ndarray, dist: np.ndarray, owner: np.ndarray):
        """The camera's first hits with the other robots' discs taken in: a ray o + t r meets
        a disc (c, R) at t = b - sqrt(b^2 - |o - c|^2 + R^2), b = r . (c - o)."""
        r = np.stack([np.cos(angles), np.sin(angles)], axis=1)           # (n, 2)
        base = len(self.surfaces)
        for k, robot in enumerate(self.robots):
            if k == me:
                continue
            q = np.asarray(robot.body.position) - np.asarray(origin)       # (2,)
            b = r @ q                                                       # (n,)
            disc = b * b - q @ q + epuck.BODY_RADIUS ** 2
            with np.errstate(invalid="ignore"):
                t = np.where(disc >= 0, b - np.sqrt(np.maximum(disc, 0.0)), np.inf)
            t = np.where(t >= 0, t, np.inf)
            nearer = t < dist
            dist = np.where(nearer, t, dist)
            owner = np.where(nearer, base + k, owner)
        return dist, owner

    # ---- time and ground truth ------------------------------------------------------
    @property
    def time_ns(self) -> int:
        return self.steps * self.period_ns

    @property
    def time(self) -> float:
        return self.time_ns * 1e-9

    @property
    def pose(self) -> tuple[float, float, float]:
        return self.robots[0].pose

    @property
    def velocity(self) -> tuple[float, float, float]:
        return self.robots[0].velocity

    def target_distance(self, robot: int = 0) -> float:
        return self.robots[robot].target_distance()

    def target_reached(self, robot: int = 0) -> bool:
        return self.robots[robot].target_distance() <= self.config.reach_distance

    # ---- sensors ------------------------------------------------------------------
    def ir_hits(self, robot: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """(8,) distances (m, inf when nothing within the table's range) and (8,) the red
        component of what each ray hit (for Webots' colour scaling)."""
        if self._kernels is not None:
            return self._ir_hits_compiled(robot)
        r = self.robots[robot]
        dist = np.full(len(epuck.IR_SENSORS), math.inf)
        red = np.ones(len(epuck.IR_SENSORS))
        length = epuck.IR_MAX_RANGE
        for i, (x, y, cos_a, sin_a) in enumerate(self.ir_rays(robot).T.tolist()):
            hit = self.space.segment_query_first((x, y), (x + length * cos_a, y + length * sin_a), 0.0, r.ray_filter)
            if hit is not None:
                dist[i] = hit.alpha * epuck.IR_MAX_RANGE
                red[i] = self.surface(hit.shape).color[0]
        return dist, red

    def ir_rays(self, robot: int = 0) -> np.ndarray:
        """(4, 8) the IR rays' origins x, y and directions x, y (rows contiguous)."""
        return np.ascontiguousarray(ir_rays(np.array([self.robots[robot].pose]))[:, 0, :])

    def _ir_hits_compiled(self, robot: int) -> tuple[np.ndarray, np.ndarray]:
        """ir_hits with compiled.py's rays: the sensors' origins and directions as above."""
        dist, who = self._cast_compiled(*self.ir_rays(robot), epuck.IR_MAX_RANGE, robot, ir=True)
        return dist, self.ir_red(who)

    def ir_red(self, who: np.ndarray) -> np.ndarray:
        """(n,) the red component of the shapes `who` the IR rays hit (1 where none)."""
        return np.where(who >= 0, self._colors[who, 0], 1.0)

    def edges(self) -> tuple["StaticEdges", "MovingEdges"]:
        """What compiled.py casts against: the static polygons' edges and grid, the moving
        ones' edges (re-read once a step)."""
        moving = self._moving
        if moving.caster is not None and moving.step != self.steps:
            moving.caster.refresh()
            moving.step = self.steps
        return self._static, moving

    def _cast_compiled(self, ox, oy, rx, ry, length: float, me: int, ir: bool):
        """(n,) first hits and (n,) their shapes (robots after the polygons) of rays i from
        (ox[i], oy[i]) along (rx[i], ry[i]): the polygons, then the other robots' discs."""
        static, moving = self.edges()
        dist, who = np.empty(len(rx)), np.empty(len(rx), dtype=np.int64)
        self._kernels.grid_hits(ox, oy, rx, ry, length, *static.edges, ir, dist, who, *static.grid)
        self._kernels.merge_moving(ox, oy, rx, ry, length, ir, dist, who, static.ids, *moving.edges(), moving.ids)
        self.other_robot_hits(ox, oy, rx, ry, length, me, ir, dist, who)
        return dist, who

    def other_robot_hits(self, ox, oy, rx, ry, length: float, me: int, ir: bool, dist, who) -> None:
        """The other robots' discs taken into the rays' first hits (in place)."""
        base = len(self.surfaces)
        for k, other in enumerate(self.robots):
            if k != me:
                cx, cy = other.body.position
                self._kernels.disc_hits(ox, oy, rx, ry, length if ir else math.inf, float(cx), float(cy),
                                        epuck.BODY_RADIUS, base + k, ir, dist, who)

    def read_ir(self, robot: int = 0) -> "IrReading":
        """One reading of a robot's eight sensors (one draw of the noise)."""
        return self.ir_reading(*self.ir_hits(robot))

    def ir_reading(self, dist: np.ndarray, red: np.ndarray) -> "IrReading":
        """The reading of rays that hit at `dist` (8,) things of red component `red` (8,)."""
        z = self.rng.standard_normal(dist.shape) if self.settings.ir_noise else np.zeros(dist.shape)
        raw, ranges = ir_readings(dist, red, z, self.config.ir_color_scaling)
        return IrReading(raw=raw, range=ranges, true_distance=dist)

    def camera_rays(self, robot: int = 0) -> tuple[tuple[float, float], np.ndarray]:
        """The camera's origin (x, y) and its columns' ray angles (52,) in the world."""
        origin, angles = camera_rays(np.array([self.robots[robot].pose]), self.camera.x, self._angles)
        return tuple(origin[0].tolist()), angles[0]

    @property
    def camera_noisy(self) -> bool:
        return bool(self.settings.camera_noise and self.config.camera_noise > 0)

    def camera_image(self, robot: int = 0) -> np.ndarray:
        """(39, 52, 3) uint8 RGB image from a robot's camera."""
        origin, angles = self.camera_rays(robot)
        if self._kernels is not None:
            n = len(angles)
            dist, owner = self._cast_compiled(np.full(n, origin[0]), np.full(n, origin[1]), np.cos(angles),
                                              np.sin(angles), self._camera_reach, robot, ir=False)
        else:
            self._caster.refresh()
            dist, owner = self._caster.cast(origin, angles, self._camera_reach)
            if len(self.robots) > 1:
                dist, owner = self._other_robots(robot, origin, angles, dist, owner)
        return self.camera_from_hits(dist, owner)

    def camera_noise_draw(self) -> np.ndarray:
        """One draw of the camera's noise (39, 52, 3), 0..255 units."""
        return self.rng.normal(0.0, self.config.camera_noise, (self.camera.height, self.camera.width, 3))

    def camera_from_hits(self, dist: np.ndarray, owner: np.ndarray, noise: np.ndarray | None = None) -> np.ndarray:
        """The image of camera rays that hit shapes `owner` (52,) at `dist` (52,) (with its
        noise: `noise`, or one draw of it)."""
        # Where nothing was hit (owner -1, dist inf) top and color are whatever index -1
        # gives: the image does not use them there (depth is inf).
        depth, top, color = shade(dist, self._heights[owner], self._colors[owner], self._cos_angles)
        if not self.camera_noisy:
            if self._kernels is not None:
                return self._paint_compiled(depth, top, color)
            return self.camera.render(depth, top, color, self._floor, self._background, as_float=False)
        img = self.camera.render(depth, top, color, self._floor, self._background)
        img *= 255.0
        img += self.camera_noise_draw() if noise is None else noise
        return np.clip(np.rint(img), 0, 255).astype(np.uint8)

    def _paint_compiled(self, depth: np.ndarray, top: np.ndarray, color: np.ndarray) -> np.ndarray:
        row_top, row_bottom = self.camera.rows(depth, top)
        image = np.empty((self.camera.height, self.camera.width, 3), dtype=np.uint8)
        self._kernels.paint(row_top, row_bottom, self.palette(color), image)
        return image

    def palette(self, color: np.ndarray) -> np.ndarray:
        """(2 + 52, 3) uint8: the background, the floor, then each column's colour (52, 3)."""
        return palette(self.backdrop, color)


@dataclass(frozen=True)
class StaticEdges:
    """The static polygons' edges (p, e, owner: indices into ids), their grid, and `ids`
    (S,) their indices among the world's shapes."""
    edges: tuple
    grid: tuple
    ids: np.ndarray


@dataclass
class MovingEdges:
    """The polygons that can move (pushed blocks): their caster (None: none move), `ids`
    their indices among the world's shapes, the step their edges were last read."""
    caster: PolygonCaster | None
    ids: np.ndarray
    step: int = -1

    def edges(self) -> tuple:
        return self.caster.edges() if self.caster is not None else _NO_EDGES


_NO_EDGES = (np.empty((0, 2)), np.empty((0, 2)), np.empty(0, dtype=np.int64))


def _split_static(polys: list[pymunk.Poly]) -> tuple[StaticEdges, MovingEdges]:
    from epuck_sim_node import compiled     # heavy: numba
    fixed = [k for k, p in enumerate(polys) if p.body.body_type == pymunk.Body.STATIC]
    moving = [k for k, p in enumerate(polys) if p.body.body_type != pymunk.Body.STATIC]
    caster = PolygonCaster([polys[k] for k in fixed])
    static = StaticEdges(caster.edges(), compiled.build_grid(*caster.edges()), np.array(fixed, dtype=np.int64))
    return static, MovingEdges(PolygonCaster([polys[k] for k in moving]) if moving else None,
                               np.array(moving, dtype=np.int64))


def ir_readings(dist: np.ndarray, red: np.ndarray, z: np.ndarray, scaling) -> tuple[np.ndarray, np.ndarray]:
    """Raw values and float32 ranges of IR rays that hit at `dist` (..., 8) things of red
    component `red`, the noise's normal draws `z` (0: none), Webots' colour scaling where
    `scaling` (a bool, or (..., 1) of them); for one robot or a batch (batch.py)."""
    d = np.minimum(dist, epuck.IR_MAX_RANGE)
    raw = epuck.ir_raw(d) * np.where(np.logical_and(scaling, np.isfinite(dist)), 0.2 + 0.8 * red, 1.0)
    raw = raw * (1.0 + epuck.ir_noise_fraction(d) * z)
    raw = np.minimum(np.maximum(raw, 0.0), epuck.IR_TABLE_RAW[0])
    # The Webots driver's range: the noisy raw value read back through the table; +inf where
    # nothing is within range (REP 117).  In float32, as sensor_msgs/Range carries it: every
    # consumer sees the same value, in a message or not.
    return raw, np.where(np.isfinite(dist), epuck.ir_distance(raw), math.inf).astype(np.float32)


# The sensors' rays from the robots' poses (N, 3): one numpy expression for one world or a
# batch of them (batch.py), so that a world reads the same numbers in either.
_SENSOR_X = np.array([s.x for s in epuck.IR_SENSORS])
_SENSOR_Y = np.array([s.y for s in epuck.IR_SENSORS])
_SENSOR_HEADING = np.array([s.heading for s in epuck.IR_SENSORS])


def ir_rays(poses: np.ndarray) -> np.ndarray:
    """(4, N, 8): each IR sensor's ray origin x, y and direction x, y of robots at `poses`."""
    x, y, th = poses[:, :1], poses[:, 1:2], poses[:, 2:]
    c, s = np.cos(th), np.sin(th)
    heading = th + _SENSOR_HEADING
    return np.stack([x + c * _SENSOR_X - s * _SENSOR_Y, y + s * _SENSOR_X + c * _SENSOR_Y,
                     np.cos(heading), np.sin(heading)])


def camera_rays(poses: np.ndarray, camera_x: float, column_angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(N, 2) the cameras' origins and (N, 52) their columns' ray angles in the world."""
    th = poses[:, 2:]
    return poses[:, :2] + camera_x * np.hstack([np.cos(th), np.sin(th)]), th + column_angles


def palette(backdrop: np.ndarray, color: np.ndarray) -> np.ndarray:
    """(..., 2 + 52, 3) uint8: the backdrop (..., 2, 3: background, floor), then each
    column's colour (..., 52, 3)."""
    return to_uint8(np.concatenate([backdrop, color], axis=-2))


def shade(dist: np.ndarray, height: np.ndarray, color: np.ndarray, cos_angles: np.ndarray):
    """Each camera column's depth (..., 52) along the optical axis (at least CAMERA_NEAR),
    the height (..., 52) and colour (..., 52, 3) of what it sees, a little darker with
    distance so that faces read as solid objects; of any leading shape (a batch of worlds)."""
    depth = np.maximum(dist * cos_angles, epuck.CAMERA_NEAR)
    return depth, height, color * (1.0 - 0.3 * np.minimum(dist / 1.5, 1.0))[..., None]
