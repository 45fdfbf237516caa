"""Many worlds sensed in one call: every world's IR rays in one compiled loop, every
camera's rays in another, the images painted in a third (compiled.py's *_many kernels).

Each world keeps its own pymunk space, its own noise generator and its own grid; a batch
only packs the grids end to end and casts world k's rays against world k's edges, so a
world reads exactly what it reads alone (tests/unit/epuck_sim_node/test_batch.py).  The
noise is drawn from each world's generator in the order a lone frame draws it (the IR,
then the camera).  The sensors are each world's first robot's; other robots in a world
are taken in as discs, as alone.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from epuck_common import epuck
from epuck_sim_node import compiled
from epuck_sim_node.camera import CameraModel
from epuck_sim_node.world import IrReading, World, camera_rays, ir_rays, palette, shade

N_IR = len(epuck.IR_SENSORS)


def _ends(parts: list[np.ndarray]) -> np.ndarray:
    """(N + 1,) where each part starts in the parts laid end to end."""
    return np.concatenate([[0], np.cumsum([len(x) for x in parts])]).astype(np.int64)


class Batch:
    """Reads the sensors of a list of worlds (compiled engine), the worlds changing freely
    between calls (a reset replaces one)."""

    def __init__(self) -> None:
        self._keys: list | None = None
        self._packed: tuple = ()
        self._table_key: list | None = None
        self._tables_now: tuple = ()
        self.camera = CameraModel()

    @staticmethod
    def check(worlds: Sequence[World]) -> None:
        for w in worlds:
            if not w.compiled:
                raise ValueError("a batch casts with the compiled engine: a world of engine 'reference' given")

    def _pack(self, worlds: Sequence[World]) -> tuple:
        """Every world's static edges and grid end to end with their offsets (packed again
        when the worlds change), then the moving shapes' edges (every call)."""
        parts = [w.edges() for w in worlds]
        key = [id(static) for static, _ in parts]
        if key != self._keys:
            statics = [static for static, _ in parts]
            packed = [np.concatenate([s.edges[f] for s in statics]) for f in range(3)]
            packed.append(_ends([s.edges[0] for s in statics]))
            packed += [np.stack([s.grid[0] for s in statics]), np.stack([s.grid[1] for s in statics])]
            for field in range(2, 7):
                arrays = [s.grid[field] for s in statics]
                packed += [np.concatenate(arrays), _ends(arrays)]
            packed += [np.concatenate([s.ids for s in statics]), _ends([s.ids for s in statics])]
            self._packed, self._keys = tuple(packed), key
            self._moving_ids = (np.concatenate([m.ids for _, m in parts]), _ends([m.ids for _, m in parts]))
        moving = [m.edges() for _, m in parts]
        edges = tuple(np.concatenate([m[f] for m in moving]) for f in range(3))
        return self._packed + edges + (_ends([m[0] for m in moving]),) + self._moving_ids

    def _cast(self, worlds, packed, ox, oy, rx, ry, length: np.ndarray, ir: bool):
        """(N, n) first hits and shapes of (N, n) rays, world k's against world k."""
        n_worlds, n = rx.shape
        dist, who = np.empty(n_worlds * n), np.empty(n_worlds * n, dtype=np.int64)
        flat = [np.ascontiguousarray(a).reshape(-1) for a in (ox, oy, rx, ry)]
        compiled.grid_hits_many(n, *flat, length, ir, dist, who, *packed)
        dist, who = dist.reshape(n_worlds, n), who.reshape(n_worlds, n)
        for k, w in enumerate(worlds):
            if len(w.robots) > 1:
                w.other_robot_hits(ox[k], oy[k], rx[k], ry[k], float(length[k]), 0, ir, dist[k], who[k])
        return dist, who

    def _tables(self, worlds: Sequence[World]) -> tuple:
        """The worlds' shape tables end to end: heights, colours, where each world's start,
        backdrops (N, 2, 3); made again when the worlds change."""
        key = [id(w) for w in worlds]
        if key != self._table_key:
            self._tables_now = (np.concatenate([w.heights for w in worlds]),
                                np.concatenate([w.colors for w in worlds]),
                                _ends([w.heights for w in worlds])[:-1, None],
                                np.stack([w.backdrop for w in worlds]))
            self._table_key = key
        return self._tables_now

    def sense(self, worlds: Sequence[World]) -> tuple[list[IrReading], np.ndarray]:
        """Each world's first robot's IR reading and (N, 39, 52, 3) uint8 camera image, one
        draw of each world's noise, as World.read_ir and World.camera_image give them."""
        self.check(worlds)
        poses = np.array([w.robots[0].pose for w in worlds])                   # (N, 3)
        heights, colors, start, backdrop = self._tables(worlds)
        rays = ir_rays(poses)                                                   # (4, N, 8)
        packed = self._pack(worlds)
        dist, who = self._cast(worlds, packed, *rays, np.full(len(worlds), epuck.IR_MAX_RANGE), ir=True)
        red = np.where(who >= 0, colors[(start + who) % len(colors), 0], 1.0)
        readings = _readings(worlds, dist, red)
        origin, angles = camera_rays(poses, self.camera.x, worlds[0].column_angles)
        n = angles.shape[1]
        ox, oy = np.repeat(origin[:, :1], n, axis=1), np.repeat(origin[:, 1:], n, axis=1)
        reach = np.array([w.camera_reach for w in worlds])
        dist, owner = self._cast(worlds, packed, ox, oy, np.cos(angles), np.sin(angles), reach, ir=False)
        # owner -1 (nothing hit) takes a neighbour's entry, unused as alone (the depth is inf)
        at = (start + owner) % len(heights)
        depth, top, color = shade(dist, heights[at], colors[at], worlds[0].cos_angles)
        row_top, row_bottom = self.camera.rows(depth, top)
        images = np.empty((len(worlds), self.camera.height, self.camera.width, 3), dtype=np.uint8)
        compiled.paint_many(row_top, row_bottom, palette(backdrop, color), images)
        for k, w in enumerate(worlds):
            if w.camera_noisy:                        # painted again with the noise, drawn as alone
                images[k] = w.camera_from_hits(dist[k], owner[k])
        return readings, images


def _readings(worlds: Sequence[World], dist: np.ndarray, red: np.ndarray) -> list[IrReading]:
    """World.ir_reading for (N, 8) hits at once; each world's noise from its own generator."""
    d = np.minimum(dist, epuck.IR_MAX_RANGE)
    raw = epuck.ir_raw(d)
    scaling = np.array([w.config.ir_color_scaling for w in worlds])[:, None]
    raw = raw * np.where(scaling & np.isfinite(dist), 0.2 + 0.8 * red, 1.0)
    z = np.zeros_like(raw)
    for k, w in enumerate(worlds):
        if w.settings.ir_noise:
            z[k] = w.rng.standard_normal(N_IR)
    raw = raw * (1.0 + epuck.ir_noise_fraction(d) * z)
    raw = np.minimum(np.maximum(raw, 0.0), epuck.IR_TABLE_RAW[0])
    ranges = np.where(np.isfinite(dist), epuck.ir_distance(raw), np.inf).astype(np.float32)
    return [IrReading(raw=raw[k], range=ranges[k], true_distance=dist[k]) for k in range(len(worlds))]
