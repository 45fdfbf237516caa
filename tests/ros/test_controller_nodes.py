"""avoid_node, seek_node and arbiter_node in-process on the harness's executor."""
import itertools
import time
from types import SimpleNamespace

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Twist, TwistStamped
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image, JointState, Range

from ann_core import serialize
from arbiter_node.arbiter_node import ArbiterNode
from epuck_control.fusion import Fusion
from avoid_node.avoid_node import AvoidNode
from epuck_common import epuck, qos, suggestion
from epuck_control.networks import packaged
from seek_node.seek_node import SeekNode

from helpers import image_for
from ros_helpers import arbiter, first, ranges, repeat_until, report_rule, send_frame


def test_avoid_node_answers_a_complete_frame_with_its_stamp(add_node, spin_until):
    add_node(AvoidNode, parameter_overrides=report_rule("avoid_node"))
    probe = add_node("probe")
    pubs = ranges(probe)
    t = Time(sec=2, nanosec=560_000_000)
    out = first(probe, JointState, "avoid/wheels")
    row = [1, 0, 0, 0, 0, 0]                               # wall on the left
    [msg] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, lambda: send_frame(pubs, t, row)))
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (2, 560_000_000)
    expected = serialize.load(packaged("avoidance")).run(np.array(row, dtype=float))
    assert suggestion.read(msg) == pytest.approx(tuple(expected))
    assert msg.velocity[0] > msg.velocity[1]                 # turn right, away from the wall


def test_avoid_node_waits_for_all_six_readings(add_node, wait_until, executor):
    add_node(AvoidNode, parameter_overrides=report_rule("avoid_node"))
    probe = add_node("probe")
    pubs = ranges(probe)
    got = []
    probe.create_subscription(JointState, "avoid/wheels", got.append, qos.RELIABLE)
    # wait until all six subscriptions are matched
    wait_until(lambda: all(pubs[n].get_subscription_count() for n in epuck.FRONT_SIX), timeout=10.0)
    t1, t2 = Time(sec=1), Time(sec=2)
    send_frame(pubs, t1, [0, 0, 1, 1, 0, 0], skip=("ps2",))   # incomplete
    send_frame(pubs, t2, [0, 0, 1, 1, 0, 0])
    wait_until(lambda: got, timeout=10.0)
    for _ in range(20):
        executor.spin_once(timeout_sec=0.01)
    assert [m.header.stamp.sec for m in got] == [2]


def test_avoid_node_survives_nan_ranges(add_node, spin_until):
    add_node(AvoidNode, parameter_overrides=report_rule("avoid_node"))
    probe = add_node("probe")
    pubs = ranges(probe)
    out = first(probe, JointState, "avoid/wheels")

    def send():
        bad = Range()
        bad.header.stamp = Time(sec=1)
        bad.range = float("nan")
        pubs["ps7"].publish(bad)
        send_frame(pubs, Time(sec=1), [0] * 6, skip=("ps7",))
        send_frame(pubs, Time(sec=3), [0] * 6)
    [msg] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, send, every=8))
    assert msg.header.stamp.sec == 3                       # the NaN frame was skipped, the next one answered


def send_image(pub, t, row, encoding="rgb8", data=None, step=None):
    img = Image()
    img.header.stamp = t
    img.height, img.width, img.encoding = epuck.CAMERA_HEIGHT, epuck.CAMERA_WIDTH, encoding
    d, s = image_for(row, encoding) if encoding in ("rgb8", "bgr8", "rgba8", "bgra8") else (b"", 0)
    img.data, img.step = data if data is not None else d, step if step is not None else s
    pub.publish(img)


@pytest.mark.parametrize("encoding", ["rgb8", "bgra8"])
def test_seek_node_answers_an_image_with_its_stamp(add_node, spin_until, encoding):
    add_node(SeekNode)
    probe = add_node("probe")
    pub = probe.create_publisher(Image, "camera/image_raw", qos.RELIABLE)
    out = first(probe, JointState, "seek/wheels")
    row = [0, 0, 0, 0, 1]                                  # green block on the right
    [msg] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, lambda: send_image(pub, Time(sec=7), row, encoding)))
    assert msg.header.stamp.sec == 7
    expected = serialize.load(packaged("seek")).run(np.array(row, dtype=float))
    assert suggestion.read(msg) == pytest.approx(tuple(expected))


