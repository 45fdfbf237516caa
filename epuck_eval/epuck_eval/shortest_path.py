"""The shortest collision-free path from the robot's start to its target: SPL's L.

On an occupancy grid of the world (RESOLUTION, 1 cm): a cell is free when its centre is
farther than the robot's radius from every wall and block (movable ones too: the robot
should not have to push), i.e. the obstacles inflated by the robot.  The goal is every
free cell whose centre is within the body radius plus the reach distance of the target
block (where the simulator counts the target as reached).  L is the length of the shortest
path between them, by Dijkstra (scipy) over a 16-connected grid: steps to the 8 neighbours
and the 8 knight's moves, each costing its Euclidean length, so a straight segment at any
angle comes out at most 2.7 % long (8-connected: 8 %).  No ROS here.
"""
from __future__ import annotations

import math

import numpy as np

from epuck_common import epuck
from epuck_sim_node.geometry import shape_corners
from epuck_sim_node.world import TARGET

RESOLUTION = 0.01          # m per cell
STEPS = [(dx, dy) for dx in (-2, -1, 0, 1, 2) for dy in (-2, -1, 0, 1, 2)
         if (dx, dy) != (0, 0) and (max(abs(dx), abs(dy)) == 1 or abs(dx * dy) == 2)]   # 8 + 8 knight's


