"""A top-down picture of the world and the robot's trail, as an RGB array.

The same picture goes out on `sim/topdown` (at a low rate) and into PNG files for users
and reports.  Image rows run from the arena's top (+y) down, columns from -x to +x.
"""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from epuck_common import epuck
from epuck_sim_node.world import World
from safeio import atomic

ROBOT_COLOR = np.array([0.25, 0.25, 0.3])
TRAIL_COLOR = np.array([0.85, 0.2, 0.6])
START_COLOR = np.array([0.1, 0.5, 0.1])
TARGET_RING = np.array([0.0, 0.55, 0.0])


# The longest side of a picture, pixels: a large arena is drawn at a smaller scale.
MAX_SIDE_PX = 1600


# Long on purpose: one image painted back to front (floor, walls, blocks, target ring,
# trail, robot) with the same pixel transform; split, every piece would take it again.
def render(world: World, px_per_m: float = 400.0, trail: bool = True,
           path: list[tuple[float, float]] | None = None,
           pose: tuple[float, float, float] | None = None) -> np.ndarray:
    """(H, W, 3) uint8 image of the arena, its blocks and walls, the robot and its trail.

    `path` and `pose` replace the world's own trail and robot pose (to draw a run recorded
    elsewhere, e.g. from `sim/ground_truth`); the start is marked with a ring, the end by
    the robot itself, the target by a ring at its reach distance.
    """
    c = world.config
    margin = c.wall_thickness + 0.01
    w_m, h_m = c.arena_width + 2 * margin, c.arena_height + 2 * margin
    px_per_m = min(px_per_m, MAX_SIDE_PX / max(w_m, h_m))      # bounded whatever the arena
    W, H = int(round(w_m * px_per_m)), int(round(h_m * px_per_m))
    # world coordinates of each pixel centre
    xs = -w_m / 2 + (np.arange(W) + 0.5) / px_per_m
    ys = h_m / 2 - (np.arange(H) + 0.5) / px_per_m
    X, Y = np.meshgrid(xs, ys)
    img = np.empty((H, W, 3))
    img[:] = np.array([1.0, 1.0, 1.0])
    inside = (np.abs(X) <= c.arena_width / 2) & (np.abs(Y) <= c.arena_height / 2)
    img[inside] = c.floor_color

    def window(left, bottom, right, top):
        """Row and column slices of the pixels inside a world-frame box (for speed: each
        shape is tested only against the pixels near it)."""
        c0 = max(0, int((left - xs[0]) * px_per_m) - 1)
        c1 = min(W, int((right - xs[0]) * px_per_m) + 2)
        r0 = max(0, int((ys[0] - top) * px_per_m) - 1)
        r1 = min(H, int((ys[0] - bottom) * px_per_m) + 2)
        return slice(r0, r1), slice(c0, c1)

    def paint(box, test, color):
        rs, cs = window(*box)
        sub = img[rs, cs]
        sub[test(X[rs, cs], Y[rs, cs])] = color

    def ring(cx, cy, radius, width_px, color):
        m = radius + 0.01
        paint((cx - m, cy - m, cx + m, cy + m),
              lambda x, y: np.abs(np.hypot(x - cx, y - cy) - radius) < width_px / px_per_m, color)

    for shape, surf in world.surfaces.items():          # walls and blocks: all polygons
        bb = shape.bb
        verts = [shape.body.local_to_world(v) for v in shape.get_vertices()]
        paint((bb.left, bb.bottom, bb.right, bb.top), lambda x, y, v=verts: _in_polygon(x, y, v), surf.color)
    robots = world.robots
    for k, robot in enumerate(robots):
        if robot.target_shape is not None:
            bb = robot.target_shape.bb
            cx, cy = (bb.left + bb.right) / 2, (bb.bottom + bb.top) / 2
            r = max(bb.right - bb.left, bb.top - bb.bottom) / 2 \
                + c.reach_distance + epuck.BODY_RADIUS
            ring(cx, cy, r, 1.2, TARGET_RING)
    for k, robot in enumerate(robots):
        points = (robot.trail if path is None else path) if k == 0 else robot.trail
        if trail and len(points) > 1:
            _draw_polyline(img, np.array(points), xs[0], ys[0], px_per_m, TRAIL_COLOR)
            ring(*points[0], 0.012, 1.5, START_COLOR)
        x, y, th = (robot.pose if pose is None else pose) if k == 0 else robot.pose
        R = epuck.BODY_RADIUS
        body = ROBOT_COLOR if not world.config.multi_robot else np.asarray(robot.spec.color)
        paint((x - R, y - R, x + R, y + R), lambda px, py: np.hypot(px - x, py - y) <= R, body)
        nose = (x + 0.9 * R * np.cos(th), y + 0.9 * R * np.sin(th))
        paint((x - R, y - R, x + R, y + R),
              lambda px, py: _near_segment(px, py, (x, y), nose, 0.004), (1.0, 1.0, 1.0))
    return np.clip(np.rint(img * 255), 0, 255).astype(np.uint8)


def _near_segment(X, Y, a, b, radius) -> np.ndarray:
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    L2 = dx * dx + dy * dy
    t = np.clip(((X - ax) * dx + (Y - ay) * dy) / L2, 0.0, 1.0) if L2 > 0 else 0.0
    return np.hypot(X - (ax + t * dx), Y - (ay + t * dy)) <= radius


def _in_polygon(X, Y, verts) -> np.ndarray:
    """Inside a convex polygon with counter-clockwise vertices (pymunk's order)."""
    mask = np.ones(X.shape, dtype=bool)
    n = len(verts)
    for i in range(n):
        (x0, y0), (x1, y1) = verts[i], verts[(i + 1) % n]
        mask &= (x1 - x0) * (Y - y0) - (y1 - y0) * (X - x0) >= 0
    return mask


def _draw_polyline(img, pts, x0, y0, px_per_m, color) -> None:
    """A 2-pixel-wide polyline through pts (N, 2), all segments sampled in one go."""
    H, W, _ = img.shape
    a, b = pts[:-1], pts[1:]
    n = max(2, int(np.max(np.hypot(*(b - a).T)) * px_per_m * 2) + 1)
    t = np.linspace(0.0, 1.0, n)[None, :, None]                  # (1, n, 1)
    p = (a[:, None, :] + t * (b - a)[:, None, :]).reshape(-1, 2)  # (segments * n, 2)
    cols = np.rint((p[:, 0] - x0) * px_per_m).astype(int)
    rows = np.rint((y0 - p[:, 1]) * px_per_m).astype(int)
    for dr in (0, 1):
        for dc in (0, 1):
            img[np.clip(rows + dr, 0, H - 1), np.clip(cols + dc, 0, W - 1)] = color


def save_png(world: World, file: str | Path, px_per_m: float = 400.0, **kwargs) -> Path:
    """Write the top-down picture to a PNG file, atomically (kwargs as for `render`)."""

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg

    buf = io.BytesIO()
    mpimg.imsave(buf, render(world, px_per_m, **kwargs), format="png")
    return atomic.write_bytes(file, buf.getvalue())