def test_seek_node_refuses_malformed_images_and_runs_on(add_node, spin_until):
    add_node(SeekNode)
    probe = add_node("probe")
    pub = probe.create_publisher(Image, "camera/image_raw", qos.RELIABLE)
    out = first(probe, JointState, "seek/wheels")

    def send():
        send_image(pub, Time(sec=1), [1] * 5, encoding="mono16")
        send_image(pub, Time(sec=2), [1] * 5, data=b"\0" * 100)
        send_image(pub, Time(sec=3), [1] * 5)
    [msg] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, send, every=8))
    assert msg.header.stamp.sec == 3


def test_arbiter_fuses_the_pair_of_one_frame(add_node, spin_until):
    arbiter(add_node)
    probe = add_node("probe")
    avoid = probe.create_publisher(JointState, "avoid/wheels", qos.RELIABLE)
    seek = probe.create_publisher(JointState, "seek/wheels", qos.RELIABLE)
    t = Time(sec=5)
    out = first(probe, Twist, "cmd_vel")

    # Whichever arrives first, the frame waits for its partner: a seek layer never heard
    # from gets its grace counted from the first frame.  Resent pairs are answered once.
    def send():
        seek.publish(suggestion.make(t, 1.0, 0.3))
        avoid.publish(suggestion.make(t, 0.0, 0.0))
    [cmd] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, send))
    v, omega = Fusion().twist((0.0, 0.0), (1.0, 0.3))
    assert (cmd.linear.x, cmd.angular.z) == pytest.approx((v, omega))
    assert omega < 0                                       # toward the block on the right


def test_arbiter_waits_for_the_seek_answer_of_the_same_frame(add_node, wait_until, executor):
    arbiter(add_node, cmd_vel_stamped=True)
    probe = add_node("probe")
    avoid = probe.create_publisher(JointState, "avoid/wheels", qos.RELIABLE)
    seek = probe.create_publisher(JointState, "seek/wheels", qos.RELIABLE)
    got = []
    probe.create_subscription(TwistStamped, "cmd_vel", got.append, qos.RELIABLE)
    wait_until(lambda: avoid.get_subscription_count() and seek.get_subscription_count(), timeout=10.0)
    seek.publish(suggestion.make(Time(sec=1), 0.0, 0.0))       # the seek layer is alive
    for _ in range(10):
        executor.spin_once(timeout_sec=0.01)
    avoid.publish(suggestion.make(Time(sec=1, nanosec=64_000_000), 0.0, 0.0))
    for _ in range(20):
        executor.spin_once(timeout_sec=0.01)
    assert got == []                                       # seek's answer for this frame is still due
    seek.publish(suggestion.make(Time(sec=1, nanosec=64_000_000), 1.0, 1.0))
    wait_until(lambda: got)
    assert len(got) == 1 and got[0].header.stamp.nanosec == 64_000_000
    assert got[0].twist.angular.z == pytest.approx(0.0) and got[0].twist.linear.x == pytest.approx(0.1256)


def test_arbiter_drives_on_avoidance_alone_when_seek_is_stale(add_node, wait_until):
    arbiter(add_node, cmd_vel_stamped=True)
    probe = add_node("probe")
    avoid = probe.create_publisher(JointState, "avoid/wheels", qos.RELIABLE)
    got = []
    probe.create_subscription(TwistStamped, "cmd_vel", got.append, qos.RELIABLE)
    frames = itertools.count(1)

    def send():
        avoid.publish(suggestion.make(Time(sec=4, nanosec=next(frames) * 64_000_000), 1.0, 0.7))
    # no seek suggestion at all: the first frames wait for one, then (after 0.5 s of frames)
    # the arbiter drives on avoidance alone
    wait_until(lambda: got, timeout=10.0, action=send)
    first_sent = 4 * 10**9 + 64_000_000
    assert got[0].header.stamp.sec * 10**9 + got[0].header.stamp.nanosec - first_sent > 0.5e9
    assert (got[0].twist.linear.x, got[0].twist.angular.z) == pytest.approx(Fusion().twist((1.0, 0.7), (0.0, 0.0)))


