"""Many robots sensed in one call: every robot's IR rays in one compiled loop, every
camera's rays in another, the images painted in a third (compiled.py's *_many kernels).
The robots can be of many worlds (a batched env), of one world (32 robots), or both.

Each world keeps its own pymunk space, its own noise generator and its own grid; a batch
only packs the grids end to end and casts robot k's rays against its world's edges and
the other robots' discs, so each reads exactly what it reads alone
(tests/unit/epuck_sim_node/test_batch.py).  The noise is drawn first, from each world's
generator in the order lone frames draw it (robot by robot: its IR, then its camera).
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from epuck_common import epuck
from epuck_sim_node import compiled
from epuck_sim_node.camera import CameraModel
from epuck_sim_node.world import IrReading, World, camera_rays, ir_readings, ir_rays, palette, shade

N_IR = len(epuck.IR_SENSORS)


def _ends(parts: list[np.ndarray]) -> np.ndarray:
    """(N + 1,) where each part starts in the parts laid end to end."""
    return np.concatenate([[0], np.cumsum([len(x) for x in parts])]).astype(np.int64)


class Batch:
    """Reads the sensors of a list of (world, robot) entries (compiled engine), the worlds
    changing freely between calls (a reset replaces one)."""

    def __init__(self) -> None:
        self._keys: list | None = None
        self._packed: tuple = ()
        self._table_key: list | None = None
        self._tables_now: tuple = ()
        self._no_moving: tuple | None = None     # the packed moving half when no world has moving shapes
        self.camera = CameraModel()

    @staticmethod
    def check(worlds: Sequence[World]) -> None:
        for w in worlds:
            if not w.compiled:
                raise ValueError("a batch casts with the compiled engine: a world of engine 'reference' given")

    def _pack(self, worlds: Sequence[World]) -> tuple:
        """Every entry's world's static edges and grid end to end with their offsets (packed
        again when the worlds change), then the moving shapes' edges (every call)."""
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
            self._no_moving = None
            if all(m.caster is None for _, m in parts):   # nothing moves: the empty half once
                self._no_moving = self._moving_edges([m.edges() for _, m in parts])
        return self._packed + (self._no_moving or self._moving_edges([m.edges() for _, m in parts]))

    def _moving_edges(self, moving: list[tuple]) -> tuple:
        edges = tuple(np.concatenate([m[f] for m in moving]) for f in range(3))
        return edges + (_ends([m[0] for m in moving]),) + self._moving_ids

    def _cast(self, packed, discs, ox, oy, rx, ry, length: np.ndarray, ir: bool):
        """(N, n) first hits and shapes of (N, n) rays, entry k's against its world."""
        n_entries, n = rx.shape
        dist, who = np.empty(n_entries * n), np.empty(n_entries * n, dtype=np.int64)
        flat = [np.ascontiguousarray(a).reshape(-1) for a in (ox, oy, rx, ry)]
        compiled.grid_hits_many(n, *flat, length, ir, dist, who, *packed)
        if discs is not None:
            compiled.discs_many(n, *flat, length if ir else np.full(n_entries, np.inf), ir, dist, who, *discs)
        return dist.reshape(n_entries, n), who.reshape(n_entries, n)

    def _tables(self, worlds: Sequence[World]) -> tuple:
        """The entries' worlds' shape tables end to end: heights, colours, where each entry's
        start, backdrops (N, 2, 3); made again when the worlds change."""
        key = [id(w) for w in worlds]
        if key != self._table_key:
            self._tables_now = (np.concatenate([w.heights for w in worlds]),
                                np.concatenate([w.colors for w in worlds]),
                                _ends([w.heights for w in worlds])[:-1, None],
                                np.stack([w.backdrop for w in worlds]))
            self._table_key = key
        return self._tables_now

    def sense(self, worlds: Sequence[World], robots: Sequence[int] | None = None
              ) -> tuple[list[IrReading], np.ndarray]:
        """Robot robots[k] (default 0) of worlds[k]: its IR reading and (N, 39, 52, 3) uint8
        camera image, as World.read_ir and World.camera_image give them, frame by frame."""
        self.check(worlds)
        robots = [0] * len(worlds) if robots is None else list(robots)
        poses = np.array([w.robots[i].pose for w, i in zip(worlds, robots)])      # (N, 3)
        ir_noise, camera_noise = _draw_noise(worlds)
        heights, colors, start, backdrop = self._tables(worlds)
        packed, discs = self._pack(worlds), _discs(worlds, robots)
        dist, who = self._cast(packed, discs, *ir_rays(poses), np.full(len(worlds), epuck.IR_MAX_RANGE), ir=True)
        red = np.where(who >= 0, colors[(start + who) % len(colors), 0], 1.0)
        readings = _readings(worlds, dist, red, ir_noise)
        origin, angles = camera_rays(poses, self.camera.x, worlds[0].column_angles)
        n = angles.shape[1]
        ox, oy = np.repeat(origin[:, :1], n, axis=1), np.repeat(origin[:, 1:], n, axis=1)
        reach = np.array([w.camera_reach for w in worlds])
        dist, owner = self._cast(packed, discs, ox, oy, np.cos(angles), np.sin(angles), reach, ir=False)
        # owner -1 (nothing hit) takes a neighbour's entry, unused as alone (the depth is inf)
        at = (start + owner) % len(heights)
        depth, top, color = shade(dist, heights[at], colors[at], worlds[0].cos_angles)
        row_top, row_bottom = self.camera.rows(depth, top)
        images = np.empty((len(worlds), self.camera.height, self.camera.width, 3), dtype=np.uint8)
        compiled.paint_many(row_top, row_bottom, palette(backdrop, color), images)
        for k, noise in camera_noise.items():          # painted again with its noise
            images[k] = worlds[k].camera_from_hits(dist[k], owner[k], noise)
        return readings, images


