"""End to end: the whole system in one process and across processes, and its faults."""
import json
import signal
import time

import pytest
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile
from rclpy.task import Future
from sensor_msgs.msg import JointState, Range

from epuck_bringup.inprocess import run_ros
from epuck_common.conversions import quaternion_yaw, yaw_quaternion

from epuck_common.ros_env import fresh_domain
from launch_helpers import Launched, alive


def as_sent(rows):
    """Ground truth as it arrives over ROS: yaw through its quaternion."""
    return [(t, x, y, quaternion_yaw(yaw_quaternion(yaw))) for t, x, y, yaw in rows]


@pytest.fixture
def own_domain():
    """A context and executor on a ROS domain of their own: nothing another test left
    behind reaches a run that is compared bit for bit."""
    import rclpy
    from rclpy.context import Context

    from epuck_common.node_main import make_executor
    ctx = Context()
    rclpy.init(context=ctx, domain_id=int(fresh_domain()))
    ex = make_executor(ctx)
    try:
        yield ctx, ex
    finally:
        ex.shutdown()
        rclpy.try_shutdown(context=ctx)


@pytest.mark.parametrize("lockstep", [["--lockstep"], []], ids=["--lockstep", "full speed alone"])
def test_one_process_and_four_processes_give_the_same_trajectory(own_domain, tmp_path, lockstep):
    """Full speed means lockstep, asked for or not: a run over four processes is the run of one."""
    duration = 20.0
    run = Launched(*lockstep, "--rtf", "0", "--seed", "5", "--duration", str(duration), "--report", str(tmp_path),
                   domain=fresh_domain())
    try:
        run.wait_for(r"wrote .*metrics.json", timeout=120)
        assert run.wait_exit() == 0
    finally:
        run.kill()
    context, executor = own_domain
    one = run_ros(None, seed=5, budget_s=duration, until_target=False, context=context, executor=executor)
    rows = [tuple(r) for r in json.loads((tmp_path / "trajectory.json").read_text())["rows"]]
    four = [r for r in rows if r[0] <= duration + 1e-9]
    assert len(four) == len(one.trajectory) == round(duration / 0.064) + 1
    assert four == as_sent(one.trajectory)                # to the last bit
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert set(metrics) == {"reached_target", "time_to_target_s", "collisions", "sim_time_s", "wall_time_s",
                            "path_length_m", "shortest_path_m", "spl", "seed", "world"}
    assert metrics["shortest_path_m"] > 0 and 0 <= metrics["spl"] <= 1
    assert metrics["seed"] == 5 and metrics["collisions"] == one.collisions
    assert (tmp_path / "trajectory.png").read_bytes()[:4] == b"\x89PNG"
    assert not any("Traceback" in line for line in run.lines)      # every node stopped cleanly


def test_the_graph_shows_the_documented_nodes_topics_and_rates(add_node, spin_until, wait_until):
    run = Launched("--rtf", "1.0")
    try:
        run.wait_for("every node is up", timeout=60)
        probe = add_node("graph_probe")
        expected_nodes = {"epuck_sim", "avoid_node", "seek_node", "wander_node", "arbiter_node"}
        wait_until(lambda: expected_nodes <= set(probe.get_node_names()), timeout=30.0)
        types = dict(probe.get_topic_names_and_types())
        documented = {"/ps0": "sensor_msgs/msg/Range", "/ps5": "sensor_msgs/msg/Range",
                      "/camera/image_raw": "sensor_msgs/msg/Image", "/camera/camera_info": "sensor_msgs/msg/CameraInfo",
                      "/cmd_vel": "geometry_msgs/msg/Twist", "/odom": "nav_msgs/msg/Odometry",
                      "/clock": "rosgraph_msgs/msg/Clock", "/avoid/wheels": "sensor_msgs/msg/JointState",
                      "/seek/wheels": "sensor_msgs/msg/JointState", "/wander/wheels": "sensor_msgs/msg/JointState",
                      "/sim/ground_truth": "nav_msgs/msg/Odometry"}
        for topic, kind in documented.items():
            assert types.get(topic) == [kind], topic
        # what `ros2 node info /avoid_node` would show
        subs = dict(probe.get_subscriber_names_and_types_by_node("avoid_node", "/"))
        assert {f"/ps{i}" for i in (5, 6, 7, 0, 1, 2)} <= set(subs)
        pubs = dict(probe.get_publisher_names_and_types_by_node("arbiter_node", "/"))
        assert pubs["/cmd_vel"] == ["geometry_msgs/msg/Twist"]
        # `ros2 topic hz /ps0`, in sim time: one reading per 64 ms control period
        stamps = []
        got = Future()

        def on_range(msg):
            stamps.append(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec)
            if len(stamps) >= 40 and not got.done():
                got.set_result(1)
        probe.create_subscription(Range, "/ps0", on_range, QoSProfile(depth=50))
        spin_until(got, timeout=30.0)
        gaps = {b - a for a, b in zip(stamps, stamps[1:])}
        assert gaps == {64_000_000}
    finally:
        run.stop()
        run.kill()