def test_a_command_sent_before_its_reader_matched_goes_again_when_the_frame_comes_again(
        add_node, wait_until, executor, capfd):
    arbiter(add_node, cmd_vel_stamped=True)
    probe = add_node("probe")
    avoid = probe.create_publisher(JointState, "avoid/wheels", qos.RELIABLE)
    seek = probe.create_publisher(JointState, "seek/wheels", qos.RELIABLE)
    wait_until(lambda: avoid.get_subscription_count() and seek.get_subscription_count(), timeout=10.0)
    t = Time(sec=2, nanosec=128_000_000)

    def frame():
        seek.publish(suggestion.make(t, 1.0, 0.3))
        avoid.publish(suggestion.make(t, 0.0, 0.0))

    def spin(n=40, resend=False):
        for i in range(n):
            if resend and i % 4 == 0:
                frame()
            executor.spin_once(timeout_sec=0.01)

    frame()
    spin()                                             # answered, to nobody
    got = []
    probe.create_subscription(TwistStamped, "cmd_vel", got.append, qos.RELIABLE)
    ticks = itertools.count()
    # the simulator resends the frame it has no answer for: once the new reader has matched,
    # the command goes again
    wait_until(lambda: got, timeout=10.0, action=lambda: next(ticks) % 4 or frame())
    v, omega = Fusion().twist((0.0, 0.0), (1.0, 0.3))
    assert got[0].header.stamp == t and (got[0].twist.linear.x, got[0].twist.angular.z) == pytest.approx((v, omega))
    spin(resend=True)                                  # every reader has it now: nothing more
    assert len(got) == 1
    assert "1 reader(s), 0 when the command for the frame at t = 2.128 s went out" in capfd.readouterr().err


