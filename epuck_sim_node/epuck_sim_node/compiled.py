"""The simulator's sensors compiled with numba: the same rays as the reference, one loop.

The reference casts the IR rays with pymunk's `segment_query_first` (eight calls a frame,
each crossing into Chipmunk and back) and the camera's 52 rays with one numpy expression
over every polygon edge (raycast.py).  Here both are one compiled loop over the same
edges, with the same arithmetic as raycast.py per ray and edge:

    t = ((p - o) x e) / (r x e),   u = ((p - o) x r) / (r x e)

the first hit the smallest t >= 0 with 0 <= u <= 1 (the first edge on a tie, as argmin).
The IR rays are cast as Chipmunk casts them (pymunk's `segment_query_first`): a ray that
starts inside a shape or on its edge hits it at 0 (a sensor pressed into a wall), and a
face whose plane the ray starts behind is not hit; the camera's rays take every face, as
raycast.py does.  Discs (other robots): a ray
o + t r meets a disc (c, R) at t = b - sqrt(b^2 - |o - c|^2 + R^2), b = r . (c - o).

The directions (cos, sin of each ray's angle) come from the caller, computed by numpy as
the reference computes them, so both engines start from the same numbers; the camera's
image is painted from the same object rows (CameraModel.rows) and the same uint8 palette.
tests/unit/epuck_sim_node/test_compiled.py checks both engines ray by ray and run by run.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

INF = math.inf


@njit(cache=True, error_model="numpy")
def first_hits(ox: np.ndarray, oy: np.ndarray, rx: np.ndarray, ry: np.ndarray, length: float, p: np.ndarray,
               e: np.ndarray, owner: np.ndarray, as_pymunk: bool, dist: np.ndarray, who: np.ndarray) -> None:
    """Rays i from (ox[i], oy[i]) along (rx[i], ry[i]) (unit) against the edges p[j] + u e[j]
    (p, e (E, 2), owner (E,) their shape's index, each shape's edges together and
    counter-clockwise): dist[i] the first hit's distance (inf beyond `length`), who[i] its
    shape (-1 there).  `as_pymunk`: as Chipmunk's segment query, a ray that starts inside a
    shape (or on its edge) hits it at 0, and a face the ray starts behind is no hit."""
    for i in range(rx.shape[0]):
        best, hit = INF, -1
        shape, inside = -1, False
        for j in range(p.shape[0]):
            if owner[j] != shape:
                if as_pymunk and inside and best > 0.0:
                    best, hit = 0.0, shape
                shape, inside = owner[j], True
            qx, qy = p[j, 0] - ox[i], p[j, 1] - oy[i]
            ex, ey = e[j, 0], e[j, 1]
            qxe = qx * ey - qy * ex
            if qxe < 0.0:
                inside = False
            elif as_pymunk and qxe > 0.0:                # the origin behind this face's plane
                continue
            inv = 1.0 / (rx[i] * ey + ry[i] * -ex)       # 1 / (r x e)
            t = qxe * inv
            u = (rx[i] * -qy + ry[i] * qx) * inv           # (q x r) / (r x e)
            if t >= 0.0 and u >= 0.0 and u <= 1.0 and t < best:
                best, hit = t, owner[j]
        if as_pymunk and inside and best > 0.0:
            best, hit = 0.0, shape
        if best > length:
            best, hit = INF, -1
        dist[i], who[i] = best, hit


@njit(cache=True, error_model="numpy")
def disc_hits(ox: np.ndarray, oy: np.ndarray, rx: np.ndarray, ry: np.ndarray, length: float, cx: float,
              cy: float, radius: float, index: int, as_pymunk: bool, dist: np.ndarray, who: np.ndarray) -> None:
    """The disc (cx, cy, radius) taken into the rays' first hits (as shape `index`)."""
    for i in range(rx.shape[0]):
        qx, qy = cx - ox[i], cy - oy[i]
        qq = qx * qx + qy * qy
        if as_pymunk and qq <= radius * radius:       # starts inside the disc: a hit at 0
            if dist[i] > 0.0:
                dist[i], who[i] = 0.0, index
            continue
        b = rx[i] * qx + ry[i] * qy
        d = b * b - qq + radius * radius
        if d < 0.0:
            continue
        t = b - math.sqrt(d)
        if 0.0 <= t < dist[i] and t <= length:
            dist[i], who[i] = t, index


@njit(cache=True)
def paint(row_top: np.ndarray, row_bottom: np.ndarray, palette: np.ndarray, image: np.ndarray) -> None:
    """The camera's image (height, width, 3) uint8 from each column's object rows, as
    CameraModel.render paints it: a pixel whose centre row + 0.5 lies in [row_top,
    row_bottom) shows the column's object (palette[2 + column]), below it the floor
    (palette[1]), above it the background (palette[0])."""
    for y in range(image.shape[0]):
        centre = y + 0.5
        for x in range(image.shape[1]):
            k = 2 + x if row_top[x] <= centre < row_bottom[x] else (1 if centre >= row_bottom[x] else 0)
            image[y, x, 0], image[y, x, 1], image[y, x, 2] = palette[k, 0], palette[k, 1], palette[k, 2]
