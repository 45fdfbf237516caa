"""Both executors the nodes can spin on (events, the default, and single-threaded) do what
the system needs: sim-time timers, the same lockstep run, clean stops, a clear error."""
import time

import pytest
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Twist
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock

from arbiter_node.arbiter_node import ArbiterNode
from epuck_bringup.inprocess import run_ros
from epuck_common import qos
from epuck_common.node_main import make_executor

KINDS = ("events", "single")


def tick_until(ex, clock, done, timeout: float = 15.0) -> int | None:
    """Publish a frame's /clock tick (64 ms) after another, spinning in between, until
    done(); the sim time (ns) at which it was, None on timeout."""
    now = 0
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        now += 64_000_000
        clock.publish(Clock(clock=Time(sec=now // 10**9, nanosec=now % 10**9)))
        for _ in range(3):
            ex.spin_once(timeout_sec=0.01)
        if done():
            return now
    return None


@pytest.fixture(params=KINDS)
def kind(request):
    return request.param


def test_sim_time_timers_follow_the_published_clock(ros_context, kind):
    """The arbiter's watchdog runs on sim time: with /clock advancing and no avoidance
    layer it must fire (and command a stop) after 0.5 s of sim time."""
    ex = make_executor(ros_context, kind)
    node = ArbiterNode(context=ros_context, parameter_overrides=[Parameter("use_sim_time", value=True)])
    probe = Node("probe", context=ros_context)
    ex.add_node(node)
    ex.add_node(probe)
    try:
        clock = probe.create_publisher(Clock, "/clock", qos.CLOCK)
        stops = []
        probe.create_subscription(Twist, "cmd_vel", stops.append, qos.RELIABLE)
        fired_at = tick_until(ex, clock, lambda: bool(stops))
        assert fired_at is not None, "the sim-time watchdog never fired"
        assert fired_at > 0.5e9                           # not before 0.5 s of sim time
        assert stops[-1].linear.x == 0.0 and stops[-1].angular.z == 0.0
    finally:
        for n in (probe, node):
            ex.remove_node(n)
            n.destroy_node()
        ex.shutdown()


def test_nodes_sharing_one_clock_subscription_keep_sim_time_and_its_timers(ros_context, kind):
    """share_clock (the in-process runner's): one /clock subscription for every node on sim
    time; each node still reads the published tick, keeps use_sim_time true, and the
    arbiter's sim-time watchdog still fires after 0.5 s of it; a node on wall time is left
    alone.  detach_node() removes the shared subscription."""
    from epuck_bringup.inprocess import share_clock
    ex = make_executor(ros_context, kind)
    sim_time = [Parameter("use_sim_time", value=True)]
    arbiter = ArbiterNode(context=ros_context, parameter_overrides=sim_time)
    other = Node("other_layer", context=ros_context, parameter_overrides=sim_time)
    probe = Node("probe", context=ros_context)                 # wall time
    nodes = (arbiter, other, probe)
    for n in nodes:
        ex.add_node(n)

    def clock_subscriptions():
        return sum(s.topic_name == "/clock" for n in nodes for s in n.subscriptions)
    try:
        assert clock_subscriptions() == 2
        shared = share_clock(list(nodes))
        assert clock_subscriptions() == 1
        assert all(n.get_parameter("use_sim_time").value for n in (arbiter, other))
        clock = probe.create_publisher(Clock, "/clock", qos.CLOCK)
        stops = []
        probe.create_subscription(Twist, "cmd_vel", stops.append, qos.RELIABLE)
        fired_at = tick_until(ex, clock, lambda: bool(stops))
        assert fired_at is not None and fired_at > 0.5e9, "the sim-time watchdog on the shared clock"
        assert arbiter.get_clock().now().nanoseconds == other.get_clock().now().nanoseconds == fired_at
        assert probe.get_clock().now().nanoseconds > 10**18             # still wall time (ns since 1970)
        shared.detach_node()
        assert clock_subscriptions() == 0
    finally:
        for n in reversed(nodes):
            ex.remove_node(n)
            n.destroy_node()
        ex.shutdown()


def test_an_in_process_system_takes_the_clock_once_and_every_node_reads_it(ros_context, executor):
    from epuck_bringup.inprocess import Runner
    runner = Runner(ros_context, executor=executor)
    try:
        runner.run(None, 0, budget_s=3.0, until_target=False)
        layers = runner.nodes[:-1]
        assert [n.get_name() for n in layers] == ["arbiter_node", "wander_node", "seek_node", "avoid_node"]
        assert sum(s.topic_name == "/clock" for n in runner.nodes for s in n.subscriptions) == 1
        for n in layers:
            assert n.get_parameter("use_sim_time").value
            assert n.get_clock().now().nanoseconds == runner.sim.world.time_ns, n.get_name()
    finally:
        runner.close()


def test_both_executors_give_the_same_lockstep_run(ros_context):
    runs = {}
    for k in KINDS:
        ex = make_executor(ros_context, k)
        try:
            runs[k] = run_ros(None, seed=1, budget_s=6.0, until_target=False, context=ros_context, executor=ex)
        finally:
            ex.shutdown()
    assert len(runs["events"].trajectory) == round(6.0 / 0.064) + 1
    assert runs["events"].trajectory == runs["single"].trajectory