def test_killing_avoid_node_stops_the_robot_then_it_is_restarted_and_drives_on(add_node, spin_until, wait_until, tmp_path):
    run = Launched("--rtf", "2.0", "--until-target", "--duration", "200", "--report", str(tmp_path))
    try:
        run.wait_for("every node is up", timeout=60)
        probe = add_node("fault_probe")
        truth, suggestions = [], []
        probe.create_subscription(Odometry, "/sim/ground_truth", truth.append, QoSProfile(depth=100))
        probe.create_subscription(JointState, "/avoid/wheels", suggestions.append, QoSProfile(depth=100))
        wait_until(lambda: len(truth) > 20 and len(suggestions) > 20 and truth[-1].twist.twist.linear.x > 0.05,
                   timeout=30.0)
        [pid] = run.pids("avoid_node")
        import os
        os.kill(pid, signal.SIGKILL)
        stopped = Future()

        def check_stop():
            m = truth[-1]
            t = m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
            if abs(m.twist.twist.linear.x) < 1e-3 and abs(m.twist.twist.angular.z) < 1e-3 and not stopped.done():
                stopped.set_result(t)
        t_stop = spin_until(stopped, timeout=30.0, on_tick=check_stop)
        last = suggestions[-1].header.stamp
        t_last = last.sec + last.nanosec * 1e-9
        # stopped once the last avoidance suggestion is older than the arbiter's timeout
        # (0.5 s), give or take its watchdog period and a few frames for the messages in
        # flight between four processes at twice real time
        assert 0.5 <= t_stop - t_last <= 0.5 + 0.05 + 4 * 0.064 + 1e-6
        run.wait_for(r"avoid_node exited with code -9; restarting it", timeout=30)
        run.wait_for(r"started avoid_node \(pid \d+\)", timeout=30, after=run.matched_at + 1)
        assert len(run.pids("avoid_node")) == 2
        run.wait_for(r"the avoidance layer is back", timeout=60)
        run.wait_for(r"wrote .*metrics.json", timeout=180)
        assert run.wait_exit() == 0
        metrics = json.loads((tmp_path / "metrics.json").read_text())
        assert metrics["reached_target"] is True
        assert not any("Traceback" in line for line in run.lines), "\n".join(run.lines)
    finally:
        run.kill()


def test_killing_the_simulator_leaves_the_others_waiting_and_sigterm_leaves_nothing():
    run = Launched("--rtf", "1.0", "--no-respawn")
    try:
        run.wait_for("every node is up", timeout=60)
        names = ("epuck_sim_node", "avoid_node", "seek_node", "wander_node", "arbiter_node")
        pids = {name: run.pids(name)[0] for name in names}
        import os
        os.kill(pids["epuck_sim_node"], signal.SIGKILL)
        run.wait_for(r"epuck_sim_node exited with code -9; was not restarted", timeout=30)
        time.sleep(2.0)          # the others must still be there a while later
        assert all(alive(pids[n]) for n in names[1:])
        assert run.stop(signal.SIGTERM) == 0
        deadline = time.monotonic() + 10
        while any(alive(p) for p in pids.values()) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(alive(p) for p in pids.values())
    finally:
        run.kill()


def test_a_namespace_moves_every_topic_but_the_clock(add_node, wait_until):
    run = Launched("--rtf", "1.0", "--namespace", "robot1")
    try:
        run.wait_for("every node is up", timeout=60)
        probe = add_node("ns_probe")
        wanted = {"/robot1/ps0", "/robot1/camera/image_raw", "/robot1/cmd_vel", "/robot1/avoid/wheels",
                  "/robot1/seek/wheels", "/robot1/wander/wheels", "/robot1/sim/ground_truth", "/clock"}
        wait_until(lambda: wanted <= {n for n, _ in probe.get_topic_names_and_types()}
                   and ("avoid_node", "/robot1") in probe.get_node_names_and_namespaces(), timeout=30.0)
        names = {n for n, _ in probe.get_topic_names_and_types()}
        assert "/ps0" not in names and "/cmd_vel" not in names
        assert ("avoid_node", "/robot1") in probe.get_node_names_and_namespaces()
    finally:
        run.stop()
        run.kill()


def test_two_identical_lockstep_runs_give_byte_identical_trajectories(tmp_path):
    """The run ends at its duration, not at whatever frame was in flight when it stopped."""
    files = []
    for k in range(2):
        run = Launched("--rtf", "0", "--seed", "3", "--duration", "5", "--report", str(tmp_path / str(k)),
                       domain=fresh_domain())
        assert run.wait_exit(timeout=120) == 0, "\n".join(run.lines[-20:])
        files.append((tmp_path / str(k) / "trajectory.json").read_bytes())
    assert files[0] == files[1]
    rows = json.loads(files[0])["rows"]
    assert rows[-1][0] == pytest.approx(5.056) and len(rows) == 80        # frames 0 .. 79 at 64 ms


def test_the_learned_controller_starts_at_once_and_drives(tmp_path):
    """Its run has no wander node: the launcher must not wait for one."""
    run = Launched("--controller", "learned", "--rtf", "0", "--duration", "3", "--report", str(tmp_path),
                   domain=fresh_domain())
    assert run.wait_exit(timeout=60) == 0, "\n".join(run.lines[-20:])
    assert any("every node is up" in line for line in run.lines)
    assert not any("starting anyway" in line for line in run.lines), "\n".join(run.lines[-20:])
    assert not any("wander_node" in line and "started" in line for line in run.lines)
    assert json.loads((tmp_path / "metrics.json").read_text())["path_length_m"] > 0.02
