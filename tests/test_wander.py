"""Layer 3, wander: its inputs, its trained network, the three-layer fusion, the node."""
from __future__ import annotations

import textwrap

import numpy as np
import pytest
from sensor_msgs.msg import Image, JointState

from arbiter_node.arbiter import Arbiter, ArbiterConfig
from arbiter_node.fusion import Fusion
from epuck_common import qos, topics
from wander_node.layer import WanderLayer, WanderTiming

S = 1_000_000_000
BLANK = np.zeros((39, 52, 3), dtype=np.uint8)
GREEN = BLANK.copy()
GREEN[15:25, 30:36] = (25, 204, 25)                  # the target, small, right of centre


def test_it_looks_around_at_the_start_and_again_after_exploring_and_stops_when_the_target_is_in_view():
    w = WanderLayer.from_file(timing=WanderTiming(look=1.5, explore=5.0))
    looks = [w.inputs(int(t * S), BLANK)[1] for t in (0.0, 1.4, 1.6, 6.4, 6.6, 7.9, 8.1)]
    assert looks == [1, 1, 0, 0, 1, 1, 0]
    assert list(w.inputs(9 * S, GREEN)) == [1.0, 0.0]            # in view: nothing to look for
    assert list(w.inputs(10 * S, BLANK)) == [0.0, 1.0]           # lost again: look at once
    assert list(w.inputs(0, BLANK)) == [0.0, 1.0]                # time went back: a new run


def test_the_trained_network_turns_on_the_spot_while_looking_and_is_quiet_otherwise():
    w = WanderLayer.from_file()
    left, right = w.suggest(0, BLANK)                           # t = 0: look
    assert left == pytest.approx(-1.0, abs=0.05) and right == pytest.approx(1.0, abs=0.05)
    quiet = Fusion().quiet
    assert all(abs(v) < quiet for v in w.suggest(2 * S, BLANK))   # exploring
    assert all(abs(v) < quiet for v in w.suggest(3 * S, GREEN))   # the target in view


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


def test_the_node_answers_an_image_with_its_stamp(add_node, spin_until):
    from rclpy.task import Future

    from wander_node.wander_node import WanderNode
    add_node(WanderNode)
    probe = add_node("probe")
    got = Future()
    probe.create_subscription(JointState, topics.WANDER_SUGGESTION, lambda m: got.done() or got.set_result(m),
                              qos.RELIABLE)
    pub = probe.create_publisher(Image, topics.CAMERA_IMAGE, qos.RELIABLE)
    img = Image(height=39, width=52, encoding="rgb8", step=156, data=BLANK.tobytes())
    img.header.stamp.sec = 3
    msg = spin_until(got, timeout=10, on_tick=lambda: pub.publish(img))
    assert msg.header.stamp.sec == 3 and list(msg.name) == ["left_wheel_joint", "right_wheel_joint"]


def test_a_robot_facing_away_turns_round_first_and_drives_the_short_way(tmp_path):
    from epuck_bringup.controllers import AnnController, NoWanderController
    from epuck_bringup.episode import run_fast
    from epuck_bringup.evaluate import spl
    from epuck_bringup.shortest_path import shortest_path_length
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
