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

The world casts through a uniform grid over its static shapes' edges (grid_hits, below:
each ray looks only at the cells it crosses) and casts the shapes that can move (pushed
blocks) edge by edge (merge_moving), with first_hits over every edge as the oracle.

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
def _edge_t(px: float, py: float, ex: float, ey: float, ox: float, oy: float, rx: float, ry: float,
            as_pymunk: bool) -> float:
    """One ray (o + t r) against one edge (p + u e): its t, or inf (no hit; with `as_pymunk`
    also when the origin is behind the face's plane)."""
    qx, qy = px - ox, py - oy
    qxe = qx * ey - qy * ex
    if as_pymunk and qxe > 0.0:
        return INF
    inv = 1.0 / (rx * ey + ry * -ex)                 # 1 / (r x e)
    t = qxe * inv
    u = (rx * -qy + ry * qx) * inv                   # (q x r) / (r x e)
    return t if t >= 0.0 and u >= 0.0 and u <= 1.0 else INF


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
            if (p[j, 0] - ox[i]) * e[j, 1] - (p[j, 1] - oy[i]) * e[j, 0] < 0.0:
                inside = False                           # the origin in front of this face
            t = _edge_t(p[j, 0], p[j, 1], e[j, 0], e[j, 1], ox[i], oy[i], rx[i], ry[i], as_pymunk)
            if t < best:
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


# ---- a uniform grid over the edges: rays look only at the cells they cross ---------------
# With many blocks most edges are far from any one ray; the grid (cells of CELL m) lists
# each edge in every cell its bounding box overlaps, and each shape in every cell its own
# box overlaps (for the inside test).  A ray walks its cells in order (Amanatides and Woo)
# and stops once its best hit is nearer than the cell it is leaving: the same hit, edge for
# edge, as first_hits over all edges (the oracle in the tests).

CELL = 0.1            # m
MARGIN = 1e-9         # m: a hit this close to a cell's far side looks into the next cell too


@njit(cache=True)
def _cells(lo: float, hi: float, origin: float, n: int) -> tuple[int, int]:
    a = int(math.floor((lo - origin) / CELL))
    b = int(math.floor((hi - origin) / CELL))
    return max(a, 0), min(b, n - 1)


@njit(cache=True)
def _csr(boxes: np.ndarray, x0: float, y0: float, nx: int, ny: int) -> tuple[np.ndarray, np.ndarray]:
    """Cell -> the items whose box (n, 4: xmin, ymin, xmax, ymax) overlaps it, as (start
    (nx*ny + 1,), items) arrays."""
    counts = np.zeros(nx * ny + 1, dtype=np.int64)
    for k in range(boxes.shape[0]):
        i0, i1 = _cells(boxes[k, 0], boxes[k, 2], x0, nx)
        j0, j1 = _cells(boxes[k, 1], boxes[k, 3], y0, ny)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                counts[j * nx + i + 1] += 1
    start = np.cumsum(counts)
    items = np.empty(start[-1], dtype=np.int64)
    fill = start[:-1].copy()
    for k in range(boxes.shape[0]):
        i0, i1 = _cells(boxes[k, 0], boxes[k, 2], x0, nx)
        j0, j1 = _cells(boxes[k, 1], boxes[k, 3], y0, ny)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                items[fill[j * nx + i]] = k
                fill[j * nx + i] += 1
    return start, items


def build_grid(p: np.ndarray, e: np.ndarray, owner: np.ndarray):
    """The grid of edges p + u e (E, 2) of shapes `owner` (E,), each shape's edges together."""
    a, b = p, p + e
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    x0, y0 = lo[:, 0].min() - CELL, lo[:, 1].min() - CELL
    nx = int((hi[:, 0].max() - x0) / CELL) + 2
    ny = int((hi[:, 1].max() - y0) / CELL) + 2
    edge_start, edges = _csr(np.hstack([lo, hi]), x0, y0, nx, ny)
    n_shapes = int(owner.max()) + 1
    first = np.searchsorted(owner, np.arange(n_shapes + 1))          # shape k: edges first[k]:first[k + 1]
    shape_boxes = np.hstack([np.minimum.reduceat(lo, first[:-1]), np.maximum.reduceat(hi, first[:-1])])
    shape_start, shapes = _csr(shape_boxes, x0, y0, nx, ny)
    return (np.array([x0, y0]), np.array([nx, ny]), edge_start, edges, shape_start, shapes,
            first.astype(np.int64))


@njit(cache=True)
def _inside(ox: float, oy: float, k: int, p: np.ndarray, e: np.ndarray, first: np.ndarray) -> bool:
    for j in range(first[k], first[k + 1]):
        if (p[j, 0] - ox) * e[j, 1] - (p[j, 1] - oy) * e[j, 0] < 0.0:
            return False
    return True


