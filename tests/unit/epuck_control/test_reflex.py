"""The safety reflex: the caution of the avoidance layer's ranges (epuck_control/epuck_control/sweep.py) and
the arbiter's use of it (epuck_control/epuck_control/reflex.py), without ROS and through the nodes."""
import math
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from epuck_control.arbiter import Arbiter, ArbiterConfig
from epuck_control.reflex import Reflex, ReflexConfig
from epuck_control.avoid import INPUTS
from epuck_control.sweep import Caution, Sweep
from epuck_common import epuck
from epuck_sim_node.world import SimSettings

from paths import ROOT

S = 1_000_000_000                       # ns per s
ON = ReflexConfig(enabled=True)
# the evolved networks of the first `make evolve` (the shipped ones have changed since)
EVOLVED_2026_12_13 = ROOT / "tests" / "data" / "evolved_2026_12_13"


def brute_force_gap(px: float, py: float, band: float, step: float = 1e-5) -> float:
    """The oracle: drive the disc's centre along +x in small steps until the point is
    within `band` of it."""
    if abs(py) >= band or px < 0:
        return math.inf
    s = 0.0
    while math.hypot(px - s, py) > band:
        s += step
    return s


def ray_point(name: str, r: float) -> tuple[float, float]:
    sensor = next(s for s in epuck.IR_SENSORS if s.name == name)
    return sensor.x + r * math.cos(sensor.heading), sensor.y + r * math.sin(sensor.heading)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.one_of(st.floats(0.0, epuck.IR_MAX_RANGE), st.just(math.inf)), min_size=6, max_size=6))
def test_the_gap_of_each_ray_is_how_far_the_disc_drives_before_touching_its_point(rs):
    caution = Caution(INPUTS)
    band = epuck.BODY_RADIUS + Sweep().margin
    gaps = caution.gaps(np.array(rs))
    for name, r, gap in zip(INPUTS, rs, gaps):
        expected = brute_force_gap(*ray_point(name, r), band) if math.isfinite(r) else math.inf
        assert gap == pytest.approx(expected, abs=2e-5)


def test_caution_is_0_with_the_way_free_and_1_at_near():
    caution = Caution(INPUTS)
    free = np.full(6, np.inf)
    assert caution(free) == 0.0
    ahead = free.copy()
    ahead[INPUTS.index("ps0")] = ahead[INPUTS.index("ps7")] = 0.05       # a wall 5 cm ahead
    assert caution(ahead) == 0.0                                        # more than 3 cm of way
    # hand-computed: ps7 at (0.030, 0.010) looking 17.1 deg left; at 2.5 cm the point is
    # (0.05389, 0.01735), inside the 4.2 cm band; way = 0.05389 - sqrt(0.042^2 - 0.01735^2)
    # = 0.0156 m, so C = (0.03 - 0.0156) / 0.02 = 0.72
    ahead[INPUTS.index("ps7")] = 0.025
    way = 0.030 + 0.025 * math.cos(math.radians(17.1)) - math.sqrt(
        0.042 ** 2 - (0.010 + 0.025 * math.sin(math.radians(17.1))) ** 2)
    assert caution.gaps(ahead)[INPUTS.index("ps7")] == pytest.approx(way, abs=1e-4)
    assert caution(ahead) == pytest.approx((0.03 - way) / 0.02, abs=5e-3)
    ahead[INPUTS.index("ps0")] = -math.inf                               # too close to measure
    assert caution(ahead) == 1.0


def test_a_wall_alongside_is_not_in_the_way():
    side = np.full(6, np.inf)
    side[INPUTS.index("ps5")] = side[INPUTS.index("ps2")] = 0.02          # walls 1.4 cm off the body
    assert Caution(INPUTS)(side) == 0.0
    side[INPUTS.index("ps5")] = 0.01                                    # 4 mm: within the margin
    assert Caution(INPUTS)(side) == 1.0


