"""The plain logic behind the nodes, without ROS: stamp join, arbiter, stepper, layers."""
import numpy as np
import pytest

from ann_core import serialize
from epuck_control.arbiter import Arbiter, ArbiterConfig
from epuck_control.fusion import Fusion

TWO = ArbiterConfig(wander=False)          # the report's two layers (the wander layer: test_wander.py)
from epuck_control.avoid import AvoidanceLayer
from epuck_control.networks import packaged
from epuck_common.stamp_join import StampJoin
from epuck_sim_node.simulation import Simulation
from epuck_sim_node.stepper import Action, Stepper, StepperConfig
from epuck_sim_node.world_config import load_world
from epuck_control.seek import SeekLayer

MS = 1_000_000
FRAME = 64 * MS


# ---- StampJoin --------------------------------------------------------------------------
def test_stamp_join_completes_a_frame_whatever_the_order_and_forgets_older_ones():
    j = StampJoin(parts=3)
    j.add(1, "a", 10)
    assert not j.complete(j.add(2, "b", 21))
    j.add(2, "a", 20)
    assert j.complete(j.add(2, "c", 22))
    assert j.take(2) == {"a": 20, "b": 21, "c": 22}
    assert len(j) == 0                      # frame 1 can never complete now


def test_stamp_join_keeps_at_most_pending_frames():
    j = StampJoin(parts=2, pending=3)
    for t in range(10):
        j.add(t, "a", t)
    assert len(j) == 3 and j.take(9) == {"a": 9}


# ---- Arbiter ----------------------------------------------------------------------------
def log_into(lines):
    return lambda level, text: lines.append((level, text))


def test_arbiter_answers_a_frame_once_both_layers_are_in():
    a = Arbiter(TWO)
    assert a.avoid(0, (0.0, 0.0), now=0) is None            # seek's answer is due
    cmd = a.seek(0, (1.0, 0.3))
    assert cmd == Fusion().twist((0.0, 0.0), (1.0, 0.3))
    assert a.seek(0, (1.0, 0.3)) is None and a.avoid(0, (0.0, 0.0), now=0) is None   # once only


def test_arbiter_goes_on_avoidance_alone_after_the_seek_timeout():
    a = Arbiter(ArbiterConfig(seek_timeout=0.5, wander=False))
    sent = [t for t in range(0, 20 * FRAME, FRAME) if a.avoid(t, (1.0, 0.7), now=t) is not None]
    assert sent[0] == 8 * FRAME                              # 512 ms > 0.5 s after the first frame
    assert sent == list(range(8 * FRAME, 20 * FRAME, FRAME))
    assert a.avoid(20 * FRAME, (1.0, 0.7), now=0) == Fusion().twist((1.0, 0.7), (0.0, 0.0))


def test_arbiter_resynchronises_when_stamps_go_back_and_says_so():
    lines = []
    a = Arbiter(TWO, log=log_into(lines))
    for t in (100 * FRAME, 101 * FRAME):
        a.seek(t, (0.0, 0.0))
        assert a.avoid(t, (0.0, 0.0), now=t) is not None
    # a reset: time starts again at 0; the first new frame is answered as usual
    a.seek(0, (0.0, 0.0))
    assert a.avoid(0, (0.0, 0.0), now=0) is not None
    assert any("stamps went back" in text for _, text in lines)


def test_a_stamp_far_in_the_future_does_not_silence_the_arbiter():
    a = Arbiter(TWO)
    a.seek(10**18, (0.0, 0.0))
    assert a.avoid(10**18, (0.0, 0.0), now=0) is not None
    a.seek(FRAME, (0.0, 0.0))
    assert a.avoid(FRAME, (0.0, 0.0), now=FRAME) is not None
    assert not a.watchdog(now=2 * FRAME)


def test_a_late_seek_suggestion_of_an_answered_frame_is_only_dropped():
    a = Arbiter(TWO)
    a.seek(FRAME, (0.0, 0.0))
    a.avoid(FRAME, (0.0, 0.0), now=FRAME)
    assert a.seek(0, (1.0, 1.0)) is None
    a.seek(2 * FRAME, (0.0, 0.0))
    assert a.avoid(2 * FRAME, (0.0, 0.0), now=2 * FRAME) is not None


