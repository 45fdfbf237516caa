"""The simulator node in-process on the harness's executor."""
import math
import threading
import time

import numpy as np
import pytest
from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, Range
from std_srvs.srv import SetBool, Trigger

from epuck_common import epuck, qos
from epuck_sim_node import odometry
from epuck_sim_node.sim_node import EpuckSimNode
from epuck_sim_node.world_config import load_world
from paths import package_dir


def sim(add_node, **params):
    defaults = {"real_time_factor": 0.0, "free_run": True}     # nobody answers here
    defaults.update(params)
    return add_node(EpuckSimNode, parameter_overrides=[Parameter(k, value=v) for k, v in defaults.items()])


def collect(node, msg_type, topic, n=1, qos_profile=qos.SENSOR_SUBSCRIBE):
    """A future that completes with the first n messages on topic."""
    fut, got = Future(), []

    def cb(msg):
        if not fut.done():
            got.append(msg)
            if len(got) >= n:
                fut.set_result(list(got))
    node.create_subscription(msg_type, topic, cb, qos_profile)
    return fut


def test_all_topics_appear_with_the_right_types(add_node, spin_until):
    s = sim(add_node)
    probe = add_node("probe")
    expected = {f"/ps{i}": "sensor_msgs/msg/Range" for i in range(8)}
    expected.update({"/camera/image_raw": "sensor_msgs/msg/Image", "/camera/camera_info": "sensor_msgs/msg/CameraInfo",
                     "/odom": "nav_msgs/msg/Odometry", "/clock": "rosgraph_msgs/msg/Clock",
                     "/sim/ground_truth": "nav_msgs/msg/Odometry", "/sim/collisions": "std_msgs/msg/UInt32",
                     "/sim/target_reached": "std_msgs/msg/Bool", "/sim/target_distance": "std_msgs/msg/Float64",
                     "/sim/topdown": "sensor_msgs/msg/Image", "/cmd_vel": "geometry_msgs/msg/Twist"})
    done = Future()

    def check():
        have = dict((n, t[0]) for n, t in probe.get_topic_names_and_types())
        if all(have.get(k) == v for k, v in expected.items()) and not done.done():
            done.set_result(have)
    have = spin_until(done, timeout=10.0, on_tick=check)
    assert all(have[k] == v for k, v in expected.items())
    services = dict(s.get_service_names_and_types())
    assert services["/sim/reset"] == ["std_srvs/srv/Trigger"]
    assert services["/sim/pause"] == ["std_srvs/srv/SetBool"]


def test_range_image_and_info_messages(add_node, spin_until):
    sim(add_node)
    probe = add_node("probe")
    ranges = collect(probe, Range, "ps0")
    image = collect(probe, Image, "camera/image_raw")
    info = collect(probe, CameraInfo, "camera/camera_info")
    [r] = spin_until(ranges)
    assert r.header.frame_id == "ps0" and r.radiation_type == Range.INFRARED
    assert r.field_of_view == pytest.approx(epuck.IR_APERTURE) and r.max_range == pytest.approx(0.07)
    assert math.isinf(r.range) or 0.0 <= r.range <= 0.07        # default start: nothing near
    [img] = spin_until(image)
    assert (img.width, img.height, img.encoding, img.step) == (52, 39, "rgb8", 156)
    assert len(img.data) == 52 * 39 * 3
    [ci] = spin_until(info)
    assert (ci.width, ci.height) == (52, 39) and ci.k[0] == pytest.approx(26 / math.tan(0.42))


def test_clock_advances_by_the_control_period(add_node, spin_until):
    sim(add_node)
    probe = add_node("probe")
    ticks = spin_until(collect(probe, Clock, "/clock", n=5, qos_profile=qos.CLOCK))
    ns = [t.clock.sec * 10**9 + t.clock.nanosec for t in ticks]
    # /clock is keep-last-1 (as rclpy's TimeSource takes it): a fast reader may skip ticks,
    # but every tick is a whole number of control periods, later than the one before.
    assert all(b > a for a, b in zip(ns, ns[1:]))
    assert all(t % 64_000_000 == 0 for t in ns)


def test_a_twist_moves_the_robot(add_node, spin_until):
    # use_sim_time must not stall the simulator: its own timer runs on the steady clock
    s = sim(add_node, use_sim_time=True)
    probe = add_node("probe")
    cmd = probe.create_publisher(Twist, "cmd_vel", qos.RELIABLE)
    x0 = s.world.pose[0]
    moved = Future()

    def drive():
        t = Twist()
        t.linear.x = 0.1
        cmd.publish(t)
        if s.world.pose[0] > x0 + 0.05 and not moved.done():
            moved.set_result(s.world.pose)
    x, y, th = spin_until(moved, timeout=10.0, on_tick=drive)
    assert abs(th) < 0.01                                # straight ahead (start yaw 0)
    assert list(s.world.wheels) == pytest.approx([5.0, 5.0])   # v / r


