"""Recording a run into a rosbag2 (MCAP) bag, reading it back, and replaying it."""
from __future__ import annotations

import math

import pytest

from epuck_common import epuck, frames, tf_tree


def test_static_transforms_follow_the_epuck_geometry():
    static = {t.child: t for t in tf_tree.static_transforms()}
    assert set(static) == {*epuck.IR_NAMES, frames.CAMERA}
    ps2 = static["ps2"]                                      # right side, looking right
    assert (ps2.parent, ps2.x, ps2.y, ps2.z) == (frames.BASE_LINK, 0.0, -0.031, epuck.IR_HEIGHT)
    assert ps2.quaternion == pytest.approx((0.0, 0.0, -math.sqrt(0.5), math.sqrt(0.5)))
    assert (static["camera"].x, static["camera"].z) == (0.03, 0.028)


def test_world_to_odom_makes_world_to_base_link_the_ground_truth():
    # Hand-computed: odometry says (1, 0) facing +y; the truth is (2, 1) facing -x.
    # world->odom is then a rotation by +90 deg and a shift: odom's origin at (2, 0).
    world_odom, odom_base = tf_tree.dynamic_transforms((1.0, 0.0, math.pi / 2), (2.0, 1.0, math.pi))
    assert (world_odom.parent, world_odom.child, odom_base.parent, odom_base.child) == \
        (frames.WORLD, frames.ODOM, frames.ODOM, frames.BASE_LINK)
    assert (world_odom.x, world_odom.y, world_odom.yaw) == pytest.approx((2.0, 0.0, math.pi / 2))
    chained = tf_tree.compose((world_odom.x, world_odom.y, world_odom.yaw), (odom_base.x, odom_base.y, odom_base.yaw))
    assert chained[:2] == pytest.approx((2.0, 1.0))
    assert math.cos(chained[2]) == pytest.approx(-1.0)
