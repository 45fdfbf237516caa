"""Layer 3, wander: its inputs, its trained network, the three-layer fusion, the node."""
from __future__ import annotations

import textwrap

import numpy as np
import pytest

from epuck_control.arbiter import Arbiter, ArbiterConfig
from epuck_control.fusion import Fusion
from epuck_common import epuck
from epuck_control.wander import FULL_TURN, WanderLayer, WanderTiming
from helpers import FREE, front_ranges

S = 1_000_000_000
BLANK = np.zeros((39, 52, 3), dtype=np.uint8)
GREEN = BLANK.copy()
GREEN[15:25, 30:36] = (25, 204, 25)                  # the target, small, right of centre


def test_it_looks_around_at_the_start_and_again_after_exploring_and_stops_when_the_target_is_in_view():
    w = WanderLayer.from_file(timing=WanderTiming(look=1.5, explore=5.0))
    looks = [w.inputs(int(t * S), BLANK, FREE)[1] for t in (0.0, 1.4, 1.6, 6.4, 6.6, 7.9, 8.1)]
    assert looks == [1, 1, 0, 0, 1, 1, 0]
    assert list(w.inputs(9 * S, GREEN, FREE)) == [1, 0, 0, 0]      # in view: nothing to look for
    assert list(w.inputs(10 * S, BLANK, FREE)) == [0, 1, 0, 0]     # lost again: look at once
    assert list(w.inputs(0, BLANK, FREE)) == [0, 1, 0, 0]          # time went back: a new run


def test_another_target_colour_counts_from_the_next_frame_on():
    w = WanderLayer.from_file()
    assert w.inputs(0, GREEN, FREE)[0] == 1
    w.set_target("red")
    assert w.inputs(S, GREEN, FREE)[0] == 0                        # green is no target any more
    red = BLANK.copy()
    red[15:25, 30:36] = (204, 25, 25)
    assert w.inputs(2 * S, red, FREE)[0] == 1


def test_the_default_look_is_one_whole_turn_at_full_speed():
    # the fused look (-1, 1) + bias, scaled so the larger is 1: wheels -0.98, 1 of the max speed
    left, right = Fusion().wheel_speeds((0.0, 0.0), (0.0, 0.0), (-1.0, 1.0))
    omega = (right - left) * epuck.WHEEL_RADIUS / epuck.AXLE_LENGTH      # rad/s, on the spot
    assert WanderTiming().look == pytest.approx(FULL_TURN, abs=0.01)
    assert omega * FULL_TURN == pytest.approx(2 * np.pi, rel=0.02)


def test_a_wall_stays_on_its_side_for_the_follow_time_and_the_newest_wall_wins():
    w = WanderLayer.from_file(timing=WanderTiming(look=1.0, explore=100.0, follow=3.0))
    side = lambda t, r: list(w.inputs(int(t * S), BLANK, r)[2:])       # noqa: E731
    assert side(0.0, FREE) == [0, 0]                                    # nothing seen yet
    assert side(1.0, front_ranges(ps5=0.03)) == [1, 0]                        # a wall on the left
    assert side(3.9, FREE) == [1, 0]                                    # still followed ...
    assert side(4.1, FREE) == [0, 0]                                    # ... 3 s after it was last seen
    assert side(5.0, front_ranges(ps1=0.02, ps2=0.02)) == [0, 1]              # now on the right
    assert side(5.5, front_ranges(ps7=0.03, ps0=0.03)) == [1, 0]              # dead ahead: a tie counts as left
    assert side(6.0, front_ranges(ps6=0.065)) == [1, 0]                       # 6.5 cm: out of the report's range ...
    assert side(9.0, front_ranges(ps6=0.065)) == [0, 0]                       # ... (raw 100 is at 6.1 cm)
    assert side(9.5, front_ranges(ps2=-np.inf)) == [0, 1]                     # too close to measure: near
    assert list(w.inputs(int(10 * S), GREEN, FREE)) == [1, 0, 0, 1]     # the wall is kept with the target in view


def test_the_trained_network_looks_follows_and_is_quiet_as_its_case_says():
    w = WanderLayer.from_file()
    left, right = w.suggest(0, BLANK, FREE)                             # t = 0: look
    assert left == pytest.approx(-1.0, abs=0.05) and right == pytest.approx(1.0, abs=0.05)
    quiet = Fusion().quiet
    assert all(abs(v) < quiet for v in w.suggest(2 * S, BLANK, FREE))   # exploring in the open
    follow_left = w.suggest(3 * S, BLANK, front_ranges(ps6=0.03))              # a wall on the left
    assert follow_left == pytest.approx((0.15, 0.3), abs=0.01)          # curve back towards it
    w.restart()
    w.suggest(0, BLANK, FREE)                                           # a new run: looks first
    follow_right = w.suggest(2 * S, BLANK, front_ranges(ps1=0.03))
    assert follow_right == pytest.approx((0.3, 0.15), abs=0.01)
    assert all(abs(v) < quiet for v in w.suggest(3 * S, GREEN, front_ranges(ps1=0.03)))  # the target in view