def test_the_caution_out_of_view_is_that_of_the_points_the_camera_cannot_see():
    caution = Caution(INPUTS)
    half_fov = epuck.CAMERA_FOV / 2
    for d in (0.0, 0.005, 0.03, epuck.IR_MAX_RANGE):
        p = caution.points(np.full(6, d))
        # the oracle: each point's bearing from the centre against half the field of view
        bearing = [abs(math.degrees(math.atan2(y, x))) for x, y in p]
        assert list(caution.in_view(p)) == [b <= math.degrees(half_fov) for b in bearing]
        # ps0 and ps7 (17 deg) look where the camera looks, the others (45, 90 deg) beside it
        assert [n for n, seen in zip(INPUTS, caution.in_view(p)) if seen] == ["ps7", "ps0"]
    r = np.full(6, np.inf)
    r[INPUTS.index("ps0")] = r[INPUTS.index("ps7")] = 0.005           # a wall 5 mm ahead
    assert caution.both(r) == (1.0, 0.0)                  # all of it in view: nothing out of it
    r = np.full(6, np.inf)
    r[INPUTS.index("ps1")] = 0.006                        # a wall end 6 mm off ps1 (45 deg right)
    (x, y), = caution.points(r)
    assert abs(math.atan2(y, x)) > half_fov               # beside the camera's view ...
    c, out = caution.both(r)
    assert c == out > 0.9                                 # ... and in the way: all of C is out of view
    r[INPUTS.index("ps0")] = 0.05                         # a far point in view changes nothing
    assert caution.both(r) == (c, out)
    assert caution(r) == c


def test_bad_sweeps_and_nan_ranges_are_refused():
    with pytest.raises(ValueError, match="near"):
        Caution(INPUTS, Sweep(far=0.01, near=0.02))
    with pytest.raises(ValueError, match="NaN"):
        Caution(INPUTS)(np.array([math.nan] + [math.inf] * 5))


def test_off_the_reflex_changes_nothing():
    reflex = Reflex(ReflexConfig(enabled=False))
    assert reflex(0, (1.0, 0.3), 1.0) == (1.0, 0.3)


def test_full_caution_turns_on_the_spot_and_half_caution_halves_the_forward_part():
    reflex = Reflex(ON)
    left, right = reflex(0, (1.0, 0.8), 1.0)               # f = 0.9, d = 0.1
    assert left + right == pytest.approx(0.0)              # no forward part: nothing is swept
    assert left == pytest.approx(0.5)                      # the least turn, the way d pointed
    reflex.restart()
    left, right = reflex(0, (1.0, 0.8), 0.5)
    assert (left + right) / 2 == pytest.approx(0.45)       # f (1 - C)
    assert (left - right) / 2 == pytest.approx(0.25)       # max(d, 0.5 C)


