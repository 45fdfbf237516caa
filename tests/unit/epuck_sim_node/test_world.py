"""The simulated world, without ROS: motion, IR, camera, contacts, determinism."""
import math

import numpy as np
import pytest

from safeio.errors import InputError
from epuck_common import epuck
from epuck_sim_node import topdown
from epuck_sim_node.world import SimSettings, World
from epuck_sim_node.world_config import Block, Wall, WorldConfig, load_world, parse_world, with_seed_layout
from safeio.yamlfile import parse_yaml

QUIET = SimSettings(ir_noise=False, camera_noise=False, odometry_noise=0.0)


def empty(size=2.0, pose=(0.0, 0.0, 0.0), **kw) -> WorldConfig:
    return WorldConfig(file="test", arena_width=size, arena_height=size, robot_pose=pose, **kw)


def drive(world, left, right, seconds):
    world.set_wheel_speeds(left, right)
    for _ in range(round(seconds / world.settings.control_period)):
        world.step()


def test_straight_driving_covers_the_predicted_distance():
    w = World(empty(pose=(-0.5, 0.0, 0.0)), settings=QUIET)
    drive(w, 3.0, 3.0, 4.096)
    expected = 3.0 * epuck.WHEEL_RADIUS * 4.096          # v * t
    x, y, th = w.pose
    assert x + 0.5 == pytest.approx(expected, rel=0.02)
    assert abs(y) < 1e-6 and abs(th) < 1e-6
    # wheel odometry integrates the same wheel speeds
    assert w.odom[0] + 0.5 == pytest.approx(expected, rel=1e-9)


def test_spin_in_place_turns_by_the_predicted_angle():
    w = World(empty(), settings=QUIET)
    drive(w, -3.0, 3.0, 1.024)
    omega = 2 * 3.0 * epuck.WHEEL_RADIUS / epuck.AXLE_LENGTH
    x, y, th = w.pose
    assert th == pytest.approx(omega * 1.024, rel=0.02)
    assert math.hypot(x, y) < 1e-3


def test_wheel_speeds_are_clamped_to_the_max():
    w = World(empty(), settings=QUIET)
    w.set_wheel_speeds(100.0, -100.0)
    assert list(w.wheels) == [epuck.MAX_WHEEL_SPEED, -epuck.MAX_WHEEL_SPEED]


def wall_in_front_of(sensor, distance, thickness=0.01):
    """A short wall perpendicular to the sensor's ray, its face `distance` from the sensor."""
    ux, uy = math.cos(sensor.heading), math.sin(sensor.heading)
    cx, cy = sensor.x + (distance + thickness / 2) * ux, sensor.y + (distance + thickness / 2) * uy
    return Wall(cx - 0.03 * uy, cy + 0.03 * ux, cx + 0.03 * uy, cy - 0.03 * ux, thickness, (0.5, 0.5, 0.5))


@pytest.mark.parametrize("sensor", epuck.IR_SENSORS, ids=lambda s: s.name)
@pytest.mark.parametrize("distance", [0.005, 0.01, 0.02, 0.03, 0.045, 0.06, 0.065])
def test_each_ir_sensor_reads_a_wall_as_the_lookup_table_says(sensor, distance):
    w = World(empty(walls=(wall_in_front_of(sensor, distance),)), settings=QUIET)
    reading = w.read_ir()
    i = epuck.IR_NAMES.index(sensor.name)
    assert reading.true_distance[i] == pytest.approx(distance, abs=1e-9)
    assert reading.raw[i] == pytest.approx(float(np.interp(distance, epuck.IR_TABLE_DISTANCE,
                                                           epuck.IR_TABLE_RAW)), rel=1e-9)
    assert reading.range[i] == pytest.approx(distance, abs=1e-9)


def test_nothing_in_range_reads_the_last_table_value_and_inf_range():
    w = World(empty(), settings=QUIET)
    reading = w.read_ir()
    assert np.all(reading.raw == epuck.IR_TABLE_RAW[-1])
    assert np.all(np.isposinf(reading.range))


