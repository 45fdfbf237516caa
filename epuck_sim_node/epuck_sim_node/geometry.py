"""Plane geometry of the world's shapes: a polygon's corners in the world, and its outline
grown by a radius (what a robot's centre cannot enter)."""
from __future__ import annotations

import math

import numpy as np


def shape_corners(shape) -> np.ndarray:
    """(n, 2) world corners of a pymunk polygon."""
    return np.array([tuple(shape.body.local_to_world(v)) for v in shape.get_vertices()])


def grown(corners: np.ndarray, r: float, per_corner: int = 12) -> np.ndarray:
    """The outline of a convex polygon (counter-clockwise corners) grown by r: each edge
    pushed out by r, corners rounded with arcs of radius r."""
    n = len(corners)
    (ax, ay), (bx, by) = corners[1] - corners[0], corners[2] - corners[1]
    if ax * by - ay * bx < 0:                                  # clockwise: turn it round
        corners = corners[::-1]
    out = []
    for i in range(n):
        prev, here, nxt = corners[i - 1], corners[i], corners[(i + 1) % n]
        a0 = math.atan2(*(here - prev)[::-1]) - math.pi / 2          # outward normal of the edge before
        a1 = math.atan2(*(nxt - here)[::-1]) - math.pi / 2           # ... and after
        if a1 < a0:
            a1 += 2 * math.pi
        for a in np.linspace(a0, a1, per_corner):
            out.append(here + r * np.array([math.cos(a), math.sin(a)]))
    return np.array(out)