def test_following_curves_the_robot_back_to_the_wall_but_gives_way_to_avoidance():
    f = Fusion()
    left, right = f.unit_wheels((0.0, 0.0), (0.0, 0.0), (0.15, 0.3))
    assert right == 1.0 and left == pytest.approx(0.16 / 0.31)          # a left curve, about 8 cm radius
    assert f.unit_wheels((1.0, 0.7), (0.0, 0.0), (0.15, 0.3)) == f.unit_wheels((1.0, 0.7), (0.0, 0.0))


def test_wander_turns_the_robot_on_the_spot_but_gives_way_to_avoidance():
    f = Fusion()
    spin = f.unit_wheels((0.0, 0.0), (0.0, 0.0), (-1.0, 1.0))
    assert spin[0] == pytest.approx(-0.98, abs=0.01) and spin[1] == 1.0          # on the spot, to the left
    near = f.unit_wheels((1.0, 0.7), (0.0, 0.0), (-1.0, 1.0))
    assert near == f.unit_wheels((1.0, 0.7), (0.0, 0.0))                         # avoidance acts: W ignored


def test_the_arbiter_waits_for_the_wander_suggestion_unless_the_layer_is_off():
    a = Arbiter(ArbiterConfig())
    assert a.seek(0, (0.0, 0.0, 0.0)) is None and a.avoid(0, (0.0, 0.0), now=0) is None
    assert a.wander(0, (-1.0, 1.0)) is not None                                  # the third part completes it
    two = Arbiter(ArbiterConfig(wander=False))
    two.seek(0, (0.0, 0.0))
    assert two.avoid(0, (0.0, 0.0), now=0) is not None
    assert two.wander(64, (-1.0, 1.0)) is None                                   # ignored


def test_without_a_wander_layer_the_arbiter_drives_on_after_its_timeout():
    a = Arbiter(ArbiterConfig(wander_timeout=0.5))
    for k in range(10):
        t = k * 64_000_000
        a.seek(t, (0.0, 0.0))
        out = a.avoid(t, (0.0, 0.0), now=t)
        assert (out is None) == (t <= 0.5 * S)


def test_a_robot_facing_away_turns_round_first_and_drives_the_short_way(tmp_path):
    from epuck_eval.controllers import AnnController, NoWanderController
    from epuck_eval.episode import run_fast
    from epuck_eval.evaluate import spl
    from epuck_eval.shortest_path import shortest_path_length
    from epuck_sim_node.world import World
    from epuck_sim_node.world_config import load_world
    world = tmp_path / "behind.yml"
    world.write_text(textwrap.dedent("""\
        arena: {width: 1.0, height: 1.0}
        blocks: [{name: t, pose: [-0.3, 0.1], color: green}, {name: r, pose: [0.3, -0.3], color: red}]
        robot: {pose: [0.2, 0.1, 0.0]}
        target: t
    """))
    L = shortest_path_length(World(load_world(world), 0))
    three = run_fast(world, 0, AnnController(), budget_s=60)
    two = run_fast(world, 0, NoWanderController(), budget_s=60)
    assert three.reached_target and spl(True, L, three.path_length_m) > 0.85
    assert not two.reached_target or two.path_length_m > three.path_length_m * 1.5


def test_an_inhibition_that_lasts_is_dropped_so_a_look_alike_block_cannot_wedge_the_robot():
    a = Arbiter(ArbiterConfig(wander=False, inhibit_limit=1.0))
    out = []
    for k in range(30):
        t = k * 64_000_000
        a.seek(t, (0.0, 0.0, 1.0))                       # the target colour fills the view ...
        out.append(a.avoid(t, (1.0, 0.7), now=t))        # ... and something is right ahead
    straight = Fusion().twist((0.0, 0.0), (0.0, 0.0))
    turning = Fusion().twist((1.0, 0.7), (0.0, 0.0))
    assert out[0] == straight and out[15] == straight   # held back for 1 s of stamps
    assert out[16] == turning and out[-1] == turning    # then avoidance acts
