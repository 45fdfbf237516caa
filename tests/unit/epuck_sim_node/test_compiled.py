"""The compiled engine (compiled.py) against the reference (pymunk's IR rays, numpy's camera):
ray by ray on poses anywhere in worlds of every family (inside blocks and walls too), and
run by run on the fast path."""
from __future__ import annotations

import numpy as np
import pytest

from epuck_eval import controllers
from epuck_eval.episode import run_fast
from epuck_eval.families import FAMILIES, robots_world, write_family
from epuck_sim_node.world import SimSettings, World
from epuck_sim_node.world_config import load_world

ENGINES = ("reference", "compiled")


def worlds(tmp_path):
    files = [f for family in FAMILIES for f in write_family(tmp_path, family, 11, 2)]
    several = tmp_path / "robots.yml"
    several.write_text(robots_world(4, 3))
    return [load_world(f) for f in files + [several]]


def place(world: World, robot: int, pose) -> None:
    """The robot moved there, its shape's cached place too (a step would do that)."""
    body = world.robots[robot].body
    body.position, body.angle = pose[:2], pose[2]
    world.space.reindex_shapes_for_body(body)


def test_the_sensors_see_the_same_ray_by_ray_anywhere(tmp_path):
    rng = np.random.default_rng(5)
    compared = 0
    for cfg in worlds(tmp_path):
        pair = [World(cfg, 0, SimSettings(engine=e)) for e in ENGINES]
        w, h = cfg.arena_width, cfg.arena_height
        for _ in range(25):
            robot = int(rng.integers(len(pair[0].robots)))
            pose = (rng.uniform(-w / 2, w / 2), rng.uniform(-h / 2, h / 2), rng.uniform(-np.pi, np.pi))
            for world in pair:
                place(world, robot, pose)
            (d_ref, red_ref), (d_com, red_com) = (world.ir_hits(robot) for world in pair)
            assert np.array_equal(np.isinf(d_ref), np.isinf(d_com)), (cfg.file, pose, d_ref, d_com)
            assert d_com == pytest.approx(d_ref, rel=1e-12, abs=1e-15) and np.array_equal(red_ref, red_com)
            assert np.array_equal(pair[0].camera_image(robot), pair[1].camera_image(robot))
            compared += 1
    assert compared == 25 * (2 * len(FAMILIES) + 1)


def test_a_sensor_inside_a_block_reads_0_as_pymunk_does(tmp_path):
    cfg = load_world(None)
    green = cfg.block("green")
    pair = [World(cfg, 0, SimSettings(engine=e)) for e in ENGINES]
    for world in pair:
        place(world, 0, (green.x - 0.03, green.y, 0.0))          # front sensors inside the block
    (d_ref, _), (d_com, _) = (world.ir_hits() for world in pair)
    assert (d_ref == 0.0).any() and np.array_equal(d_ref == 0.0, d_com == 0.0)


@pytest.mark.parametrize("family", ["open-6", "corridor", "behind", "movable"])
def test_runs_on_either_engine_are_the_same_run(tmp_path, family):
    [world] = write_family(tmp_path, family, 21, 1)
    ref, com = (run_fast(str(world), 3, controllers.make("ann"), 40.0, settings=SimSettings(engine=e))
                for e in ENGINES)
    assert (com.reached_target, com.collisions, com.time_to_target_s) == \
           (ref.reached_target, ref.collisions, ref.time_to_target_s)
    a, b = np.array(ref.trajectory), np.array(com.trajectory)
    assert a.shape == b.shape and np.allclose(a, b, rtol=0, atol=1e-6)


@pytest.mark.parametrize("blocks", [0, 16, 200])
def test_the_grid_finds_the_hits_of_every_edge_ray_by_ray(blocks):
    from epuck_sim_node import compiled
    from epuck_sim_node.world_config import parse_world
    from safeio.yamlfile import parse_yaml
    side = max(1.0, round((blocks / 6) ** 0.5, 2))
    cfg = parse_world(parse_yaml(f"arena: {{width: {side}, height: {side}}}\nrandom: {{blocks: {blocks}, seed: 2}}\n",
                                 "dense.yml"))
    world = World(cfg, 0, SimSettings(engine="compiled"))
    p, e, owner = world._caster.edges()
    grid = compiled.build_grid(p, e, owner)
    rng = np.random.default_rng(blocks)
    n = 3000
    ox, oy = (rng.uniform(-0.6 * side, 0.6 * side, n) for _ in range(2))      # some outside the arena
    angle = rng.uniform(-np.pi, np.pi, n)
    rx, ry = np.cos(angle), np.sin(angle)
    for as_pymunk, length in ((True, 0.07), (False, 3.0 * side)):
        every = np.empty(n), np.empty(n, dtype=np.int64)
        cells = np.empty(n), np.empty(n, dtype=np.int64)
        compiled.first_hits(ox, oy, rx, ry, length, p, e, owner, as_pymunk, *every)
        compiled.grid_hits(ox, oy, rx, ry, length, p, e, owner, as_pymunk, *cells, *grid)
        assert np.array_equal(every[0], cells[0]) and np.array_equal(every[1], cells[1])
        assert np.isfinite(every[0]).sum() > n // 20                       # rays that hit something


def test_moving_blocks_are_cast_beside_the_static_grid():
    """Pushed blocks are cast edge by edge beside the static shapes' grid: the first hits are
    those of every edge at once (the oracle), ray by ray, while the robot pushes them."""
    from epuck_sim_node import compiled
    from epuck_sim_node.world_config import parse_world
    from safeio.yamlfile import parse_yaml
    blocks = "\n".join(f"  - {{name: b{k}, pose: [{0.1 + 0.06 * k}, {0.02 * (k % 2)}, 0], size: [0.04, 0.04],"
                       f" movable: {str(k % 2 == 0).lower()}}}" for k in range(6))
    cfg = parse_world(parse_yaml(f"arena: {{width: 1.0, height: 1.0}}\nrobot: {{pose: [-0.05, 0, 0]}}\n"
                                 f"blocks:\n{blocks}\n", "push.yml"))
    world = World(cfg, 0, SimSettings(engine="compiled"))
    assert world.edges()[1].caster is not None
    rng = np.random.default_rng(1)
    n = 400
    for frame in range(30):
        world.set_wheel_speeds(6.0, 6.0)
        world.step()
        world._caster.refresh()
        p, e, owner = world._caster.edges()
        ox, oy = (rng.uniform(-0.45, 0.45, n) for _ in range(2))
        angle = rng.uniform(-np.pi, np.pi, n)
        rx, ry = np.cos(angle), np.sin(angle)
        for as_pymunk, length in ((True, 0.07), (False, 2.0)):
            every = np.empty(n), np.empty(n, dtype=np.int64)
            compiled.first_hits(ox, oy, rx, ry, length, p, e, owner, as_pymunk, *every)
            dist, who = world._cast_compiled(ox, oy, rx, ry, length, 0, as_pymunk)
            # one robot: its own disc is not cast, so the polygons are all there is
            assert np.array_equal(every[0], dist) and np.array_equal(every[1], who), frame
    moved = [b for b in world.config.blocks if b.movable]
    assert any(abs(s.body.position.x - b.x) > 0.01 for s, b in zip(world.edges()[1].caster.shapes, moved))