def test_ir_noise_follows_the_table_and_the_seed():
    sensor = epuck.IR_SENSORS[0]
    cfg = empty(walls=(wall_in_front_of(sensor, 0.03),))
    raws = np.array([World(cfg, seed=s).read_ir().raw[0] for s in range(400)])
    expected = np.interp(0.03, epuck.IR_TABLE_DISTANCE, epuck.IR_TABLE_RAW)
    assert raws.mean() == pytest.approx(expected, rel=0.01)
    assert raws.std() / expected == pytest.approx(0.0241, rel=0.15)


def test_ir_colour_scaling_dims_the_response_to_dark_red_surfaces():
    sensor = epuck.IR_SENSORS[0]
    wall = wall_in_front_of(sensor, 0.02)
    green_wall = Wall(wall.x0, wall.y0, wall.x1, wall.y1, wall.thickness, (0.0, 1.0, 0.0))
    plain = World(empty(walls=(green_wall,)), settings=QUIET).read_ir().raw[0]
    scaled = World(empty(walls=(green_wall,), ir_color_scaling=True), settings=QUIET).read_ir().raw[0]
    assert scaled == pytest.approx(0.2 * plain)


@pytest.mark.parametrize("angle", [0.3, 0.0, -0.3])
def test_camera_sees_a_block_where_geometry_puts_it(angle):
    d = 0.4
    cam_x = epuck.CAMERA_POSITION[0]
    block = Block("b", cam_x + d * math.cos(angle), d * math.sin(angle), angle, 0.02, 0.03, (0.0, 1.0, 0.0))
    w = World(empty(blocks=(block,)), settings=QUIET)
    img = w.camera_image()
    assert img.shape == (epuck.CAMERA_HEIGHT, epuck.CAMERA_WIDTH, 3) and img.dtype == np.uint8
    green = (img[:, :, 1].astype(int) - (img[:, :, 0].astype(int) + img[:, :, 2]) // 2) > 60
    cols = np.flatnonzero(green.any(axis=0))
    f = (epuck.CAMERA_WIDTH / 2) / math.tan(epuck.CAMERA_FOV / 2)
    expected = epuck.CAMERA_WIDTH / 2 - f * math.tan(angle)          # image x of the block's centre
    assert cols.size >= 1
    assert abs(cols.mean() + 0.5 - expected) <= 1.0
    # a 3 cm face at 0.4 m spans about f * 0.03 / 0.4 pixels
    assert abs(cols.size - f * 0.03 / d) <= 2
    # it stands on the floor: floor below it, background or wall above it
    rows = np.flatnonzero(green[:, cols[len(cols) // 2]])
    assert rows.max() < epuck.CAMERA_HEIGHT - 1 and rows.max() > epuck.CAMERA_HEIGHT / 2


def test_camera_object_height_shrinks_with_distance():
    heights = []
    for d in (0.15, 0.3, 0.6):
        block = Block("b", epuck.CAMERA_POSITION[0] + d, 0.0, 0.0, 0.02, 0.2, (0.0, 1.0, 0.0))
        img = World(empty(blocks=(block,)), settings=QUIET).camera_image()
        col = img[:, 26].astype(int)
        heights.append(int((col[:, 1] - (col[:, 0] + col[:, 2]) / 2 > 60).sum()))
    assert heights[0] > heights[1] > heights[2] > 0


def test_robot_cannot_pass_through_a_wall_at_full_speed():
    w = World(empty(size=1.0, pose=(0.0, 0.0, 0.0)), settings=QUIET)
    drive(w, epuck.MAX_WHEEL_SPEED, epuck.MAX_WHEEL_SPEED, 10.0)
    x, y, th = w.pose
    assert x <= 0.5 - epuck.BODY_RADIUS + 1e-3       # inner face of the wall at x = 0.5
    assert x > 0.5 - epuck.BODY_RADIUS - 0.01        # and it did get there
    assert abs(y) < 0.01 and abs(th) < 0.05          # pushing did not make it explode


def test_a_collision_is_counted_once():
    w = World(empty(size=1.0), settings=QUIET)
    drive(w, epuck.MAX_WHEEL_SPEED, epuck.MAX_WHEEL_SPEED, 6.0)   # reach the wall and keep pushing
    assert w.collisions == 1
    drive(w, -epuck.MAX_WHEEL_SPEED, -epuck.MAX_WHEEL_SPEED, 1.0)
    drive(w, epuck.MAX_WHEEL_SPEED, epuck.MAX_WHEEL_SPEED, 2.0)
    assert w.collisions == 2


def test_touching_the_target_is_reaching_it_not_a_collision():
    target = Block("goal", 0.3, 0.0, 0.0, 0.08, 0.08, (0.1, 0.8, 0.1))
    w = World(empty(blocks=(target,), target="goal", reach_distance=0.02), settings=QUIET)
    assert not w.target_reached()
    assert w.target_distance() == pytest.approx(0.3 - 0.04 - epuck.BODY_RADIUS)
    drive(w, 5.0, 5.0, 3.0)
    assert w.target_reached() and w.collisions == 0


def test_the_same_seed_gives_the_same_run_bit_for_bit():
    def run(seed):
        w = World(load_world(), seed=seed)
        log = []
        for k in range(60):
            raw = w.read_ir().raw
            # a crude reactive rule, so that the noise steers the trajectory
            w.set_wheel_speeds(4.0 + raw[0] / 500, 4.0 + raw[7] / 500 + (k % 7) * 0.1)
            w.step()
            log.append((w.pose, tuple(raw), w.camera_image().tobytes()))
        return log
    a, b, c = run(3), run(3), run(4)
    assert a == b
    assert [r[1] for r in a] != [r[1] for r in c]


def test_generated_worlds_are_seeded_and_free_of_overlaps():
    cfg = parse_world(parse_yaml("random: {blocks: 8}\ntarget: green\n", "gen.yml"))
    one = with_seed_layout(cfg, np.random.default_rng(5))
    two = with_seed_layout(cfg, np.random.default_rng(5))
    other = with_seed_layout(cfg, np.random.default_rng(6))
    assert one == two and one != other
    assert len(one.blocks) == 9 and one.block("green") is not None
    pts = [(b.x, b.y, 0.5 * math.hypot(b.sx, b.sy)) for b in one.blocks]
    pts.append((one.robot_pose[0], one.robot_pose[1], epuck.BODY_RADIUS))
    for i in range(len(pts)):
        for j in range(i):
            (xi, yi, ri), (xj, yj, rj) = pts[i], pts[j]
            assert math.hypot(xi - xj, yi - yj) > ri + rj
    w = World(cfg, seed=5)
    assert w.collisions == 0 and w.config == one


def test_the_default_world_is_the_reports_arena():
    cfg = load_world()
    assert cfg.target == "green" and cfg.block("green").color == (0.1, 0.8, 0.1)
    assert len({b.color for b in cfg.blocks}) >= 4


@pytest.mark.parametrize("text,path,line,words", [
    ("arena: {width: -1}\n", "arena.width", 1, "must be positive"),
    ("blocks:\n  - {pose: [0, 0], colour: red}\n", "blocks.0.colour", 2, "did you mean 'color'"),
    ("blocks:\n  - {pose: [0, 0], color: grean}\n", "blocks.0.color", 2, "did you mean 'green'"),
    ("blocks:\n  - {pose: [3, 0]}\n", "blocks.0.pose", 2, "outside"),
    ("robot: {pose: [0, 0]}\ntarget: gren\nblocks:\n  - {name: green, pose: [0.3, 0]}\n", "target", 2,
     "did you mean 'green'"),
    ("robt: {pose: [0, 0]}\n", "robt", 1, "did you mean 'robot'"),
    ("robots: {pose: [0, 0]}\n", "robots", 1, "expected a list"),
])
def test_bad_world_files(text, path, line, words):
    with pytest.raises(InputError) as err:
        parse_world(parse_yaml(text, "w.yml"))
    assert err.value.path == path and err.value.line == line and words in str(err.value)
    assert str(err.value).startswith(f"w.yml:{line}: {path}: ")


def test_topdown_picture_shows_robot_trail_and_target(tmp_path):
    w = World(load_world(), settings=QUIET)
    drive(w, 4.0, 4.0, 2.0)
    img = topdown.render(w, px_per_m=200)
    H, W, _ = img.shape
    assert img.dtype == np.uint8 and abs(H - W) <= 1
    def pixel(x, y):
        return img[int((w.config.arena_height / 2 + 0.03 - y) * 200), int((x + w.config.arena_width / 2 + 0.03) * 200)]
    x, y, th = w.pose
    behind = (x - 0.02 * math.cos(th), y - 0.02 * math.sin(th))     # the white nose points ahead
    assert tuple(pixel(*behind)) == tuple(np.rint(topdown.ROBOT_COLOR * 255).astype(np.uint8))
    sx, sy = w.trail[len(w.trail) // 2]
    assert tuple(pixel(sx, sy)) == tuple(np.rint(topdown.TRAIL_COLOR * 255).astype(np.uint8))
    green = w.config.block("green")
    assert tuple(pixel(green.x, green.y)) == tuple(np.rint(np.array(green.color) * 255).astype(np.uint8))
    png = topdown.save_png(w, tmp_path / "top.png")
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_camera_caster_agrees_with_pymunk_ray_casts():
    from epuck_sim_node.world import RAY_FILTER
    cfg = load_world()
    moving = Block("pushed", 0.1, 0.3, 0.3, 0.05, 0.07, (1.0, 0.0, 1.0), movable=True)
    cfg = WorldConfig(**{**cfg.__dict__, "blocks": cfg.blocks + (moving,),
                         "walls": (Wall(-0.2, -0.4, -0.2, 0.0, 0.02, (0.5, 0.5, 0.5)),)})
    w = World(cfg, settings=QUIET)
    rng = np.random.default_rng(1)
    polys = w._caster.shapes
    for k in range(40):
        if k == 20:                                  # push the movable block somewhere else
            shape = next(s for s in polys if w.surfaces[s].name == "pushed")
            shape.body.position = (0.25, -0.1)
            shape.body.angle = 1.0
            w.space.reindex_shapes_for_body(shape.body)
            w._caster.refresh()
        o = (float(rng.uniform(-0.45, 0.45)), float(rng.uniform(-0.45, 0.45)))
        angles = rng.uniform(-math.pi, math.pi, 16)
        dist, owner = w._caster.cast(o, angles, 2.0)
        for a, d, k in zip(angles, dist, owner):
            end = (o[0] + 2.0 * math.cos(a), o[1] + 2.0 * math.sin(a))
            hit = w.space.segment_query_first(o, end, 0.0, RAY_FILTER)
            if hit is None or hit.alpha == 0.0:      # a ray starting inside a shape
                continue
            assert d == pytest.approx(hit.alpha * 2.0, abs=1e-9)
            assert polys[k] is hit.shape


def test_the_trail_keeps_the_whole_path_in_bounded_memory(monkeypatch):
    from epuck_sim_node import world as world_module
    monkeypatch.setattr(world_module, "TRAIL_POINTS", 50)
    w = World(empty(size=3.0, pose=(0.0, 0.0, 0.0)), settings=QUIET)
    drive(w, 3.0, 6.0, 30.0)                                  # circles, some 7 m of them
    trail = np.array(w.trail)
    assert 25 <= len(trail) <= 50
    assert tuple(trail[0]) == (0.0, 0.0) and np.allclose(trail[-1], w.pose[:2], atol=world_module.TRAIL_STEP)
    steps = np.hypot(*np.diff(trail, axis=0).T)
    assert steps.min() >= world_module.TRAIL_STEP * 0.999     # a point per TRAIL_STEP at least
    still = World(empty(), settings=QUIET)
    drive(still, 0.0, 0.0, 5.0)
    assert len(still.trail) == 1                              # standing still adds nothing
