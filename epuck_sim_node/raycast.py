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
        self._p, self._e, self._owner = self._edges()

    def _edges(self):
        """(E, 2) edge starts, (E, 2) edge vectors, (E,) index of the shape of each edge."""
        p, e, owner = [], [], []
        for k, shape in enumerate(self.shapes):
            verts = [shape.body.local_to_world(v) for v in shape.get_vertices()]
            n = len(verts)
            for i in range(n):
                a, b = verts[i], verts[(i + 1) % n]
                p.append((a.x, a.y))
                e.append((b.x - a.x, b.y - a.y))
                owner.append(k)
        return np.array(p), np.array(e), np.array(owner)

    def refresh(self) -> None:
        """Re-read the edges when some shape can move (a pushed block)."""
        if self._moving:
            self._p, self._e, self._owner = self._edges()

    def cast(self, origin: tuple[float, float], angles: np.ndarray, length: float):
        """First hits of rays from origin at the given world angles (n,).

        Returns (distance (n,), inf where nothing within length; shape index (n,), -1 there).
        """
        r = np.stack([np.cos(angles), np.sin(angles)], axis=1)          # (n, 2)
        q = self._p - np.asarray(origin)                               # (E, 2)
        e = self._e                                                    # (E, 2)
        denom = r[:, 0:1] * e[None, :, 1] - r[:, 1:2] * e[None, :, 0]  # (n, E): r x e
        qxe = q[:, 0] * e[:, 1] - q[:, 1] * e[:, 0]                    # (E,)
        qxr = q[None, :, 0] * r[:, 1:2] - q[None, :, 1] * r[:, 0:1]    # (n, E)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = qxe[None, :] / denom
            u = qxr / denom
        ok = (t >= 0) & (u >= 0) & (u <= 1) & (t <= length) & (denom != 0)
        t = np.where(ok, t, np.inf)
        first = np.argmin(t, axis=1)
        dist = t[np.arange(len(angles)), first]
        owner = np.where(np.isfinite(dist), self._owner[first], -1)
        return dist, owner
