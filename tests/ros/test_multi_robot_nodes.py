"""Several e-pucks in one world: world files, mutual sensing, collisions, namespaced topics,
lockstep over every robot, and the launcher with --robots."""
from __future__ import annotations

import pytest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.parameter import Parameter
from sensor_msgs.msg import Range

from epuck_common import epuck, qos
from helpers import FACING


def test_the_simulator_publishes_each_robot_under_its_namespace(add_node, wait_until, tmp_path):
    from epuck_sim_node.sim_node import EpuckSimNode
    world = tmp_path / "two.yml"
    world.write_text(FACING)
    sim = add_node(EpuckSimNode, parameter_overrides=[Parameter("world", value=str(world)),
                                                      Parameter("lockstep", value=True)])
    probe = add_node("probe")
    got: dict[str, object] = {}
    for name in ("left", "right"):
        probe.create_subscription(Range, f"/{name}/ps0", lambda m, n=name: got.setdefault(f"{n}/ps0", m),
                                  qos.SENSOR_SUBSCRIBE)
        probe.create_subscription(Odometry, f"/{name}/odom", lambda m, n=name: got.setdefault(f"{n}/odom", m),
                                  qos.RELIABLE)
        probe.create_subscription(Odometry, f"/{name}/sim/ground_truth",
                                  lambda m, n=name: got.setdefault(f"{n}/truth", m), qos.RELIABLE)
    wait_until(lambda: len(got) == 6, timeout=10)
    assert got["left/ps0"].header.frame_id == "left/ps0" and got["right/ps0"].header.frame_id == "right/ps0"
    assert got["left/ps0"].range < epuck.IR_MAX_RANGE                # it sees the other robot
    assert (got["left/odom"].header.frame_id, got["left/odom"].child_frame_id) == ("left/odom", "left/base_link")
    assert got["right/truth"].header.frame_id == "world"
    assert got["right/truth"].pose.pose.position.x == pytest.approx(0.05)
    names = {n for n, _ in probe.get_topic_names_and_types()}
    assert {"/left/cmd_vel", "/right/camera/image_raw", "/right/sim/collisions", "/clock", "/sim/topdown"} <= names
    assert "/ps0" not in names and "/cmd_vel" not in names
    # lockstep: a command from one robot does not step the world, the second one does
    pubs = {n: probe.create_publisher(Twist, f"/{n}/cmd_vel", qos.RELIABLE) for n in ("left", "right")}
    wait_until(lambda: all(p.get_subscription_count() for p in pubs.values()))
    t0 = sim.world.time_ns
    pubs["left"].publish(Twist())
    wait_until(lambda: sim.sim.stepper.each[0].awaiting is False, timeout=5)
    assert sim.world.time_ns == t0
    pubs["right"].publish(Twist())
    wait_until(lambda: sim.world.time_ns > t0, timeout=5)


def test_four_robots_in_one_world_each_get_their_topics(add_node, wait_until, tmp_path):
    from epuck_sim_node.sim_node import EpuckSimNode
    world = tmp_path / "four.yml"
    world.write_text("arena: {width: 1.5, height: 1.5}\nrandom: {blocks: 4, robots: 4, seed: 2}\n")
    add_node(EpuckSimNode, parameter_overrides=[Parameter("world", value=str(world))])
    probe = add_node("probe")
    expected = {f"/epuck{i}/{t}" for i in range(1, 5) for t in ("ps7", "camera/image_raw", "cmd_vel", "odom")}
    wait_until(lambda: expected <= {n for n, _ in probe.get_topic_names_and_types()}, timeout=10)


def test_the_live_view_shows_every_robot(add_node, wait_until, tmp_path):
    from epuck_viz.foxglove_client import decode_protobuf
    from epuck_viz.live_view import start
    from epuck_sim_node.sim_node import EpuckSimNode
    world = tmp_path / "two.yml"
    world.write_text(FACING)
    sim = add_node(EpuckSimNode, parameter_overrides=[Parameter("world", value=str(world))])
    view = start(str(world), 0, 0, "127.0.0.1", context=sim.context)
    add_node(lambda context: view)
    wait_until(lambda: all(len(r.trail) >= 2 or r.pose != (0, 0, 0) for r in view.scene.robots) and
               view.scene.robots[1].ranges[0] < epuck.IR_MAX_RANGE, timeout=10)
    update = view.scene.scene_update()
    schema = type(update).get_schema()
    ids = {e.id for e in decode_protobuf(schema.name, schema.data, update.encode()).entities}
    assert {"arena", "reach", "left/robot", "left/ir", "right/robot", "right/trail"} <= ids
    tf = view.scene.transforms()
    schema = type(tf).get_schema()
    pairs = {(t.parent_frame_id, t.child_frame_id) for t in decode_protobuf(schema.name, schema.data, tf.encode()).transforms}
    assert {("world", "left/odom"), ("right/odom", "right/base_link"), ("left/base_link", "left/ps3")} <= pairs
