"""Many rays at once against the world's polygons, for the camera.

The IR sensors cast their eight rays with pymunk's `segment_query_first`.  The camera needs
52 rays per frame, and pymunk's per-call overhead would make the camera most of the cost
of a step; every shape in the world but the robot is a convex polygon, so the camera casts
its rays against all polygon edges in one numpy expression instead.  A test checks that
both casters agree ray by ray.

For a ray o + t r (|r| = 1) and an edge p + u e (0 <= u <= 1):
    t = ((p - o) x e) / (r x e),   u = ((p - o) x r) / (r x e)
the first hit is the smallest t >= 0 over the edges with 0 <= u <= 1.
"""
from __future__ import annotations

import numpy as np
import pymunk


class PolygonCaster:
    def __init__(self, shapes: list[pymunk.Poly]) -> None:
        self.shapes = shapes
        self._moving = any(s.body.body_type != pymunk.Body.STATIC for s in shapes)
        self._p, self._e, self._owner, self._cross = self._edges()

    def _edges(self):
        """(E, 2) edge starts, (E, 2) edge vectors, (E,) index of the shape of each edge,
        and the (2, 2E) matrix of cast(): its first E columns (e_y, -e_x) of each edge."""
        p, e, owner = [], [], []
        for k, shape in enumerate(self.shapes):
            verts = [shape.body.local_to_world(v) for v in shape.get_vertices()]
            n = len(verts)
            for i in range(n):
                a, b = verts[i], verts[(i + 1) % n]
                p.append((a.x, a.y))
                e.append((b.x - a.x, b.y - a.y))
                owner.append(k)
        p, e = np.array(p).reshape(-1, 2), np.array(e).reshape(-1, 2)
        # r x e = r . (e_y, -e_x): the cross products of every ray with every edge are one
        # matrix product (2, E) with the rays' directions, beside r x q in the same product.
        cross = np.empty((2, 2 * len(p)))
        cross[0, :len(p)], cross[1, :len(p)] = e[:, 1], -e[:, 0]
        return p, e, np.array(owner, dtype=int), cross

    @property
    def moving(self) -> bool:
        """Some shape can move (a pushed block): its edges are re-read each refresh."""
        return self._moving

    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(E, 2) edge starts, (E, 2) edge vectors, (E,) each edge's shape: for compiled.py."""
        return self._p, self._e, self._owner

    def refresh(self) -> None:
        """Re-read the edges when some shape can move (a pushed block)."""
        if self._moving:
            self._p, self._e, self._owner, self._cross = self._edges()

    def cast(self, origin: tuple[float, float], angles: np.ndarray, length: float):
        """First hits of rays from origin at the given world angles (n,).

        Returns (distance (n,), inf where nothing within length; shape index (n,), -1 there).
        """
        r = np.empty((len(angles), 2))                                 # (n, 2) unit directions
        np.cos(angles, out=r[:, 0])
        np.sin(angles, out=r[:, 1])
        q = self._p - origin                                           # (E, 2) origin -> edge start
        e, n_edges = self._e, len(self._p)
        cross = self._cross
        cross[0, n_edges:], cross[1, n_edges:] = -q[:, 1], q[:, 0]       # r x q = r . (-q_y, q_x)
        rx = r @ cross                                                 # (n, 2E): r x e, r x q
        denom, qxr = rx[:, :n_edges], rx[:, n_edges:]
        qxe = q[:, 0] * e[:, 1] - q[:, 1] * e[:, 0]                    # (E,)
        with np.errstate(divide="ignore", invalid="ignore"):           # rays parallel to an edge
            inv = 1.0 / denom
            t = qxe * inv                                              # 0 * inf there: NaN, expected
            u = qxr * inv
        # NaN (parallel) fails every comparison, so it is never a hit.
        t = np.where((t >= 0) & (u >= 0) & (u <= 1), t, np.inf)
        first = t.argmin(axis=1)
        dist = t[np.arange(len(angles)), first]
        missed = dist > length                                         # inf too
        dist[missed] = np.inf
        owner = self._owner[first]
        owner[missed] = -1
        return dist, owner
