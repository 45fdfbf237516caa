"""Families of generated worlds, for evaluations that say where a controller fails.

    python -m epuck_eval.evaluate --families            # the list
    python -m epuck_eval.evaluate --family corridor --episodes 10 --seed 4

Each family is a recipe (a function of a numpy Generator) for a world file: arena, walls,
blocks, the robot's start and the target.  World i of a family with seed S comes from the
Generator seeded (S, family index, i), so a test set is a (family, seed, count) triple that
anyone can rebuild.  Every generated world is checked to have a collision-free path from
the start to the target (shortest_path), else it is drawn again.  No ROS here.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import yaml

from epuck_common.epuck import BODY_RADIUS
from epuck_control.color import DEFAULT_THRESHOLD, color_weights, parse_color
from epuck_eval.shortest_path import shortest_path_length
from epuck_sim_node.world import World
from epuck_sim_node.world_config import COLORS, parse_world
from safeio.yamlfile import parse_yaml

SEEKABLE = ("red", "blue", "yellow", "cyan", "magenta")       # targets of the colours family
OTHER_COLOURS = ("red", "blue", "yellow", "orange", "purple", "white", "black", "cyan", "brown")
BLOCK = 0.08                   # m, side of a generated block
CLEAR = 0.1                    # m between the robot's start and anything


def looks_like(colour: str, target: str) -> bool:
    """True when a block of `colour` would pass the seek layer's test for `target` (the
    other blocks of a world must not: orange reads as red and as yellow, purple as magenta)."""
    v = 255 * float(np.asarray(COLORS[colour]) @ color_weights(parse_color(target)))
    return v > 0.8 * DEFAULT_THRESHOLD


@dataclass
class Layout:
    """A world being built: the dict that becomes the world file, and what is placed."""
    side_x: float
    side_y: float
    rng: np.random.Generator
    target_color: str = "green"

    def __post_init__(self) -> None:
        self.blocks: list[dict] = []
        self.walls: list[dict] = []
        self.placed: list[tuple[float, float, float]] = []          # (x, y, radius) of everything
        self.robot: tuple[float, float, float] | None = None

    def free(self, x: float, y: float, radius: float, clearance: float) -> bool:
        hx, hy = self.side_x / 2, self.side_y / 2
        if not (-hx + radius + 0.02 < x < hx - radius - 0.02 and -hy + radius + 0.02 < y < hy - radius - 0.02):
            return False
        for w in self.walls:
            (ax, ay), (bx, by) = w["from"], w["to"]
            ex, ey = bx - ax, by - ay
            t = min(max(((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
            if math.hypot(x - ax - t * ex, y - ay - t * ey) < radius + w["thickness"] / 2 + clearance:
                return False
        return all(math.hypot(x - px, y - py) > radius + pr + clearance for px, py, pr in self.placed)

    def spot(self, radius: float, clearance: float, region=None) -> tuple[float, float]:
        """A free point (in `region`: (x0, x1, y0, y1)), or ValueError after many tries."""
        hx, hy = self.side_x / 2, self.side_y / 2
        x0, x1, y0, y1 = region or (-hx, hx, -hy, hy)
        for _ in range(3000):
            x, y = self.rng.uniform(x0, x1), self.rng.uniform(y0, y1)
            if self.free(x, y, radius, clearance):
                return float(x), float(y)
        raise ValueError("no room")

    def block(self, x: float, y: float, color: str, name: str | None = None, movable: bool = False) -> None:
        b = {"name": name or f"b{len(self.blocks)}", "pose": [round(x, 4), round(y, 4),
                                                           round(float(self.rng.uniform(-math.pi, math.pi)), 4)],
             "size": [BLOCK, BLOCK], "color": color}
        if movable:
            b["movable"] = True
        self.blocks.append(b)
        self.placed.append((x, y, BLOCK * 0.71))

    def target(self, x: float, y: float) -> None:
        self.block(x, y, self.target_color, name="target")

    def others(self, n: int, movable: bool = False, region=None) -> None:
        colours = [c for c in OTHER_COLOURS if not looks_like(c, self.target_color)]
        for _ in range(n):
            x, y = self.spot(BLOCK * 0.71, 0.06, region)
            self.block(x, y, colours[int(self.rng.integers(len(colours)))], movable=movable)

    def wall(self, a, b, thickness: float = 0.02) -> None:
        self.walls.append({"from": [round(a[0], 4), round(a[1], 4)], "to": [round(b[0], 4), round(b[1], 4)],
                           "thickness": thickness, "color": "gray"})

    def start(self, x: float | None = None, y: float | None = None, yaw: float | None = None, region=None) -> None:
        if x is None:
            x, y = self.spot(BODY_RADIUS, CLEAR, region)
        yaw = float(self.rng.uniform(-math.pi, math.pi)) if yaw is None else yaw
        self.robot = (x, y, yaw)
        self.placed.append((x, y, BODY_RADIUS))

    def document(self, comment: str) -> dict:
        return {"arena": {"width": self.side_x, "height": self.side_y, "wall_thickness": 0.02, "wall_height": 0.1},
                "walls": self.walls, "blocks": self.blocks,
                "robot": {"pose": [round(v, 4) for v in self.robot]}, "target": "target",
                "reach_distance": 0.03, "_comment": comment}


def _open(n_blocks: int, side: float = 1.0):
    def make(rng: np.random.Generator) -> Layout:
        w = Layout(side, side, rng)
        w.target(*w.spot(BLOCK * 0.71, 0.1))
        w.others(n_blocks)
        w.start()
        return w
    return make


def _colors(rng: np.random.Generator) -> Layout:
    w = Layout(1.0, 1.0, rng, target_color=SEEKABLE[int(rng.integers(len(SEEKABLE)))])
    w.target(*w.spot(BLOCK * 0.71, 0.1))
    w.others(4)
    w.start()
    return w


def _behind(rng: np.random.Generator) -> Layout:
    """Even draws: the target straight behind the robot.  Odd: behind a wall between them."""
    w = Layout(1.0, 1.0, rng)
    if rng.integers(2) == 0:
        tx, ty = w.spot(BLOCK * 0.71, 0.1)
        w.target(tx, ty)
        for _ in range(500):
            x, y = w.spot(BODY_RADIUS, CLEAR)
            if math.hypot(tx - x, ty - y) > 0.35:
                break
        w.start(x, y, math.atan2(y - ty, x - tx) + float(rng.uniform(-0.3, 0.3)))   # facing away
        w.others(3)
        return w
    # a wall across the arena with a gap at one end; target on one side, robot on the other
    y0 = float(rng.uniform(-0.1, 0.1))
    gap_left = rng.integers(2) == 0
    a, b = ((-0.5 + 0.22, y0), (0.5, y0)) if gap_left else ((-0.5, y0), (0.5 - 0.22, y0))
    w.wall(a, b)
    w.target(*w.spot(BLOCK * 0.71, 0.08, (-0.5, 0.5, y0 + 0.12, 0.5)))
    w.start(region=(-0.5, 0.5, -0.5, y0 - 0.12))
    w.others(2)
    return w


def _facing_wall(rng: np.random.Generator) -> Layout:
    """Even draws: the start 5-8 cm from an arena wall, facing it.  Odd: in a corner."""
    w = Layout(1.0, 1.0, rng)
    w.target(*w.spot(BLOCK * 0.71, 0.1, (-0.3, 0.3, -0.3, 0.3)))
    side = int(rng.integers(4))
    gap = float(rng.uniform(0.05, 0.08)) + BODY_RADIUS
    yaw = side * math.pi / 2 + float(rng.uniform(-0.3, 0.3))
    if rng.integers(2) == 0:
        along = float(rng.uniform(-0.3, 0.3))
        ux, uy = math.cos(side * math.pi / 2), math.sin(side * math.pi / 2)
        x, y = ux * (0.5 - gap) - uy * along, uy * (0.5 - gap) + ux * along
    else:
        cx, cy = (1, 1, -1, -1)[side], (1, -1, -1, 1)[side]
        x, y = cx * (0.5 - gap), cy * (0.5 - gap)
        yaw = math.atan2(cy, cx) + float(rng.uniform(-0.4, 0.4))          # into the corner
    w.start(x, y, yaw)
    w.others(3)
    return w


def _corridor(rng: np.random.Generator) -> Layout:
    """Two walls 16-20 cm apart across the arena: the robot starts at one end of the
    corridor between them, the target is past the other end."""
    w = Layout(1.0, 1.0, rng)
    width = float(rng.uniform(0.16, 0.2))
    y0 = float(rng.uniform(-0.15, 0.15))
    x0, x1 = -0.3, 0.25
    w.wall((x0, y0 - width / 2 - 0.01), (x1, y0 - width / 2 - 0.01))
    w.wall((x0, y0 + width / 2 + 0.01), (x1, y0 + width / 2 + 0.01))
    w.target(*w.spot(BLOCK * 0.71, 0.05, (x1 + 0.06, 0.5, -0.45, 0.45)))
    w.start(x0 + 0.06, y0, float(rng.uniform(-0.3, 0.3)))
    w.others(2, region=(-0.5, 0.5, -0.5, 0.5))
    return w


def _movable(rng: np.random.Generator) -> Layout:
    w = Layout(1.0, 1.0, rng)
    w.target(*w.spot(BLOCK * 0.71, 0.1))
    w.others(4, movable=True)
    w.start()
    return w


# ---- harder worlds, where rules run out ------------------------------------------------

DIAMETER = 2 * BODY_RADIUS


def _cul_de_sac(rng: np.random.Generator) -> Layout:
    """A U (even draws) or V (odd) trap opening toward the robot, the target behind its
    closed end: the straight way in leads into the trap."""
    w = Layout(1.5, 1.5, rng)
    depth, mouth = float(rng.uniform(0.3, 0.4)), float(rng.uniform(0.25, 0.35))
    back = float(rng.uniform(0.05, 0.2))                        # x of the closed end
    y0 = float(rng.uniform(-0.25, 0.25))
    if rng.integers(2) == 0:
        corners = [(back - depth, y0 - mouth / 2), (back, y0 - mouth / 2), (back, y0 + mouth / 2),
                   (back - depth, y0 + mouth / 2)]
    else:
        corners = [(back - depth, y0 - mouth / 2), (back, y0), (back - depth, y0 + mouth / 2)]
    for a, b in zip(corners, corners[1:]):
        w.wall(a, b)
    w.target(float(back + rng.uniform(0.12, 0.25)), y0 + float(rng.uniform(-0.05, 0.05)))
    w.start(back - depth - float(rng.uniform(0.12, 0.25)), y0 + float(rng.uniform(-0.04, 0.04)),
            float(rng.uniform(-0.3, 0.3)))                       # facing into the mouth
    w.others(3, region=(-0.75, 0.75, -0.75, 0.75))
    return w


def _rooms(rng: np.random.Generator) -> Layout:
    """Two rooms joined by a door 13-20 cm wide; the robot in one, the target in the other."""
    w = Layout(1.5, 1.0, rng)
    x0, door = float(rng.uniform(-0.15, 0.15)), float(rng.uniform(0.13, 0.2))
    y_door = float(rng.uniform(-0.3, 0.3))
    w.wall((x0, -0.5), (x0, y_door - door / 2))
    w.wall((x0, y_door + door / 2), (x0, 0.5))
    left = rng.integers(2) == 0
    room_robot = (-0.75, x0 - 0.05, -0.5, 0.5) if left else (x0 + 0.05, 0.75, -0.5, 0.5)
    room_target = (x0 + 0.08, 0.75, -0.5, 0.5) if left else (-0.75, x0 - 0.08, -0.5, 0.5)
    w.target(*w.spot(BLOCK * 0.71, 0.08, room_target))
    w.start(region=room_robot)
    w.others(2, region=room_robot)
    w.others(2, region=room_target)
    return w


def _narrow(rng: np.random.Generator) -> Layout:
    """A corridor 1.6-2.2 robot diameters wide with one or two right-angle bends: the
    robot starts in it, the target is past its far end."""
    w = Layout(1.5, 1.5, rng)
    width = float(rng.uniform(1.6, 2.2)) * DIAMETER
    turn = 1 if rng.integers(2) == 0 else -1
    legs = [float(rng.uniform(0.3, 0.45)) for _ in range(2 if rng.integers(3) == 0 else 3)]
    # the centre line: from (-0.6, y0) along +x, then turning by 90 degrees at each bend
    pts, heading = [(-0.6, float(rng.uniform(-0.35, 0.0) if turn > 0 else rng.uniform(0.0, 0.35)))], 0.0
    for k, leg in enumerate(legs):
        x, y = pts[-1]
        pts.append((x + leg * math.cos(heading), y + leg * math.sin(heading)))
        heading += turn * math.pi / 2 * (1 if k % 2 == 0 else -1)
    for side in (-1, 1):
        line = _offset(pts, side * (width / 2 + 0.01))
        for a, b in zip(line, line[1:]):
            w.wall(a, b)
    (ax, ay), (bx, by) = pts[-2], pts[-1]
    ux, uy = (bx - ax) / math.hypot(bx - ax, by - ay), (by - ay) / math.hypot(bx - ax, by - ay)
    w.target(bx + ux * 0.12, by + uy * 0.12)
    w.start(pts[0][0] + 0.05, pts[0][1], float(rng.uniform(-0.2, 0.2)))
    return w


def _offset(pts: list[tuple[float, float]], d: float) -> list[tuple[float, float]]:
    """The polyline `pts` (right-angle bends) moved sideways by d (left of the way), its
    corners where the moved segments meet."""
    out = []
    for k in range(len(pts)):
        a, b = (pts[k - 1], pts[k]) if k > 0 else (pts[0], pts[1])
        ux, uy = (b[0] - a[0]) / math.hypot(b[0] - a[0], b[1] - a[1]), (b[1] - a[1]) / math.hypot(b[0] - a[0], b[1] - a[1])
        nx, ny = -uy * d, ux * d
        if 0 < k < len(pts) - 1:                      # a bend: the next leg's offset too
            c = pts[k + 1]
            vx, vy = (c[0] - b[0]) / math.hypot(c[0] - b[0], c[1] - b[1]), (c[1] - b[1]) / math.hypot(c[0] - b[0], c[1] - b[1])
            out.append((pts[k][0] + nx - vy * d, pts[k][1] + ny + vx * d))
        else:
            out.append((pts[k][0] + nx, pts[k][1] + ny))
    return out


FAMILIES: dict[str, tuple[str, Callable[[np.random.Generator], Layout]]] = {
    "open-2": ("1 m arena, 2 other blocks", _open(2)),
    "open-6": ("1 m arena, 6 other blocks", _open(6)),
    "open-10": ("1 m arena, 10 other blocks", _open(10)),
    "arena-2m": ("2 m arena, 8 other blocks", _open(8, side=2.0)),
    "colors": ("1 m arena, 4 blocks, a target of another colour (red, blue, yellow, cyan or magenta)", _colors),
    "behind": ("the target behind the robot, or behind a wall with a gap at one end", _behind),
    "facing-wall": ("the start facing a wall 5-8 cm away, or in a corner", _facing_wall),
    "corridor": ("the start in a 16-20 cm corridor, the target past its end", _corridor),
    "movable": ("1 m arena, 4 movable blocks (pushed if driven into)", _movable),
    # harder: `--family hard`
    "cul-de-sac": ("1.5 m arena, a U or V trap opening toward the robot, the target behind its closed end",
                   _cul_de_sac),
    "rooms": ("two rooms joined by a door 13-20 cm wide, the robot and the target in different rooms", _rooms),
    "arena-3m": ("3 m arena, 20-30 other blocks", lambda rng: _open(int(rng.integers(20, 31)), side=3.0)(rng)),
    "dense": ("1 m arena, 16-20 other blocks", lambda rng: _open(int(rng.integers(16, 21)))(rng)),
    "narrow": ("a corridor 1.6-2.2 robot diameters wide with one bend (a third of the draws) or two, the "
               "target past its end", _narrow),
}
# `--family all`: the nine families the controllers are measured on; `--family hard`: the rest
BASIC = tuple(list(FAMILIES)[:9])
HARD = tuple(list(FAMILIES)[9:])


def generate(family: str, seed: int, i: int) -> dict:
    """World i of a family, as a world-file document (reachable target guaranteed)."""

    k = list(FAMILIES).index(family)
    rng = np.random.default_rng([seed, k, i])
    for attempt in range(50):
        try:
            layout = FAMILIES[family][1](rng)
        except ValueError:
            continue
        doc = layout.document(f"{family} world {i} of seed {seed} (attempt {attempt})")
        text = to_yaml(doc)
        world = World(parse_world(parse_yaml(text, f"{family}-{i}.yml")), seed=0)
        if math.isfinite(shortest_path_length(world)):
            return doc
    raise RuntimeError(f"family {family}: no reachable world in 50 draws (seed {seed}, world {i})")


def to_yaml(doc: dict) -> str:
    comment = doc.get("_comment", "")
    body = {k: v for k, v in doc.items() if k != "_comment" and v != []}
    return f"# {comment}\n" + yaml.safe_dump(body, sort_keys=False, default_flow_style=None, width=120)


def write_family(folder: Path, family: str, seed: int, count: int) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for i in range(count):
        path = folder / f"{family}_{seed}_{i:03d}.yml"
        path.write_text(to_yaml(generate(family, seed, i)))
        out.append(path)
    return out


def robots_world(robots: int, seed: int, blocks: int | None = None, comment: str = "") -> str:
    """The text of a generated world for several robots, each with a target block of its
    own colour placed from `seed`: a 1 m arena for one or two robots, 1.5 m for more, with
    `blocks` other blocks (default 4 or 6).  `--robots N` of the launcher and of evaluate."""
    side = 1.0 if robots <= 2 else 1.5
    blocks = (4 if robots <= 2 else 6) if blocks is None else blocks
    return (f"# {comment}\n" if comment else "") + (
        f"arena: {{width: {side}, height: {side}, wall_thickness: 0.02, wall_height: 0.1}}\n"
        f"random: {{blocks: {blocks}, robots: {robots}, seed: {seed}}}\n")