def polygon_distance(px: np.ndarray, py: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """Distance from points to a convex polygon (corners counter-clockwise or not); 0 inside."""
    n = len(corners)
    best = np.full(px.shape, np.inf)
    inside = np.ones(px.shape, dtype=bool)
    area = sum(corners[i, 0] * corners[(i + 1) % n, 1] - corners[(i + 1) % n, 0] * corners[i, 1] for i in range(n))
    sign = 1.0 if area > 0 else -1.0
    for i in range(n):
        ax, ay = corners[i]
        bx, by = corners[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        L2 = ex * ex + ey * ey
        t = np.clip(((px - ax) * ex + (py - ay) * ey) / L2, 0.0, 1.0)
        best = np.minimum(best, np.hypot(px - (ax + t * ex), py - (ay + t * ey)))
        inside &= sign * (ex * (py - ay) - ey * (px - ax)) >= 0
    return np.where(inside, 0.0, best)


def shifted(a: np.ndarray, dx: int, dy: int, fill=False) -> np.ndarray:
    """b[i, j] = a[i + dx, j + dy] (`fill` outside the grid)."""
    out = np.full_like(a, fill)
    nx, ny = a.shape
    out[max(-dx, 0):nx - max(dx, 0), max(-dy, 0):ny - max(dy, 0)] = \
        a[max(dx, 0):nx + min(dx, 0), max(dy, 0):ny + min(dy, 0)]
    return out


class _Grid:
    """The occupancy grid of a robot's world: free cells, goal cells, the 16-connected graph."""

    def __init__(self, world, robot: int = 0, resolution: float = RESOLUTION) -> None:
        from scipy.sparse import coo_matrix

        self._nearest: dict[tuple[int, int], tuple[int, int]] = {}     # nearest_free's answers
        c = self.config = world.config
        r = world.robots[robot]
        self.resolution = resolution
        self.nx, self.ny = nx, ny = int(round(c.arena_width / resolution)), int(round(c.arena_height / resolution))
        self.xs = xs = -c.arena_width / 2 + (np.arange(nx) + 0.5) * resolution
        self.ys = ys = -c.arena_height / 2 + (np.arange(ny) + 0.5) * resolution
        X, Y = np.meshgrid(xs, ys, indexing="ij")                           # (nx, ny)
        clearance = np.full(X.shape, np.inf)
        goal_distance = None
        for shape, surface in world.surfaces.items():
            d = polygon_distance(X, Y, shape_corners(shape))
            clearance = np.minimum(clearance, d)
            if shape is r.target_shape and surface.kind == TARGET:
                goal_distance = d
        self.clearance = clearance                 # (nx, ny) m from each centre to the nearest surface
        self.free = free = clearance > epuck.BODY_RADIUS
        self.goal = free & (goal_distance <= epuck.BODY_RADIUS + c.reach_distance) if goal_distance is not None \
            else np.zeros_like(free)
        self.index = index = -np.ones(X.shape, dtype=np.int64)
        index[free] = np.arange(int(free.sum()))
        rows, cols, cost = [], [], []
        for dx, dy in STEPS:
            ok = free & shifted(free, dx, dy)
            if abs(dx * dy) == 2:
                # a knight's move crosses two cells besides its ends: both must be free too
                ux, uy = int(np.sign(dx)), int(np.sign(dy))
                if abs(dx) == 2:
                    ok &= shifted(free, ux, 0) & shifted(free, ux, dy)
                else:
                    ok &= shifted(free, 0, uy) & shifted(free, dx, uy)
            rows.append(index[ok])
            cols.append(shifted(index, dx, dy, fill=-1)[ok])
            cost.append(np.full(int(ok.sum()), math.hypot(dx, dy) * resolution))
        n = int(free.sum())
        self.graph = coo_matrix((np.concatenate(cost), (np.concatenate(rows), np.concatenate(cols))),
                                shape=(n, n)).tocsr()

    def cell(self, x: float, y: float) -> tuple[int, int]:
        c = self.config
        i = min(max(int((x + c.arena_width / 2) / self.resolution), 0), self.nx - 1)
        j = min(max(int((y + c.arena_height / 2) / self.resolution), 0), self.ny - 1)
        return i, j

    def nearest_free(self, i: int, j: int) -> tuple[int, int]:
        """The cell itself when free, else the nearest free one (a centre too near something
        at this resolution)."""
        if self.free[i, j]:
            return i, j
        near = self._nearest.get((i, j))
        if near is None:                 # once per cell: a robot by a wall asks every frame
            fi, fj = np.nonzero(self.free)
            k = int(np.argmin((fi - i) ** 2 + (fj - j) ** 2))
            near = self._nearest[i, j] = int(fi[k]), int(fj[k])
        return near


def shortest_path_length(world, robot: int = 0, resolution: float = RESOLUTION) -> float:
    """L for a robot of a World (m); inf when no collision-free path reaches the target."""
    from scipy.sparse.csgraph import dijkstra

    if world.robots[robot].target_shape is None:
        return math.inf
    g = _Grid(world, robot, resolution)
    if not g.goal.any():
        return math.inf
    sx, sy, _ = world.robots[robot].spec.pose
    i, j = g.nearest_free(*g.cell(sx, sy))
    start_offset = math.hypot(g.xs[i] - sx, g.ys[j] - sy)
    dist = dijkstra(g.graph, indices=int(g.index[i, j]))
    best = float(dist[g.index[g.goal]].min())
    if not math.isfinite(best):
        return math.inf
    if g.goal[i, j]:
        return 0.0
    return best + start_offset


class DistanceField:
    """The length of the shortest collision-free path from any point to a robot's target
    (m; the same grid and moves as L): progress along it is progress toward the target,
    round walls too.  One Dijkstra from every goal cell at once."""

    def __init__(self, world, robot: int = 0, resolution: float = RESOLUTION, margin: float = 0.0,
                 penalty: float = 0.0) -> None:
        """With `margin` > 0 a step into a cell whose gap to the nearest surface (beyond the
        body's radius) is g < margin costs (1 + penalty (1 - g / margin)) times its length:
        the field then leads along the middle of the free space, through a narrow gap still
        when there is no other way (the expert's, epuck_eval/expert.py); its values are then
        costs, not metres."""
        from scipy.sparse.csgraph import dijkstra

        self.grid = g = _Grid(world, robot, resolution)
        self.field = np.full(g.free.shape, np.inf)
        if world.robots[robot].target_shape is not None and g.goal.any():
            graph = g.graph
            if margin > 0:
                gap = g.clearance[g.free] - epuck.BODY_RADIUS                   # (free cells,) by index
                factor = 1.0 + penalty * np.clip(1.0 - gap / margin, 0.0, 1.0)
                graph = graph.copy()
                graph.data = graph.data * factor[graph.indices]              # the cost of entering a cell
            dist = dijkstra(graph, indices=g.index[g.goal], min_only=True)
            self.field[g.free] = dist[g.index[g.free]]

    def __call__(self, x: float, y: float) -> float:
        g = self.grid
        i, j = g.nearest_free(*g.cell(x, y))
        d = float(self.field[i, j])
        if d == 0.0 or not math.isfinite(d):
            return d
        return d + math.hypot(g.xs[i] - x, g.ys[j] - y)
