"""The Foxglove live view, checked with a client that speaks Foxglove's WebSocket protocol."""
from __future__ import annotations

import json

import pytest

from epuck_viz.foxglove_layout import layout_json, topics_named
from epuck_viz.scene import Scene, ir_color
from epuck_common import epuck
from epuck_sim_node.world import World
from epuck_sim_node.world_config import load_world
from epuck_viz.foxglove_client import decode_protobuf
from paths import ROOT


def as_protobuf(message):
    """A foxglove.messages object decoded as a client would, from its schema."""
    schema = type(message).get_schema()
    return decode_protobuf(schema.name, schema.data, message.encode())


def test_the_scene_has_the_arena_the_robot_its_rays_and_the_reach_region():
    world = World(load_world(None), seed=0)
    scene = Scene(world)
    inf = float("inf")
    for i, x in enumerate((0.1, 0.101, 0.2)):             # 1 mm, then 99 mm: two trail points
        scene.update(64_000_000 * (i + 1), truth=(x, 0.2, 0.5), odom=(x, 0.2, 0.5),
                     ranges=[0.01, inf, 0.06, inf, inf, inf, inf, 0.0])
    update = as_protobuf(scene.scene_update())
    entities = {e.id: e for e in update.entities}
    assert set(entities) == {"arena", "reach", "trail", "robot", "ir"}
    assert len(entities["arena"].cubes) == len(world.surfaces)
    assert [(p.x, p.y) for p in entities["trail"].lines[0].points] == [(0.1, 0.2), (0.2, 0.2)]
    rays = entities["ir"].lines
    lengths = [((r.points[1].x - r.points[0].x) ** 2 + (r.points[1].y - r.points[0].y) ** 2) ** 0.5 for r in rays]
    assert lengths == pytest.approx([0.01, epuck.IR_MAX_RANGE, 0.06, *[epuck.IR_MAX_RANGE] * 4, 0.0])
    assert (rays[7].color.r, rays[7].color.g) == (1.0, 0.0)          # touching: red
    assert ir_color(0.0)[:3] == (1.0, 0.0, 0.0) and ir_color(inf)[3] < 0.5
    tf = {(t.parent_frame_id, t.child_frame_id): t for t in as_protobuf(scene.transforms()).transforms}
    assert tf[("odom", "base_link")].translation.x == pytest.approx(0.2)
    assert tf[("world", "odom")].translation.x == pytest.approx(0.0, abs=1e-12)     # no drift


def test_the_layout_file_is_the_one_the_code_makes():
    assert (ROOT / "docs" / "foxglove_layout.json").read_text() == layout_json()
    named = topics_named(json.loads(layout_json()))
    assert {"/scene", "/tf", "/camera/image_raw", "/ps0", "/ps7", "/cmd_vel"} <= named