def test_ground_truth_and_odometry_follow_the_robot(add_node, spin_until):
    sim(add_node, world=str(package_dir("epuck_sim_node") / "worlds" / "walls_only.yml"))
    probe = add_node("probe")
    cmd = probe.create_publisher(Twist, "cmd_vel", qos.RELIABLE)
    t = Twist()
    t.angular.z = 1.0
    truth = collect(probe, Odometry, "sim/ground_truth", n=40)
    odom = collect(probe, Odometry, "odom", n=40)
    spin_until(truth, timeout=10.0, on_tick=lambda: cmd.publish(t))
    spin_until(odom, timeout=10.0)
    last = odom.result()[-1]
    assert last.header.frame_id == "odom" and last.child_frame_id == "base_link"
    # the wheels' turn as the encoders measured it: off by the noise the covariance says
    assert abs(last.twist.twist.angular.z - 1.0) < 5 * math.sqrt(last.twist.covariance[35])
    yaw = 2 * math.atan2(last.pose.pose.orientation.z, last.pose.pose.orientation.w)
    assert yaw > 0.5                                       # it turned left
    first, cov = odom.result()[0].pose.covariance, last.pose.covariance.reshape(6, 6)
    assert np.allclose(cov, cov.T) and np.all(np.linalg.eigvalsh(cov) > 0)
    assert cov[5, 5] > first[35] and cov[0, 0] > 0          # the heading's uncertainty grows as it turns
    g = truth.result()[-1]
    assert g.header.frame_id == "world"


def test_reset_returns_to_the_start_with_a_new_seed(add_node, spin_until, wait_until, executor):
    s = sim(add_node)
    probe = add_node("probe")
    cmd = probe.create_publisher(Twist, "cmd_vel", qos.RELIABLE)
    go = Twist()
    go.linear.x = 0.1
    start = tuple(map(float, s.config.robot_pose))
    wait_until(lambda: s.world.pose[:2] != start[:2], timeout=10.0, action=lambda: cmd.publish(go))
    s.set_parameters([Parameter("seed", value=9)])
    client = probe.create_client(Trigger, "sim/reset")
    assert client.wait_for_service(timeout_sec=5.0)
    resp = spin_until(client.call_async(Trigger.Request()))
    assert resp.success and "seed 9" in resp.message
    assert s.world.seed == 9 and s.world.pose == start


def test_pause_stops_time(add_node, spin_until, wait_until):
    s = sim(add_node)
    probe = add_node("probe")
    client = probe.create_client(SetBool, "sim/pause")
    assert client.wait_for_service(timeout_sec=5.0)
    assert spin_until(client.call_async(SetBool.Request(data=True))).message == "paused"
    t = s.world.time
    deadline = time.monotonic() + 0.3
    wait_until(lambda: time.monotonic() > deadline, timeout=1.0)          # 0.3 s of wall time, spinning
    assert s.world.time == t
    spin_until(client.call_async(SetBool.Request(data=False)))
    wait_until(lambda: s.world.time > t)


def test_malformed_commands_are_ignored_and_the_node_runs_on(add_node, spin_until):
    s = sim(add_node)
    probe = add_node("probe")
    cmd = probe.create_publisher(Twist, "cmd_vel", qos.RELIABLE)
    truth = collect(probe, Odometry, "sim/ground_truth", n=20)
    bad = Twist()
    bad.linear.x = float("nan")
    bad.angular.z = float("inf")
    spin_until(truth, timeout=10.0, on_tick=lambda: cmd.publish(bad))
    last = truth.result()[-1]
    assert last.header.stamp.sec * 10**9 + last.header.stamp.nanosec > 0       # time runs on
    x, y, _ = s.config.robot_pose
    assert (last.pose.pose.position.x, last.pose.pose.position.y) == pytest.approx((x, y), abs=1e-9)
    assert last.twist.twist.linear.x == pytest.approx(0.0, abs=1e-9)


def test_wheels_stop_when_commands_stop(add_node, wait_until):
    sim(add_node, real_time_factor=4.0)
    probe = add_node("probe")
    cmd = probe.create_publisher(Twist, "cmd_vel", qos.RELIABLE)
    speeds = []

    def on_truth(msg):
        speeds.append((msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec, msg.twist.twist.linear.x))
    probe.create_subscription(Odometry, "sim/ground_truth", on_truth, QoSProfile(depth=100))
    go = Twist()
    go.linear.x = 0.1
    wait_until(lambda: speeds and speeds[-1][1] > 0.09, timeout=10.0, action=lambda: cmd.publish(go))
    last_cmd = speeds[-1][0]
    stopped_at = wait_until(lambda: speeds[-1][1] < 1e-3 and speeds[-1][0], timeout=10.0)
    # the watchdog stops the wheels 0.5 s of sim time after the last command, not before
    assert 0.5e9 <= stopped_at - last_cmd <= 0.5e9 + 8 * 64_000_000