def _draw_noise(worlds: Sequence[World]) -> tuple[np.ndarray, dict[int, np.ndarray]]:
    """(N, 8) the IR noise's normal draws (0 where a world has none) and the camera noise of
    the entries that have it, drawn in the entries' order as lone frames draw them."""
    ir = np.zeros((len(worlds), N_IR))
    camera: dict[int, np.ndarray] = {}
    for k, w in enumerate(worlds):
        if w.settings.ir_noise:
            ir[k] = w.rng.standard_normal(N_IR)
        if w.camera_noisy:
            camera[k] = w.camera_noise_draw()
    return ir, camera


def _discs(worlds: Sequence[World], robots: list[int]):
    """discs_many's arrays for the entries' worlds with several robots (None: none has)."""
    if all(len(w.robots) == 1 for w in worlds):
        return None
    of_world: dict[int, np.ndarray] = {}          # a world's robots read once, however many entries it has
    for w in worlds:
        if id(w) not in of_world:
            of_world[id(w)] = np.array([r.body.position for r in w.robots])
    centres = [of_world[id(w)] for w in worlds]
    cx, cy = np.concatenate(centres).T.copy()
    base = np.array([len(w.surfaces) for w in worlds], dtype=np.int64)
    return cx, cy, epuck.BODY_RADIUS, _ends(centres), base, np.array(robots, dtype=np.int64)


def _readings(worlds: Sequence[World], dist: np.ndarray, red: np.ndarray, z: np.ndarray) -> list[IrReading]:
    """World.ir_reading for (N, 8) hits at once, with the noise's draws z (N, 8)."""
    scaling = np.array([w.config.ir_color_scaling for w in worlds])[:, None]
    raw, ranges = ir_readings(dist, red, z, scaling)
    return [IrReading(raw=raw[k], range=ranges[k], true_distance=dist[k]) for k in range(len(worlds))]