def test_watchdog_stops_the_robot_and_resumes(add_node, wait_until, capfd):
    arbiter(add_node)
    probe = add_node("probe")
    clock = probe.create_publisher(Clock, "/clock", qos.CLOCK)
    avoid = probe.create_publisher(JointState, "avoid/wheels", qos.RELIABLE)
    cmds = []
    probe.create_subscription(Twist, "cmd_vel", cmds.append, qos.RELIABLE)
    sim = SimpleNamespace(now=0, last_avoid=0)              # ns: the clock, the last suggestion

    def frame(avoid_alive: bool) -> None:
        sim.now += 64_000_000
        t = Time(sec=sim.now // 10**9, nanosec=sim.now % 10**9)
        clock.publish(Clock(clock=t))
        if avoid_alive:
            avoid.publish(suggestion.make(t, 0.0, 0.0))
            sim.last_avoid = sim.now

    def phase(avoid_alive: bool, done) -> int:
        """Advance sim time one frame every few spins (so that nothing queues up) until
        done(); returns the sim time then."""
        spins = itertools.count()

        def step():
            if next(spins) % 4 == 0:
                frame(avoid_alive)
        wait_until(done, timeout=10.0, action=step)
        return sim.now

    phase(True, lambda: cmds and cmds[-1].linear.x > 0.1)
    stopped_at = phase(False, lambda: cmds[-1].linear.x == 0.0)
    assert stopped_at - sim.last_avoid > 0.5e9              # only after the timeout
    assert cmds[-1].angular.z == 0.0
    phase(True, lambda: cmds[-1].linear.x > 0.1)
    n = len(cmds)
    phase(True, lambda: len(cmds) >= n + 5)
    assert all(c.linear.x > 0.1 for c in cmds[n:])
    log = capfd.readouterr().err
    assert log.count("stopping the robot") == 1 and log.count("the avoidance layer is back") == 1


def test_watchdog_on_sim_time_checks_at_the_ticks_at_most_every_watchdog_period(add_node, wait_until):
    """/clock ticking every 1 ms of sim time with no avoidance layer: the stop comes after
    avoid_timeout (0.5 s) and is repeated every watchdog_period (0.05 s) of sim time, not at
    every tick."""
    arbiter(add_node)
    probe = add_node("probe")
    clock = probe.create_publisher(Clock, "/clock", qos.CLOCK)
    sim = SimpleNamespace(now=0)                              # ns
    stops = []                                                # sim time of each stop command
    probe.create_subscription(Twist, "cmd_vel", lambda m: stops.append(sim.now), qos.RELIABLE)

    def tick() -> None:
        sim.now += 1_000_000
        clock.publish(Clock(clock=Time(sec=sim.now // 10**9, nanosec=sim.now % 10**9)))
    wait_until(lambda: sim.now >= 1_000_000_000, timeout=30.0, action=tick)
    wait_until(lambda: True)
    assert stops and stops[0] > 0.5e9
    assert 8 <= len(stops) <= 11, stops                       # (1.0 - 0.5) s / 0.05 s, not 500


def test_watchdog_on_wall_time_is_a_timer(add_node, wait_until):
    """use_sim_time false: the watchdog is an ordinary timer on wall time (no /clock at all):
    the robot drives while avoidance suggestions come, and stops 0.2 s after the last."""
    add_node(ArbiterNode, parameter_overrides=[Parameter("wander_layer", value=False),
                                              Parameter("avoid_timeout", value=0.2)])
    probe = add_node("probe")
    avoid = probe.create_publisher(JointState, "avoid/wheels", qos.RELIABLE)
    cmds = []                                                 # (wall time, linear.x) of each command
    probe.create_subscription(Twist, "cmd_vel", lambda m: cmds.append((time.monotonic(), m.linear.x)),
                              qos.RELIABLE)
    sent = SimpleNamespace(frame=0, at=0.0)                   # the last suggestion: its frame, wall time

    def suggest() -> None:
        sent.frame += 1
        ns = sent.frame * 64_000_000
        avoid.publish(suggestion.make(Time(sec=ns // 10**9, nanosec=ns % 10**9), 0.0, 0.0))
        sent.at = time.monotonic()
    wait_until(lambda: cmds and cmds[-1][1] > 0.1, timeout=10.0, action=suggest)
    wait_until(lambda: cmds[-1][1] == 0.0, timeout=10.0)
    assert cmds[-1][0] - sent.at > 0.2


def test_arbiter_ignores_malformed_suggestions(add_node, spin_until):
    arbiter(add_node)
    probe = add_node("probe")
    avoid = probe.create_publisher(JointState, "avoid/wheels", qos.RELIABLE)
    out = first(probe, Twist, "cmd_vel")

    frames = itertools.count(1)

    def send():
        bad = JointState()
        bad.header.stamp = Time(sec=1)
        bad.name = ["left"]
        bad.velocity = [1.0, 2.0]
        avoid.publish(bad)
        avoid.publish(suggestion.make(Time(sec=2), float("nan"), 0.0))
        # good ones, frame after frame (no seek layer here)
        avoid.publish(suggestion.make(Time(sec=3, nanosec=next(frames) * 64_000_000), -0.3, 1.0))
    [cmd] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, send))
    assert cmd.angular.z > 0                                # the good one: turn left


def test_seek_node_takes_a_new_target_colour_at_run_time(add_node, spin_until):
    node = add_node(SeekNode)
    probe = add_node("probe")
    pub = probe.create_publisher(Image, "camera/image_raw", qos.RELIABLE)
    net = serialize.load(packaged("seek"))
    row = [0, 0, 0, 0, 1]                                  # a green block on the right

    def answer(sec):
        out = first(probe, JointState, "seek/wheels", where=lambda m: m.header.stamp.sec == sec)
        [msg] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, lambda: send_image(pub, Time(sec=sec), row)))
        return suggestion.read(msg)
    assert answer(7) == pytest.approx(tuple(net.run(np.array(row, dtype=float))))
    [bad] = node.set_parameters([Parameter("target_color", value="white")])
    assert not bad.successful and "target_color" in bad.reason
    [ok] = node.set_parameters([Parameter("target_color", value="red")])
    assert ok.successful and node.get_parameter("target_color").value == "red"
    assert answer(8) == pytest.approx(tuple(net.run(np.zeros(5))))      # green is no target any more


def test_the_arbiters_weights_change_at_run_time_from_the_next_frame(add_node, spin_until):
    node = arbiter(add_node)
    probe = add_node("probe")
    avoid = probe.create_publisher(JointState, "avoid/wheels", qos.RELIABLE)
    seek = probe.create_publisher(JointState, "seek/wheels", qos.RELIABLE)

    def command(sec: int):
        t = Time(sec=sec)
        out = first(probe, Twist, "cmd_vel")

        def send():
            seek.publish(suggestion.make(t, 1.0, 0.3))
            avoid.publish(suggestion.make(t, 0.2, 0.0))
        [cmd] = spin_until(out, timeout=10.0, on_tick=repeat_until(out, send))
        return cmd.linear.x, cmd.angular.z
    assert command(5) == pytest.approx(Fusion(seek_weight=0.1).twist((0.2, 0.0), (1.0, 0.3)))
    assert node.set_parameters([Parameter("seek_weight", value=0.6), Parameter("bias", value=0.0)])[0].successful
    assert command(6) == pytest.approx(Fusion(seek_weight=0.6, bias=0.0).twist((0.2, 0.0), (1.0, 0.3)))