def test_lockstep_waits_for_the_answer_to_each_frame(add_node, wait_until):
    s = sim(add_node, lockstep=True, lockstep_timeout=30.0)
    probe = add_node("probe")
    cmd = probe.create_publisher(Twist, "cmd_vel", qos.RELIABLE)
    frames = []
    answering = threading.Event()
    answering.set()

    def on_range(msg):
        frames.append(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec)
        if answering.is_set():
            cmd.publish(Twist())            # answer every frame
    probe.create_subscription(Range, "ps0", on_range, qos.SENSOR_SUBSCRIBE)
    wait_until(lambda: len(set(frames)) >= 6, timeout=20.0)
    # every frame from t = 0 on, one control period apart (the first may come twice: it is
    # sent again until someone answers it)
    assert sorted(set(frames))[:6] == [k * 64_000_000 for k in range(6)]
    # with nobody answering, time stands still
    answering.clear()
    t = s.world.time_ns
    deadline = time.monotonic() + 0.5
    wait_until(lambda: time.monotonic() > deadline, timeout=2.0)          # 0.5 s of wall time, spinning
    assert s.world.time_ns - t <= 64_000_000


def test_stamped_commands_and_namespaces(add_node, spin_until):
    s = add_node(EpuckSimNode, namespace="/robot1",
                 parameter_overrides=[Parameter("real_time_factor", value=0.0),
                                      Parameter("cmd_vel_stamped", value=True)])
    probe = add_node("probe")
    cmd = probe.create_publisher(TwistStamped, "/robot1/cmd_vel", qos.RELIABLE)
    r = collect(probe, Range, "/robot1/ps3")
    spin_until(r)
    moved = Future()

    def drive():
        t = TwistStamped()
        t.twist.angular.z = 2.0
        cmd.publish(t)
        if s.world.pose[2] > 0.2 and not moved.done():
            moved.set_result(True)
    spin_until(moved, timeout=10.0, on_tick=drive)