def test_watchdog_stops_after_the_timeout_by_the_clock_and_resumes():
    lines = []
    a = Arbiter(ArbiterConfig(avoid_timeout=0.5, wander=False), log=log_into(lines))
    assert not a.watchdog(now=500 * MS)                       # a new layer gets its time
    assert a.watchdog(now=501 * MS) and a.stopped
    a.avoid(0, (0.0, 0.0), now=600 * MS)                      # back (whatever its stamp says)
    assert not a.stopped and not a.watchdog(now=1100 * MS) and a.watchdog(now=1101 * MS)
    assert [level for level, _ in lines] == ["warn", "info", "warn"]


# ---- Stepper and Simulation -------------------------------------------------------------
def test_lockstep_waits_resends_and_gives_up():
    s = Stepper(StepperConfig(lockstep=True, lockstep_timeout=1.0, resend_period=0.2))
    s.frame_sent(wall=10.0)
    assert s.next_action(10.1) is Action.WAIT
    assert s.next_action(10.25) is Action.RESEND
    s.resent(10.25)
    assert s.next_action(10.3) is Action.WAIT
    assert s.next_action(11.0) is Action.STEP_LATE
    assert s.command(frame_ns=0, stamp_ns=None) and s.next_action(11.0) is Action.STEP


def test_a_stamped_command_answers_only_its_own_frame():
    s = Stepper(StepperConfig(lockstep=True))
    s.frame_sent(wall=0.0)
    assert not s.command(frame_ns=FRAME, stamp_ns=0)         # the previous frame's answer
    assert s.awaiting and s.command(frame_ns=FRAME, stamp_ns=FRAME)


def test_free_running_always_steps():
    s = Stepper(StepperConfig(lockstep=False))
    s.frame_sent(wall=0.0)
    assert s.next_action(0.0) is Action.STEP


def test_wheels_stop_on_the_first_step_beginning_past_the_command_timeout():
    sim = Simulation(load_world(None), seed=0)
    sim.command(0.1, 0.0)
    # Steps begin at 0, 64, ..., 448 ms with the command, at 512 ms without.
    for _ in range(8):
        sim.step()
    assert list(sim.world.wheels) == pytest.approx([5.0, 5.0]) and sim.world.time_ns == 512 * MS
    sim.step()
    assert list(sim.world.wheels) == [0.0, 0.0]


def test_non_finite_commands_are_refused_and_change_nothing():
    sim = Simulation(load_world(None), seed=0)
    sim.command(0.05, 0.0)
    with pytest.raises(ValueError, match="non-finite"):
        sim.command(float("nan"), 1.0)
    assert list(sim.world.wheels) == pytest.approx([2.5, 2.5])


def test_sensor_ranges_come_in_the_precision_a_range_message_carries():
    frame = Simulation(load_world(None), seed=0).frame()
    assert frame.ir.range.dtype == np.float32 and frame.image.dtype == np.uint8


# ---- layers -----------------------------------------------------------------------------
def test_avoidance_layer_is_the_network_on_thresholded_ranges():
    layer = AvoidanceLayer.from_file()
    net = serialize.load(packaged("avoidance"))
    ranges = np.array([0.03, np.inf, np.inf, np.inf, 0.065, 0.01])     # near, none, none, none, far, near
    assert layer.suggest(ranges) == pytest.approx(tuple(net.run(np.array([1, 0, 0, 0, 0, 1.0]))))
    # all eight in ps0..ps7 order: ps5 ps6 ps7 ps0 ps1 ps2 are indices 5 6 7 0 1 2
    eight = np.full(8, np.inf)
    eight[5] = 0.03
    # ... with the caution of the same ranges: a wall alongside (ps5, 90 degrees) is not in the way
    assert layer.suggest_all(eight) == pytest.approx((*net.run(np.array([1, 0, 0, 0, 0, 0.0])), 0.0, 0.0))