def test_the_turn_direction_is_held_until_the_way_has_been_clear_for_hold_seconds():
    reflex = Reflex(ON)
    assert reflex(0, (1.0, 0.0), 1.0)[0] > 0               # latched: turning right (left wheel forward)
    flipped = (0.0, 1.0)                                   # the binary inputs now say left
    assert reflex(1 * S // 10, flipped, 1.0)[0] > 0        # still right
    assert reflex(2 * S // 10, flipped, 0.0) == flipped    # clear: the fused command as it is
    assert reflex(2 * S, flipped, 1.0)[0] > 0              # 1.8 s later: still held
    assert reflex(3 * S, flipped, 0.0) == flipped          # clear again at 3 s ...
    assert reflex(5 * S + 1, flipped, 0.0) == flipped      # ... for more than 2 s: released
    assert reflex(5 * S + 2, flipped, 1.0)[0] < 0          # a new latch: left, as d says


def test_while_held_a_turn_on_the_spot_turns_the_held_way_and_a_drive_is_left_alone():
    reflex = Reflex(ON)
    assert reflex(0, (1.0, -1.0), 1.0)[0] > 0               # latched: turning right
    assert reflex(1 * S // 10, (-1.0, 1.0), 0.0) == (1.0, -1.0)        # clear, held: on the spot, right
    assert reflex(2 * S // 10, (-0.9, 1.0), 0.0) == pytest.approx((1.0, -0.9))     # f = 0.05 < 0.2 * 0.95: f +- 0.95
    assert reflex(3 * S // 10, (0.2, 1.0), 0.0) == (0.2, 1.0)          # f = 0.6: driving on, as it is
    assert reflex(3 * S, (-1.0, 1.0), 0.0) == (-1.0, 1.0)               # released after 2 s clear
    off = Reflex(ReflexConfig(enabled=True, spot=0.0))
    off(0, (1.0, -1.0), 1.0)
    assert off(1 * S // 10, (-1.0, 1.0), 0.0) == (-1.0, 1.0)           # spot 0: never


# The two situations below were found, and are replayed, with exact wheel odometry: the
# caution's memory moves its ray points by the odometry, and the odometry's noise (a draw
# of its own per frame) sends these runs elsewhere after a few seconds.
EXACT_ODOMETRY = SimSettings(odometry_noise=0.0)


def test_a_robot_in_a_corner_gets_out_instead_of_rocking_between_avoidance_and_reflex():
    # the avoidance layer says "right" in the frames where the caution is 0, the reflex's
    # held direction "left" in the others: without the held turn on the spot the robot
    # rocks in the corner (30 s of 60 stuck); with it it turns out and reaches the target
    from epuck_control.arbiter import ArbiterConfig
    from epuck_control.fusion import Fusion
    from epuck_eval.controllers import AnnController
    from epuck_eval.episode import run_fast
    from epuck_eval.evaluate import time_stuck
    from epuck_eval.families import write_family
    with tempfile.TemporaryDirectory() as tmp:
        world = str(write_family(Path(tmp), "behind", 33, 2)[1])
        runs = {spot: run_fast(world, 1, AnnController(reflex=True, arbiter=ArbiterConfig(
            fusion=Fusion(seek_weight=0.6), reflex=ReflexConfig(enabled=True, spot=spot))), 60.0,
            settings=EXACT_ODOMETRY) for spot in (0.0, ReflexConfig().spot)}
    assert not runs[0.0].reached_target and time_stuck(runs[0.0].trajectory) > 20.0
    held = runs[ReflexConfig().spot]
    assert held.reached_target and time_stuck(held.trajectory) == 0.0 and held.collisions == 0


def test_the_reflex_never_speeds_up_a_robot_backing_up_and_stays_within_unit_wheels():
    reflex = Reflex(ON)
    left, right = reflex(0, (-0.9, -1.0), 1.0)
    assert (left + right) / 2 < 0
    rng = np.random.default_rng(0)
    for _ in range(500):
        l, r = rng.uniform(-1, 1, 2)
        m = max(abs(l), abs(r))
        out = reflex(0, (l / m, r / m), rng.uniform(0, 1))
        assert max(abs(out[0]), abs(out[1])) <= 1.0 + 1e-12


def test_the_arbiter_turns_on_the_spot_at_full_caution_unless_the_target_is_what_is_near():
    arb = Arbiter(ArbiterConfig(wander=False, reflex=ON))
    arb.seek(0, (0.0, 0.0, 0.0))
    v, omega = arb.avoid(0, (1.0, 0.7, 1.0), now=0)
    assert v == pytest.approx(0.0, abs=1e-12) and omega < 0
    arb = Arbiter(ArbiterConfig(wander=False, reflex=ON))
    arb.seek(0, (0.0, 0.0, 1.0))                           # the target fills the view ahead
    v, omega = arb.avoid(0, (1.0, 0.7, 1.0), now=0)
    assert v == pytest.approx(epuck.MAX_WHEEL_SPEED * epuck.WHEEL_RADIUS)   # straight on, to it
    off = Arbiter(ArbiterConfig(wander=False))
    off.seek(0, (0.0, 0.0, 0.0))
    assert off.avoid(0, (1.0, 0.7, 1.0), now=0)[0] > 0     # off: the report's rule


def test_the_target_holds_back_the_caution_of_what_the_camera_sees_and_not_of_what_it_cannot():
    def command(caution, out_of_view, inhibition):
        arb = Arbiter(ArbiterConfig(wander=False, reflex=ON))
        arb.seek(0, (0.0, 0.0, inhibition))
        return arb.avoid(0, (1.0, 0.7, caution, out_of_view), now=0)
    full_speed = epuck.MAX_WHEEL_SPEED * epuck.WHEEL_RADIUS
    assert command(1.0, 0.0, 1.0)[0] == pytest.approx(full_speed)        # in view, the target: on to it
    assert command(1.0, 1.0, 1.0)[0] == pytest.approx(0.0, abs=1e-12)    # a wall end beside it: stop, turn
    # the fused command is straight on (avoidance held back, f = 1): C' = 0.5 halves f
    assert command(1.0, 0.5, 1.0)[0] == pytest.approx(0.5 * full_speed)
    assert command(1.0, 0.5, 0.0) == command(1.0, 0.0, 0.0)             # no target: C as before


def test_the_reflex_keeps_a_robot_turning_to_the_target_off_the_corridor_end_beside_it(monkeypatch):
    """The networks `make evolve` made on 2026-12-13 (kept in tests/data) turn towards a
    target past a corridor's end as soon as they leave it; with the target filling the
    view, the caution of the wall end at 45 degrees right was held back too, and the robot
    scraped it (hit wall4 at 6.66 s)."""
    from epuck_control.avoid import AvoidanceLayer
    from epuck_eval import controllers
    from epuck_eval.episode import run_fast
    from epuck_eval.families import generate, to_yaml

    def episode():
        nets = {"avoid_network": str(EVOLVED_2026_12_13 / "avoidance.net.yml"),
                "seek_network": str(EVOLVED_2026_12_13 / "seek.net.yml")}
        with tempfile.TemporaryDirectory() as tmp:
            world = Path(tmp) / "corridor.yml"
            world.write_text(to_yaml(generate("corridor", 77, 6)))
            return run_fast(str(world), 0, controllers.make("ann", **nets), 30.0, settings=EXACT_ODOMETRY)
    safe = episode()
    assert safe.reached_target and safe.collisions == 0
    both = AvoidanceLayer.suggest_all
    monkeypatch.setattr(AvoidanceLayer, "suggest_all", lambda *a, **kw: both(*a, **kw)[:3])
    assert episode().collisions == 1                       # without the caution out of view


def test_the_reflex_keeps_the_robot_off_blocks_the_report_controller_drives_into():
    from epuck_eval import controllers
    from epuck_eval.episode import run_fast
    from epuck_eval.families import write_family
    with tempfile.TemporaryDirectory() as tmp:
        worlds = [write_family(Path(tmp), "open-10", 3, 1)[0], write_family(Path(tmp), "open-6", 4, 1)[0]]
        plain = [run_fast(str(w), 0, controllers.make("ann", reflex=False, seek_weight=0.1), 15.0) for w in worlds]
        safe = [run_fast(str(w), 0, controllers.make("ann", reflex=True), 15.0) for w in worlds]
    assert all(out.collisions > 0 for out in plain)        # these worlds trip the report's rule ...
    assert [out.collisions for out in safe] == [0, 0]       # ... and not the reflex


def test_the_memory_keeps_a_corner_that_the_rays_saw_before_the_robot_turned():
    memory = Caution(INPUTS, Sweep(memory=1.0))
    now_only = Caution(INPUTS)
    seen = np.full(6, np.inf)
    seen[INPUTS.index("ps5")] = 0.012                      # a block 1.2 cm off the left side (ps5, 90 deg)
    px, py = ray_point("ps5", 0.012)
    turn = math.atan2(py, px)                              # turning left by this puts it dead ahead
    assert memory(seen, 0, (0.0, 0.0, 0.0)) == now_only(seen) == 0.0   # beside the band: no caution
    blind = np.full(6, np.inf)                             # after the turn no ray hits it
    assert now_only(blind) == 0.0
    # dead ahead at 4.3 cm from the centre, 1 mm from the band: no way left
    assert memory(blind, S // 2, (0.0, 0.0, turn)) == 1.0
    assert memory(blind, S + S // 2, (0.0, 0.0, turn)) == 0.0   # 1.5 s after it was seen: forgotten


def test_the_memory_moves_points_with_the_odometry_and_starts_afresh_when_time_goes_back():
    memory = Caution(INPUTS, Sweep(memory=1.0))
    ahead = np.full(6, np.inf)
    ahead[INPUTS.index("ps7")] = ahead[INPUTS.index("ps0")] = 0.05    # a wall 5 cm ahead: way 4.3 cm
    assert memory(ahead, 0, (0.0, 0.0, 0.0)) == 0.0
    blind = np.full(6, np.inf)
    # 3 cm further on by odometry, the remembered wall is 1.3 cm away
    c = memory(blind, S // 10, (0.03, 0.0, 0.0))
    assert 0.8 < c < 0.9
    assert memory(blind, 0, (0.03, 0.0, 0.0)) == 0.0       # stamps went back: a new run, nothing kept