@njit(cache=True, error_model="numpy")
def _walk(ox: float, oy: float, rx: float, ry: float, length: float, p: np.ndarray, e: np.ndarray,
          as_pymunk: bool, corner: np.ndarray, size: np.ndarray, edge_start: np.ndarray,
          edges: np.ndarray) -> tuple[float, int]:
    """(t, edge) of one ray's first hit over the cells it crosses ((inf, -1): none)."""
    nx, ny = size[0], size[1]
    ci, cj = int(math.floor((ox - corner[0]) / CELL)), int(math.floor((oy - corner[1]) / CELL))
    sx, sy = (1 if rx > 0.0 else -1), (1 if ry > 0.0 else -1)
    tx = ((corner[0] + (ci + (sx > 0)) * CELL) - ox) / rx if rx != 0.0 else INF
    ty = ((corner[1] + (cj + (sy > 0)) * CELL) - oy) / ry if ry != 0.0 else INF
    dx, dy = (CELL / abs(rx) if rx != 0.0 else INF), (CELL / abs(ry) if ry != 0.0 else INF)
    best, edge = INF, -1
    while 0 <= ci < nx and 0 <= cj < ny:
        c = cj * nx + ci
        for k in range(edge_start[c], edge_start[c + 1]):
            j = edges[k]
            t = _edge_t(p[j, 0], p[j, 1], e[j, 0], e[j, 1], ox, oy, rx, ry, as_pymunk)
            if t < best or (t == best and t < INF and j < edge):     # the first edge on a tie
                best, edge = t, j
        leave = min(tx, ty)
        if best < leave - MARGIN or leave > length:
            break
        if tx < ty:
            ci, tx = ci + sx, tx + dx
        else:
            cj, ty = cj + sy, ty + dy
    return best, edge


@njit(cache=True, error_model="numpy")
def grid_hits(ox: np.ndarray, oy: np.ndarray, rx: np.ndarray, ry: np.ndarray, length: float, p: np.ndarray,
              e: np.ndarray, owner: np.ndarray, as_pymunk: bool, dist: np.ndarray, who: np.ndarray,
              corner: np.ndarray, size: np.ndarray, edge_start: np.ndarray, edges: np.ndarray,
              shape_start: np.ndarray, shapes: np.ndarray, first: np.ndarray) -> None:
    """first_hits, through the grid of build_grid (its arrays after `who`); a ray that starts
    outside the grid is cast against every edge."""
    nx, ny = size[0], size[1]
    for i in range(rx.shape[0]):
        ci, cj = int(math.floor((ox[i] - corner[0]) / CELL)), int(math.floor((oy[i] - corner[1]) / CELL))
        if not (0 <= ci < nx and 0 <= cj < ny):
            first_hits(ox[i:i + 1], oy[i:i + 1], rx[i:i + 1], ry[i:i + 1], length, p, e, owner, as_pymunk,
                       dist[i:i + 1], who[i:i + 1])
            continue
        if as_pymunk:                                    # inside a shape: a hit at 0, the lowest shape
            c, found = cj * nx + ci, -1
            for k in range(shape_start[c], shape_start[c + 1]):
                s = shapes[k]
                if (found < 0 or s < found) and _inside(ox[i], oy[i], s, p, e, first):
                    found = s
            if found >= 0:
                dist[i], who[i] = 0.0, found
                continue
        best, edge = _walk(ox[i], oy[i], rx[i], ry[i], length, p, e, as_pymunk, corner, size, edge_start, edges)
        if best > length or edge < 0:
            dist[i], who[i] = INF, -1
        else:
            dist[i], who[i] = best, owner[edge]


# ---- shapes that move: the grid holds the static shapes, moving ones are cast one by one --
# A pushed block would have the grid rebuilt every step; instead the grid covers the static
# shapes only and a world's few movable blocks are cast edge by edge.  Both halves give their
# first hit as (t, shape) with the lowest shape on a tie (the all-edges oracle's order, the
# edges in shape order), so the first hit over all shapes is the smaller pair of the two.

