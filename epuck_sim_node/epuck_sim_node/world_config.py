"""World files: the arena, its blocks and the robot's start, in YAML.

    arena: {width: 1.0, height: 1.0, wall_thickness: 0.02, wall_height: 0.1, wall_color: gray}
    floor_color: [0.85, 0.85, 0.8]        # what the camera sees below objects
    background_color: [0.55, 0.7, 0.9]    # ... and above them
    walls:                                # extra walls inside the arena
      - {from: [0.0, -0.5], to: [0.0, 0.0], thickness: 0.02, color: gray}
    blocks:
      - {name: green, pose: [0.3, 0.25, 0.0], size: [0.08, 0.08], color: green,
         movable: false, height: 0.05, mass: 0.2}
    robot: {pose: [-0.35, -0.3, 0.0]}     # x, y (m, arena centre is 0, 0), yaw (rad)
    target: green                         # the name of the block to drive to
    reach_distance: 0.03                  # reached when the body edge is this close
    camera_noise: 0.0                     # pixel noise std, in 0..255 units
    ir_color_scaling: false               # Webots: IR response times 0.2 + 0.8 * red
    random: {blocks: 6, seed: 3}          # optional: place N blocks and the robot at random
    robots:                               # optional: several e-pucks (instead of robot/target)
      - {name: epuck1, pose: [-0.3, -0.3, 0.0], color: gray, target: green}
      - {name: epuck2, pose: [0.3, -0.3, 3.14], color: [0.3, 0.3, 0.6], target: red}

Colours are a name (`green`, `red`, ...) or [r, g, b] in 0..1.  With `random`, the listed
blocks are kept where they are, N more blocks of non-target colours are added, the target
(if it is not among the listed blocks) is added in the target colour, and the robot's start
is drawn too, all without overlaps; `seed` fixes the layout (without it, the simulator's
seed does).

With `robots:`, each robot has a name (its ROS namespace), a start pose, a body colour and
a target block (by name; its colour is what the robot seeks).  `random: {robots: N}` places
N robots named epuck1..epuckN, each with a target block of its own colour.  A world without
either has one robot, named "" (no namespace), at `robot.pose` with `target`.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from epuck_common.epuck import BODY_RADIUS
from safeio import fields as F
from safeio.errors import InputError, did_you_mean
from safeio.yamlfile import Source, read_yaml

InputError = InputError

COLORS = {
    "red": (0.9, 0.1, 0.1), "green": (0.1, 0.8, 0.1), "blue": (0.1, 0.2, 0.9),
    "yellow": (0.95, 0.85, 0.1), "orange": (1.0, 0.5, 0.0), "purple": (0.55, 0.15, 0.7),
    "cyan": (0.1, 0.8, 0.85), "magenta": (0.85, 0.1, 0.7), "white": (0.95, 0.95, 0.95),
    "gray": (0.6, 0.6, 0.6), "grey": (0.6, 0.6, 0.6), "black": (0.1, 0.1, 0.1),
    "brown": (0.5, 0.3, 0.1),
}
Color = tuple[float, float, float]


@dataclass(frozen=True)
class Block:
    name: str
    x: float
    y: float
    theta: float
    sx: float                 # m, along the block's own x
    sy: float
    color: Color
    movable: bool = False
    height: float = 0.05
    mass: float = 0.2


@dataclass(frozen=True)
class Wall:
    x0: float
    y0: float
    x1: float
    y1: float
    thickness: float
    color: Color


@dataclass(frozen=True)
class RobotSpec:
    name: str                                   # "" for the one robot of a world without robots:
    pose: tuple[float, float, float]
    color: Color = (0.25, 0.25, 0.3)
    target: str | None = None                   # the name of its target block


@dataclass(frozen=True)
class RandomSpec:
    blocks: int
    seed: int | None
    robots: int = 0


@dataclass(frozen=True)
class WorldConfig:
    file: str
    arena_width: float = 1.0
    arena_height: float = 1.0
    wall_thickness: float = 0.02
    wall_height: float = 0.1
    wall_color: Color = COLORS["gray"]
    floor_color: Color = (0.85, 0.85, 0.8)
    background_color: Color = (0.55, 0.7, 0.9)
    walls: tuple[Wall, ...] = ()
    blocks: tuple[Block, ...] = ()
    robot_pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    target: str | None = None
    reach_distance: float = 0.03
    camera_noise: float = 0.0
    ir_color_scaling: bool = False
    random: RandomSpec | None = None
    robot_specs: tuple[RobotSpec, ...] = ()     # from robots:; empty: one robot from robot/target

    def block(self, name: str) -> Block | None:
        return next((b for b in self.blocks if b.name == name), None)

    @property
    def robots(self) -> tuple[RobotSpec, ...]:
        """Every robot of the world (one, named "", without a robots: list)."""
        return self.robot_specs or (RobotSpec("", self.robot_pose, target=self.target),)

    @property
    def multi_robot(self) -> bool:
        return bool(self.robot_specs)


# Robots in one world: each has a collision category bit of its own (pymunk has 32).
MAX_ROBOTS = 32
ROBOT_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
# Colours that seek_node can seek by name: targets of generated robots, in this order.
ROBOT_TARGETS = ("green", "red", "blue", "yellow", "cyan", "magenta")
NEUTRAL = ("white", "black", "gray", "brown")      # colours none of those reads as


def color_name(rgb: Color) -> str | None:
    """The name of a colour given by name in a world file (the first of equal ones)."""
    return next((name for name, c in COLORS.items() if tuple(c) == tuple(rgb)), None)


TOP_KEYS = ("arena", "floor_color", "background_color", "walls", "blocks", "robot", "target",
            "reach_distance", "camera_noise", "ir_color_scaling", "random", "robots")


def default_world_path() -> Path:
    return Path(str(resources.files("epuck_sim_node").joinpath("worlds", "default.yml")))


# Bounds of a world file, each refused with one line naming the field.
MAX_ARENA_SIDE = 20.0          # m
MAX_BLOCKS = 1000              # listed plus random.blocks
MAX_WALLS = 500
MAX_OBJECT_HEIGHT = 10.0       # m, blocks and walls
MAX_MASS = 1000.0              # kg
MAX_CAMERA_NOISE = 255.0
MAX_WORLD_VALUES = 50_000      # YAML values in one world file (500 blocks and 500 walls need ~16 000)


def load_world(path: str | Path | None = None) -> WorldConfig:
    """Read a world file (the packaged default world when path is None or '')."""
    return parse_world(read_yaml(path or default_world_path(), max_nodes=MAX_WORLD_VALUES))


def _positive(src: Source, path: str, value: Any, most: float | None = None) -> float:
    x = F.number(src, path, value)
    if x <= 0:
        raise src.error(path, f"must be positive, got {value}")
    if most is not None and x > most:
        raise src.error(path, f"must be at most {most:g}, got {value}")
    return x


def _color(src: Source, path: str, value: Any) -> Color:
    if isinstance(value, str):
        if value not in COLORS:
            raise src.error(path, f"unknown colour '{value}'{did_you_mean(value, COLORS)}; "
                                  f"give a name or [r, g, b] in 0..1")
        return COLORS[value]
    if not isinstance(value, list) or len(value) != 3:
        raise src.error(path, "expected a colour name or [r, g, b] in 0..1")
    rgb = tuple(F.number(src, f"{path}.{i}", v) for i, v in enumerate(value))
    if not all(0.0 <= c <= 1.0 for c in rgb):
        raise src.error(path, f"colour components must be in 0..1, got {value}")
    return rgb  # type: ignore[return-value]


def _vector(src: Source, path: str, value: Any, n: int, what: str) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != n:
        raise src.error(path, f"expected {what}")
    return tuple(F.number(src, f"{path}.{i}", v) for i, v in enumerate(value))


def parse_world(src: Source) -> WorldConfig:
    if src.data is None:
        raise src.error("", "the file is empty")
    top = F.mapping(src, "", src.data)
    F.check_keys(src, "", top, TOP_KEYS)
    kw: dict[str, Any] = {"file": src.file, **_arena(src, top)}
    kw["walls"] = _walls(src, top)
    kw["blocks"] = _blocks(src, top)
    kw.update(_robot_and_more(src, top))
    if top.get("random") is not None:
        kw["random"] = _random(src, top, len(kw["blocks"]))
    if top.get("robots") is not None:
        if "robot" in top or "target" in top:
            raise src.error("robots", "with robots: each robot has its pose and target; leave out robot: and target:")
        kw["robot_specs"] = _robots(src, top["robots"])
    cfg = WorldConfig(**kw)
    _check_geometry(src, cfg)
    return cfg


def _arena(src: Source, top: dict) -> dict[str, Any]:
    """The arena's sides, walls and colours, as WorldConfig's keywords."""
    kw: dict[str, Any] = {}
    if "arena" in top:
        arena = F.mapping(src, "arena", top["arena"])
        F.check_keys(src, "arena", arena, ("width", "height", "wall_thickness", "wall_height", "wall_color"))
        for key, field, most in (("width", "arena_width", MAX_ARENA_SIDE), ("height", "arena_height", MAX_ARENA_SIDE),
                                 ("wall_thickness", "wall_thickness", 1.0),
                                 ("wall_height", "wall_height", MAX_OBJECT_HEIGHT)):
            if key in arena:
                kw[field] = _positive(src, f"arena.{key}", arena[key], most)
        if "wall_color" in arena:
            kw["wall_color"] = _color(src, "arena.wall_color", arena["wall_color"])
    for key in ("floor_color", "background_color"):
        if key in top:
            kw[key] = _color(src, key, top[key])
    return kw


def _walls(src: Source, top: dict) -> tuple[Wall, ...]:
    walls = []
    for i, raw in enumerate(_list(src, "walls", top.get("walls"), MAX_WALLS)):
        p = f"walls.{i}"
        w = F.mapping(src, p, raw)
        F.check_keys(src, p, w, ("from", "to", "thickness", "color"))
        for key in ("from", "to"):
            if key not in w:
                raise src.error(f"{p}.{key}", f"missing '{key}' ([x, y])")
        a = _vector(src, f"{p}.from", w["from"], 2, "[x, y]")
        b = _vector(src, f"{p}.to", w["to"], 2, "[x, y]")
        if np.hypot(b[0] - a[0], b[1] - a[1]) < 1e-6:
            raise src.error(f"{p}.to", "the wall has no length: 'from' and 'to' are the same point")
        walls.append(Wall(a[0], a[1], b[0], b[1],
                          _positive(src, f"{p}.thickness", w.get("thickness", 0.02), 1.0),
                          _color(src, f"{p}.color", w.get("color", "gray"))))
    return tuple(walls)


def _blocks(src: Source, top: dict) -> tuple[Block, ...]:
    blocks: list[Block] = []
    names: set[str] = set()
    for i, raw in enumerate(_list(src, "blocks", top.get("blocks"), MAX_BLOCKS)):
        p = f"blocks.{i}"
        b = F.mapping(src, p, raw)
        F.check_keys(src, p, b, ("name", "pose", "size", "color", "movable", "height", "mass"))
        name = F.text(src, f"{p}.name", b.get("name", f"block{i}"))
        if name in names:
            raise src.error(f"{p}.name", f"two blocks are named '{name}'")
        names.add(name)
        if "pose" not in b:
            raise src.error(f"{p}.pose", "missing 'pose' ([x, y] or [x, y, yaw])")
        pose = b["pose"]
        if isinstance(pose, list) and len(pose) == 2:
            pose = [*pose, 0.0]
        x, y, th = _vector(src, f"{p}.pose", pose, 3, "[x, y] or [x, y, yaw]")
        sx, sy = _vector(src, f"{p}.size", b.get("size", [0.08, 0.08]), 2, "[size_x, size_y]")
        for j, s in enumerate((sx, sy)):
            if not 0 < s <= MAX_ARENA_SIDE:
                raise src.error(f"{p}.size.{j}", f"must be positive and at most {MAX_ARENA_SIDE:g} m, got {s}")
        blocks.append(Block(name, x, y, th, sx, sy, _color(src, f"{p}.color", b.get("color", "red")),
                            F.boolean(src, f"{p}.movable", b.get("movable", False)),
                            _positive(src, f"{p}.height", b.get("height", 0.05), MAX_OBJECT_HEIGHT),
                            _positive(src, f"{p}.mass", b.get("mass", 0.2), MAX_MASS)))
    return tuple(blocks)


def _robot_and_more(src: Source, top: dict) -> dict[str, Any]:
    """The one robot's pose and target, the reach distance, the sensors' noise and scaling."""
    kw: dict[str, Any] = {}
    if "robot" in top:
        r = F.mapping(src, "robot", top["robot"])
        F.check_keys(src, "robot", r, ("pose",))
        pose = r.get("pose", [0.0, 0.0, 0.0])
        if isinstance(pose, list) and len(pose) == 2:
            pose = [*pose, 0.0]
        kw["robot_pose"] = _vector(src, "robot.pose", pose, 3, "[x, y] or [x, y, yaw]")
    if "target" in top and top["target"] is not None:
        kw["target"] = F.text(src, "target", top["target"])
    if "reach_distance" in top:
        kw["reach_distance"] = _positive(src, "reach_distance", top["reach_distance"], 1.0)
    if "camera_noise" in top:
        kw["camera_noise"] = F.number(src, "camera_noise", top["camera_noise"])
        if not 0 <= kw["camera_noise"] <= MAX_CAMERA_NOISE:
            raise src.error("camera_noise", f"must be in 0..{MAX_CAMERA_NOISE:g}, got {kw['camera_noise']}")
    if "ir_color_scaling" in top:
        kw["ir_color_scaling"] = F.boolean(src, "ir_color_scaling", top["ir_color_scaling"])
    return kw


def _random(src: Source, top: dict, listed: int) -> RandomSpec:
    """random: the blocks and robots placed from a seed (`listed` blocks given already)."""
    r = F.mapping(src, "random", top["random"])
    F.check_keys(src, "random", r, ("blocks", "seed", "robots"))
    seed = r.get("seed")
    n = F.positive_int(src, "random.blocks", r.get("blocks", 5), minimum=0)
    if n + listed > MAX_BLOCKS:
        raise src.error("random.blocks", f"at most {MAX_BLOCKS} blocks in all, got {listed} + {n}")
    k = F.positive_int(src, "random.robots", r.get("robots", 0), minimum=0)
    if k > MAX_ROBOTS:
        raise src.error("random.robots", f"at most {MAX_ROBOTS} robots, got {k}")
    if k > len(ROBOT_TARGETS):
        raise src.error("random.robots", f"at most {len(ROBOT_TARGETS)} generated robots (one target "
                                         f"colour each: {', '.join(ROBOT_TARGETS)}), got {k}")
    if k and "robots" in top:
        raise src.error("random.robots", "give robots: or random.robots, not both")
    return RandomSpec(n, None if seed is None else F.positive_int(src, "random.seed", seed, minimum=0), k)


def _robots(src: Source, value: Any) -> tuple[RobotSpec, ...]:
    out: list[RobotSpec] = []
    items = _list(src, "robots", value, MAX_ROBOTS)
    if not items:
        raise src.error("robots", "an empty list: give at least one robot (or leave robots: out)")
    for i, raw in enumerate(items):
        p = f"robots.{i}"
        r = F.mapping(src, p, raw)
        F.check_keys(src, p, r, ("name", "pose", "color", "target"))
        name = F.text(src, f"{p}.name", r.get("name", f"epuck{i + 1}"))
        if not ROBOT_NAME.fullmatch(name):
            raise src.error(f"{p}.name", f"'{name}' is not a ROS name (letters, digits and _, not starting "
                                         f"with a digit): it is the robot's namespace")
        if any(o.name == name for o in out):
            raise src.error(f"{p}.name", f"two robots are named '{name}'")
        if "pose" not in r:
            raise src.error(f"{p}.pose", "missing 'pose' ([x, y] or [x, y, yaw])")
        pose = r["pose"]
        if isinstance(pose, list) and len(pose) == 2:
            pose = [*pose, 0.0]
        target = r.get("target")
        out.append(RobotSpec(name, _vector(src, f"{p}.pose", pose, 3, "[x, y] or [x, y, yaw]"),
                             _color(src, f"{p}.color", r.get("color", [0.25, 0.25, 0.3])),
                             None if target is None else F.text(src, f"{p}.target", target)))
    return tuple(out)


def _list(src: Source, path: str, value: Any, most: int) -> list:
    if value is None:
        return []
    if not isinstance(value, list):
        raise src.error(path, "expected a list")
    if len(value) > most:
        raise src.error(path, f"at most {most} entries, got {len(value)}")
    return value


def _check_geometry(src: Source, cfg: WorldConfig) -> None:
    hw, hh = cfg.arena_width / 2, cfg.arena_height / 2
    for i, b in enumerate(cfg.blocks):
        if not (-hw < b.x < hw and -hh < b.y < hh):
            raise src.error(f"blocks.{i}.pose", f"block '{b.name}' at ({b.x}, {b.y}) is outside "
                                                f"the {cfg.arena_width} x {cfg.arena_height} m arena")
    if cfg.random is None or cfg.multi_robot:
        for k, robot in enumerate(cfg.robots):
            field = f"robots.{k}.pose" if cfg.multi_robot else "robot.pose"
            x, y, _ = robot.pose
            if not (-hw + BODY_RADIUS < x < hw - BODY_RADIUS and -hh + BODY_RADIUS < y < hh - BODY_RADIUS):
                raise src.error(field, f"the robot at ({x}, {y}) does not fit inside the arena")
            for b in cfg.blocks:
                if _box_distance(b, x, y) < BODY_RADIUS:
                    raise src.error(field, f"the robot at ({x}, {y}) overlaps block '{b.name}'")
            for i, w in enumerate(cfg.walls):
                if _segment_distance(w, x, y) < BODY_RADIUS + w.thickness / 2:
                    raise src.error(field, f"the robot at ({x}, {y}) overlaps wall {i}")
            for other in cfg.robots[:k]:
                if np.hypot(x - other.pose[0], y - other.pose[1]) < 2 * BODY_RADIUS:
                    raise src.error(field, f"the robot at ({x}, {y}) overlaps robot '{other.name}'")
    names = [b.name for b in cfg.blocks]
    for k, robot in enumerate(cfg.robots):
        if robot.target is not None and cfg.block(robot.target) is None and (cfg.random is None or cfg.multi_robot):
            raise src.error(f"robots.{k}.target" if cfg.multi_robot else "target",
                            f"no block named '{robot.target}'{did_you_mean(robot.target, names)}")


def _box_distance(b: Block, x: float, y: float) -> float:
    """Distance from (x, y) to the (rotated) block, 0 inside it."""
    c, s = np.cos(-b.theta), np.sin(-b.theta)
    lx, ly = c * (x - b.x) - s * (y - b.y), s * (x - b.x) + c * (y - b.y)
    dx, dy = max(abs(lx) - b.sx / 2, 0.0), max(abs(ly) - b.sy / 2, 0.0)
    return float(np.hypot(dx, dy))


def _segment_distance(w: Wall, x: float, y: float) -> float:
    """Distance from (x, y) to the wall's centre line."""
    ax, ay, bx, by = w.x0, w.y0, w.x1, w.y1
    t = np.clip(((x - ax) * (bx - ax) + (y - ay) * (by - ay)) / ((bx - ax) ** 2 + (by - ay) ** 2), 0.0, 1.0)
    return float(np.hypot(x - (ax + t * (bx - ax)), y - (ay + t * (by - ay))))