def test_seek_layer_sees_its_colour_in_the_right_sector():
    layer = SeekLayer.from_file(target_color="red")
    img = np.zeros((39, 52, 3), dtype=np.uint8)
    img[10:20, 45:52] = (200, 0, 0)                          # a red block on the right
    net = serialize.load(packaged("seek"))
    assert layer.suggest(img) == pytest.approx(tuple(net.run(np.array([0, 0, 0, 0, 1.0]))))
    with pytest.raises(ValueError):
        SeekLayer.from_file(target_color="white")


def test_the_watchdog_says_when_it_stopped_wheels_that_a_command_set_going():
    sim = Simulation(load_world(None), seed=0)
    assert not any(sim.step() for _ in range(10))            # never commanded: nothing to report
    sim.command(0.1, 0.0)
    reports = [sim.step() for _ in range(10)]
    assert reports == [False] * 8 + [True, False]            # once, when the wheels are stopped


def test_the_camera_converts_its_palette_exactly_as_it_would_convert_every_pixel():
    import math

    from epuck_sim_node.camera import to_uint8
    from epuck_sim_node.world import World
    w = World(load_world(None), seed=0)
    w.set_wheel_speeds(5.0, 3.0)
    for _ in range(60):
        fast = w.camera_image()
        bx, by, th = w.pose
        dist, owner = w._caster.cast((bx + w.camera.x * math.cos(th), by + w.camera.x * math.sin(th)),
                                     th + w._angles, w._camera_reach)
        hit = owner >= 0
        color = np.where(hit[:, None], w._colors[owner], 0.0)
        color *= (1.0 - 0.3 * np.minimum(np.where(hit, dist, 0.0) / 1.5, 1.0))[:, None]
        per_pixel = to_uint8(w.camera.render(np.maximum(dist * w._cos_angles, 0.0055),
                                             np.where(hit, w._heights[owner], 0.0), color, w._floor, w._background))
        assert np.array_equal(fast, per_pixel)
        w.step()


def test_metrics_are_rounded_to_what_they_can_tell():
    from epuck_eval.episode import Outcome
    o = Outcome(world="w", seed=1, reached_target=True, time_to_target_s=12.345678, sim_time_s=12.3456789,
                wall_time_s=0.123456, path_length_m=1.23456789)
    m = o.metrics()
    assert (m["time_to_target_s"], m["sim_time_s"], m["wall_time_s"], m["path_length_m"]) == (12.346, 12.346, 0.123, 1.2346)
    assert Outcome(world="w", seed=1).metrics()["time_to_target_s"] is None


def test_the_reach_outline_is_the_block_grown_by_the_radius():
    from epuck_sim_node.geometry import grown
    side, r = 0.08, 0.067
    square = np.array([[0, 0], [side, 0], [side, side], [0, side]], dtype=float)
    def area(outline):                                                          # shoelace
        x, y = outline[:, 0], outline[:, 1]
        return 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))
    expected = side**2 + 4 * side * r + np.pi * r**2
    assert area(grown(square, r, per_corner=200)) == pytest.approx(expected, rel=1e-3)
    assert area(grown(square[::-1], r, per_corner=200)) == pytest.approx(expected, rel=1e-3)   # either winding


def test_a_report_places_each_collision_and_draws_the_run(tmp_path):
    from epuck_eval.controllers import BraitenbergController
    from epuck_eval.episode import run_fast
    from epuck_eval.evaluate import episode_seed, write_worlds
    from epuck_bringup.launcher import write_report
    import json
    world = write_worlds(tmp_path, 0, 4)[3]
    out = run_fast(world, episode_seed(0, 3), BraitenbergController())
    assert out.collisions > 0                               # this layout has some
    metrics, picture = write_report(tmp_path / "r", {"": out}, str(world), episode_seed(0, 3))
    doc = json.loads((tmp_path / "r" / "trajectory.json").read_text())
    assert len(doc["collisions"]) == json.loads(metrics.read_text())["collisions"] == out.collisions
    assert all(any(abs(t - row[0]) < 1e-9 for row in doc["rows"]) for t, _, _ in doc["collisions"])
    assert picture.read_bytes()[:4] == b"\x89PNG"