@njit(cache=True, error_model="numpy")
def merge_moving(ox: np.ndarray, oy: np.ndarray, rx: np.ndarray, ry: np.ndarray, length: float,
                 as_pymunk: bool, dist: np.ndarray, who: np.ndarray, static_ids: np.ndarray, p: np.ndarray,
                 e: np.ndarray, owner: np.ndarray, moving_ids: np.ndarray) -> None:
    """The static half's hits `who` (indices into static_ids) mapped to the world's shapes,
    then the moving shapes' edges p + u e (owner: indices into moving_ids) taken in."""
    t2, w2 = np.empty(1), np.empty(1, dtype=np.int64)
    for i in range(rx.shape[0]):
        if who[i] >= 0:
            who[i] = static_ids[who[i]]
        if p.shape[0] == 0:
            continue
        first_hits(ox[i:i + 1], oy[i:i + 1], rx[i:i + 1], ry[i:i + 1], length, p, e, owner, as_pymunk, t2, w2)
        if w2[0] >= 0:
            shape = moving_ids[w2[0]]
            if t2[0] < dist[i] or (t2[0] == dist[i] and (who[i] < 0 or shape < who[i])):
                dist[i], who[i] = t2[0], shape


# ---- many worlds in one call ------------------------------------------------------------
# batch.py packs every world's edges and grid end to end (each array with its offsets
# (N + 1,)); world k's rays are k * n:(k + 1) * n.  Each world is cast exactly as alone.

@njit(cache=True, error_model="numpy")
def grid_hits_many(n: int, ox: np.ndarray, oy: np.ndarray, rx: np.ndarray, ry: np.ndarray, length: np.ndarray,
                   as_pymunk: bool, dist: np.ndarray, who: np.ndarray, p: np.ndarray, e: np.ndarray,
                   owner: np.ndarray, edge_off: np.ndarray, corner: np.ndarray, size: np.ndarray,
                   edge_start: np.ndarray, edge_start_off: np.ndarray, edges: np.ndarray, edges_off: np.ndarray,
                   shape_start: np.ndarray, shape_start_off: np.ndarray, shapes: np.ndarray,
                   shapes_off: np.ndarray, first: np.ndarray, first_off: np.ndarray, static_ids: np.ndarray,
                   static_off: np.ndarray, mp: np.ndarray, me: np.ndarray, mowner: np.ndarray, moving_off: np.ndarray,
                   moving_ids: np.ndarray, moving_ids_off: np.ndarray) -> None:
    """grid_hits, then merge_moving, for world k's n rays against world k's shapes, every k."""
    for k in range(corner.shape[0]):
        a, b = k * n, (k + 1) * n
        e0, e1 = edge_off[k], edge_off[k + 1]
        grid_hits(ox[a:b], oy[a:b], rx[a:b], ry[a:b], length[k], p[e0:e1], e[e0:e1], owner[e0:e1], as_pymunk,
                  dist[a:b], who[a:b], corner[k], size[k], edge_start[edge_start_off[k]:edge_start_off[k + 1]],
                  edges[edges_off[k]:edges_off[k + 1]], shape_start[shape_start_off[k]:shape_start_off[k + 1]],
                  shapes[shapes_off[k]:shapes_off[k + 1]], first[first_off[k]:first_off[k + 1]])
        m0, m1 = moving_off[k], moving_off[k + 1]
        merge_moving(ox[a:b], oy[a:b], rx[a:b], ry[a:b], length[k], as_pymunk, dist[a:b], who[a:b],
                     static_ids[static_off[k]:static_off[k + 1]], mp[m0:m1], me[m0:m1], mowner[m0:m1],
                     moving_ids[moving_ids_off[k]:moving_ids_off[k + 1]])


@njit(cache=True)
def paint_many(row_top: np.ndarray, row_bottom: np.ndarray, palette: np.ndarray, images: np.ndarray) -> None:
    """paint for each world k: rows (N, width), palette (N, 2 + width, 3), images (N, h, w, 3)."""
    for k in range(images.shape[0]):
        paint(row_top[k], row_bottom[k], palette[k], images[k])


@njit(cache=True, error_model="numpy")
def discs_many(n: int, ox: np.ndarray, oy: np.ndarray, rx: np.ndarray, ry: np.ndarray, length: np.ndarray,
               as_pymunk: bool, dist: np.ndarray, who: np.ndarray, cx: np.ndarray, cy: np.ndarray,
               radius: float, disc_off: np.ndarray, base: np.ndarray, me: np.ndarray) -> None:
    """disc_hits for entry k's n rays and the discs disc_off[k]:disc_off[k + 1] of its world
    (robot j of it shape base[k] + j), robot me[k]'s own disc left out."""
    for k in range(base.shape[0]):
        a, b = k * n, (k + 1) * n
        for j in range(disc_off[k + 1] - disc_off[k]):
            if j != me[k]:
                c = disc_off[k] + j
                disc_hits(ox[a:b], oy[a:b], rx[a:b], ry[a:b], length[k], cx[c], cy[c], radius, base[k] + j,
                          as_pymunk, dist[a:b], who[a:b])