def with_seed_layout(cfg: WorldConfig, rng: np.random.Generator) -> WorldConfig:
    """Resolve the `random` section: a concrete world with every block and the robot placed."""
    if cfg.random is None:
        return cfg
    if cfg.random.seed is not None:
        rng = np.random.default_rng(cfg.random.seed)
    hw, hh = cfg.arena_width / 2, cfg.arena_height / 2
    margin = cfg.wall_thickness / 2 + 0.01
    placed = [(b.x, b.y, 0.5 * float(np.hypot(b.sx, b.sy))) for b in cfg.blocks]
    placed += [(r.pose[0], r.pose[1], BODY_RADIUS) for r in cfg.robot_specs]     # listed robots stay
    blocks = list(cfg.blocks)
    target_color = COLORS["green"]
    palette = [c for name, c in COLORS.items()
               if name in ("red", "blue", "yellow", "orange", "purple", "white", "black", "cyan")]

    def place(radius: float, clearance: float) -> tuple[float, float]:
        P = np.array(placed, dtype=float).reshape(-1, 3)                 # (n, 3): x, y, radius
        for _ in range(2_000):
            x = rng.uniform(-hw + margin + radius, hw - margin - radius)
            y = rng.uniform(-hh + margin + radius, hh - margin - radius)
            if np.all(np.hypot(x - P[:, 0], y - P[:, 1]) > radius + P[:, 2] + clearance):
                return float(x), float(y)
        raise InputError("cannot place everything without overlaps: too many blocks for the arena",
                         file=cfg.file, path="random.blocks")

    size = 0.08
    radius = size * 0.71                 # half the block's diagonal, rounded up
    k = cfg.random.robots
    if k:
        # one target per robot, in the seekable colours; the other blocks in colours that no
        # robot could take for its target (orange reads as red or yellow, purple as magenta)
        targets = [(name, COLORS[name]) for name in ROBOT_TARGETS[:k]]
        palette = [COLORS[name] for name in NEUTRAL]
    elif cfg.target is not None and cfg.block(cfg.target) is None:
        targets = [(cfg.target, target_color)]
    else:
        targets = []
    for i in range(cfg.random.blocks + len(targets)):
        j = i - cfg.random.blocks                  # >= 0: a target
        x, y = place(radius, 0.08)
        name = targets[j][0] if j >= 0 else f"random{i}"
        color = targets[j][1] if j >= 0 else palette[int(rng.integers(len(palette)))]
        blocks.append(Block(name, x, y, float(rng.uniform(-np.pi, np.pi)), size, size, color))
        placed.append((x, y, radius))
    if cfg.robot_specs:
        return replace(cfg, blocks=tuple(blocks), random=None)
    if not k:
        x, y = place(BODY_RADIUS, 0.1)
        pose = (x, y, float(rng.uniform(-np.pi, np.pi)))
        return replace(cfg, blocks=tuple(blocks), robot_pose=pose, random=None)
    robots = []
    for i in range(k):
        x, y = place(BODY_RADIUS, 0.1)
        placed.append((x, y, BODY_RADIUS))
        robots.append(RobotSpec(f"epuck{i + 1}", (x, y, float(rng.uniform(-np.pi, np.pi))), target=targets[i][0]))
    return replace(cfg, blocks=tuple(blocks), robot_specs=tuple(robots), random=None)