def test_every_published_message_is_the_frame_built_field_by_field(add_node, wait_until, tmp_path):
    """The node keeps its messages serialized and rewrites their numbers in place; what
    arrives must be the message built the plain way from the same frame and world state."""
    from rclpy.serialization import deserialize_message, serialize_message
    from std_msgs.msg import Bool, Float64, UInt32

    from epuck_common.conversions import stamp, yaw_quaternion
    world = tmp_path / "near.yml"           # a block 3 cm in front: finite ranges on ps0, ps7
    world.write_text("arena: {width: 1.0, height: 1.0}\nblocks:\n"
                     "  - {name: green, pose: [0.1, 0.0, 0.3], size: [0.08, 0.08], color: green}\n"
                     "robot: {pose: [0.0, 0.0, 0.2]}\ntarget: green\n")
    s = sim(add_node, world=str(world), lockstep=True, free_run=False, lockstep_timeout=30.0)
    sent = []
    frames_of = s.sim.frames
    s.sim.frames = lambda: sent.append(frames_of()[0]) or [sent[-1]]
    probe = add_node("probe")
    cmd = probe.create_publisher(Twist, "cmd_vel", qos.RELIABLE)
    types = {f"ps{i}": Range for i in range(8)}
    types.update({"camera/image_raw": Image, "camera/camera_info": CameraInfo, "odom": Odometry,
                  "sim/ground_truth": Odometry, "sim/collisions": UInt32, "sim/target_distance": Float64,
                  "sim/target_reached": Bool, "clock": Clock})
    got = {}
    for topic, t in types.items():
        probe.create_subscription(t, topic, lambda m, topic=topic: got.__setitem__(topic, m),
                                  qos.CLOCK if topic == "clock" else qos.SENSOR_SUBSCRIBE)
    twist = Twist()
    twist.linear.x, twist.angular.z = -0.02, 0.7
    for k in range(1, 4):                   # answer three frames, then the sim waits at t = 3 x 64 ms
        wait_until(lambda: len(got) == len(types) and got["clock"].clock.nanosec == (k - 1) * 64_000_000,
                   timeout=10.0)
        cmd.publish(twist)
    now_ns = 3 * 64_000_000
    wait_until(lambda: all(stamp_of(m) in (now_ns, None) for m in got.values()), timeout=10.0)
    f, robot = sent[-1], s.world.robots[0]
    assert f.time_ns == now_ns and s.world.time_ns == now_ns
    now = stamp(now_ns)

    def expect(msg, frame_id=None):
        if frame_id is not None:
            msg.header.stamp, msg.header.frame_id = now, frame_id
        return deserialize_message(serialize_message(msg), type(msg))     # float32 fields rounded
    for i, r in enumerate(f.ir.range.tolist()):
        want = expect(Range(radiation_type=Range.INFRARED, field_of_view=epuck.IR_APERTURE,
                            min_range=float(epuck.IR_TABLE_DISTANCE[0]), max_range=epuck.IR_MAX_RANGE, range=r),
                      f"ps{i}")
        assert got[f"ps{i}"] == want
    assert math.isfinite(got["ps0"].range)
    assert got["camera/image_raw"] == expect(Image(height=39, width=52, encoding="rgb8", step=156,
                                                   data=f.image.tobytes()), "camera")
    assert got["camera/camera_info"].header.stamp == now and got["camera/camera_info"].header.frame_id == "camera"
    odom = Odometry(child_frame_id="base_link")
    odom.pose.pose.position.x, odom.pose.pose.position.y, _ = robot.odometry_pose()
    odom.pose.pose.orientation = yaw_quaternion(robot.odom[2] - robot.spec.pose[2])
    odom.twist.twist.linear.x, odom.twist.twist.angular.z = robot.odom_twist
    odom.pose.covariance = odometry.pose_covariance_6x6(robot.odom_cov)
    odom.twist.covariance = odometry.twist_covariance_6x6(*robot.odom_twist_cov)
    assert got["odom"] == expect(odom, "odom")
    # the commanded turn as the encoders counted it: within the noise its covariance says
    assert abs(odom.twist.twist.angular.z - 0.7) < 5 * math.sqrt(robot.odom_twist_cov[1]) < 0.1
    x, y, th = robot.pose
    vx, vy, wz = robot.velocity
    truth = Odometry(child_frame_id="base_link")
    truth.pose.pose.position.x, truth.pose.pose.position.y = x, y
    truth.pose.pose.orientation = yaw_quaternion(th)
    truth.twist.twist.linear.x = math.cos(th) * vx + math.sin(th) * vy
    truth.twist.twist.linear.y = -math.sin(th) * vx + math.cos(th) * vy
    truth.twist.twist.angular.z = wz
    assert got["sim/ground_truth"] == expect(truth, "world")
    # the three without a header: wait for this frame's (they may trail the stamped ones)
    want = {"sim/collisions": robot.collisions, "sim/target_distance": f.target_distance,
            "sim/target_reached": f.target_reached}
    wait_until(lambda: all(got[k].data == v for k, v in want.items()), timeout=5.0)


def stamp_of(msg):
    t = msg.clock if isinstance(msg, Clock) else getattr(getattr(msg, "header", None), "stamp", None)
    return None if t is None else t.sec * 10**9 + t.nanosec


def test_a_new_world_takes_effect_at_the_next_reset_and_a_bad_one_is_refused(add_node, spin_until, tmp_path):
    s = sim(add_node)
    probe = add_node("probe")
    walls = package_dir("epuck_sim_node") / "worlds" / "walls_only.yml"
    [ok] = s.set_parameters([Parameter("world", value=str(walls))])
    assert ok.successful
    assert s.config.file != walls                         # the run goes on in the old world
    client = probe.create_client(Trigger, "sim/reset")
    assert client.wait_for_service(timeout_sec=5.0)
    resp = spin_until(client.call_async(Trigger.Request()))
    assert resp.success and "walls_only.yml" in resp.message
    assert s.world.time == 0.0 and s.world.pose == tuple(map(float, load_world(walls).robot_pose))
    bad = tmp_path / "bad.yml"
    bad.write_text("arena: {width: -1.0}\n")
    two = tmp_path / "two.yml"
    two.write_text("robots:\n  - {name: epuck1, pose: [-0.2, 0.0]}\n  - {name: epuck2, pose: [0.2, 0.0]}\n")
    for path, words in ((bad, "bad.yml"), (tmp_path / "missing.yml", "missing.yml"), (two, "restart the node")):
        [r] = s.set_parameters([Parameter("world", value=str(path))])
        assert not r.successful and words in r.reason
    default = package_dir("epuck_sim_node") / "worlds" / "default.yml"
    r = s.set_parameters_atomically([Parameter("world", value=str(default)), Parameter("seed", value=-1)])
    assert not r.successful                                # a good world in a refused change is not taken
    resp = spin_until(client.call_async(Trigger.Request()))
    assert "walls_only.yml" in resp.message                # the refused changes changed nothing
