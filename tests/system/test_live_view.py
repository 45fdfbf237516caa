"""The Foxglove live view, checked with a client that speaks Foxglove's WebSocket protocol."""
from __future__ import annotations

import json
import re
import socket
import subprocess
import sys

import pytest

from epuck_tools import bag
from epuck_viz.foxglove_layout import topics_named
from epuck_common import epuck
from epuck_sim_node.world import TARGET, WALL
from epuck_viz.foxglove_client import FoxgloveClient
from launch_helpers import Launched
from paths import ROOT


def _listening_addresses(port: int) -> set[str]:
    """Local addresses of the TCP sockets listening on `port` (from /proc/net/tcp)."""
    out = set()
    for line in open("/proc/net/tcp").read().splitlines()[1:]:
        local, state = line.split()[1], line.split()[3]
        addr, p = local.split(":")
        if int(p, 16) == port and state == "0A":                     # LISTEN
            out.add(socket.inet_ntoa(bytes.fromhex(addr)[::-1]))
    return out


@pytest.fixture
def live(add_node, wait_until):
    from epuck_viz.live_view import start
    from epuck_sim_node.sim_node import EpuckSimNode
    sim = add_node(EpuckSimNode)
    view = start(None, 0, 0, "127.0.0.1", context=sim.context)
    add_node(lambda context: view)
    return sim, view


def test_the_client_gets_the_scene_the_transforms_the_camera_and_ros_topics(live, executor, wait_until):
    sim, view = live
    # Connect once the view has its channels: a channel added while a client is being
    # connected can reach it in the advertise snapshot yet be unknown to its session
    # (foxglove-sdk 0.30: "attempted to subscribe to unknown channel").
    wait_until(lambda: {"/camera/image_raw", "/ps0", "/sim/ground_truth"} <= set(view.channels), timeout=20)
    client = FoxgloveClient(f"ws://127.0.0.1:{view.port}")
    import threading
    stop = threading.Event()
    spinner = threading.Thread(target=lambda: [executor.spin_once(timeout_sec=0.05) for _ in iter(stop.is_set, True)])
    spinner.start()
    try:
        client.wait(lambda: client.server_info is not None)
        client.subscribe("/scene", "/tf", "/camera/image_raw", "/ps0", "/sim/ground_truth")
        client.wait(lambda: all(len(client.messages.get(t, [])) >= 2 for t in
                                ("/scene", "/tf", "/camera/image_raw", "/ps0", "/sim/ground_truth")))
    finally:
        stop.set()
        spinner.join()
        client.close()
    assert _listening_addresses(view.port) == {"127.0.0.1"}
    # the scene: walls and blocks in their colours, the robot, eight rays, the reach region
    scene = client.decode_protobuf("/scene", client.messages["/scene"][-1])
    entities = {e.id: e for e in scene.entities}
    assert set(entities) == {"arena", "reach", "trail", "robot", "ir"}
    world = sim.world
    surfaces = list(world.surfaces.values())
    assert len(entities["arena"].cubes) == len(surfaces)
    walls = sum(s.kind == WALL for s in surfaces)
    assert walls >= 4
    target = next(s for s in surfaces if s.kind == TARGET)
    colours = [(round(c.color.r, 3), round(c.color.g, 3), round(c.color.b, 3)) for c in entities["arena"].cubes]
    assert tuple(round(float(v), 3) for v in target.color) in colours
    assert entities["robot"].frame_id == "base_link" and entities["robot"].cylinders[0].size.x == pytest.approx(
        2 * epuck.BODY_RADIUS)
    assert len(entities["ir"].lines) == 8
    assert len(entities["reach"].lines[0].points) > 4
    # the transform tree
    tf = client.decode_protobuf("/tf", client.messages["/tf"][-1])
    pairs = {(t.parent_frame_id, t.child_frame_id) for t in tf.transforms}
    assert {("world", "odom"), ("odom", "base_link"), ("base_link", "camera")} <= pairs
    assert {("base_link", n) for n in epuck.IR_NAMES} <= pairs
    # ROS topics passed through as cdr with their ros2msg schema
    assert client.channels["/ps0"]["encoding"] == "cdr" and client.channels["/ps0"]["schemaEncoding"] == "ros2msg"
    assert "float32 range" in client.channels["/ps0"]["schema"]
    store = bag.typestore()
    image = store.deserialize_cdr(client.messages["/camera/image_raw"][-1], "sensor_msgs/msg/Image")
    assert (image.width, image.height, image.encoding) == (epuck.CAMERA_WIDTH, epuck.CAMERA_HEIGHT, "rgb8")
    rng = store.deserialize_cdr(client.messages["/ps0"][-1], "sensor_msgs/msg/Range")
    assert rng.header.frame_id == "ps0"


def test_the_launcher_serves_foxglove_on_loopback_and_stops_it(tmp_path):
    run = Launched("--rtf", "1.0", "--foxglove", "0")
    try:
        port = int(run.wait_for(r"Foxglove live view: ws://127\.0\.0\.1:(\d+)").group(1))
        run.wait_for("every node is up")
        assert _listening_addresses(port) == {"127.0.0.1"}
        client = FoxgloveClient(f"ws://127.0.0.1:{port}")
        layout_topics = topics_named(json.loads((ROOT / "docs" / "foxglove_layout.json").read_text()))
        try:
            client.subscribe("/scene", "/cmd_vel")
            client.wait(lambda: len(client.messages.get("/cmd_vel", [])) >= 3 and client.messages.get("/scene"))
            client.wait(lambda: layout_topics <= set(client.channels))     # the layout shows live channels
        finally:
            client.close()
        twist = bag.typestore().deserialize_cdr(client.messages["/cmd_vel"][-1], "geometry_msgs/msg/Twist")
        assert 0 < twist.linear.x <= 0.13
    finally:
        assert run.stop() == 0
    assert _listening_addresses(port) == set()


def test_a_port_that_is_taken_is_one_line_and_exit_2():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        for argv in (["-m", "epuck_bringup", "--foxglove", str(port)],
                     ["-m", "epuck_viz.live_view", "--port", str(port)]):
            p = subprocess.run([sys.executable, *argv], capture_output=True, text=True, timeout=60)
            assert p.returncode == 2, p.stdout + p.stderr
            assert re.fullmatch(rf"error: ws://127\.0\.0\.1:{port}: cannot serve the Foxglove live view there: .*\n",
                                p.stderr)
    p = subprocess.run([sys.executable, "-m", "epuck_bringup", "--foxglove", "70000"], capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "0..65535" in p.stderr
