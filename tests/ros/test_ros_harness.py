"""The harness itself: a message really goes through DDS, in-process, on one executor."""
import os

from rclpy.task import Future
from std_msgs.msg import String


def test_environment_keeps_dds_local():
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert 0 < int(os.environ["ROS_DOMAIN_ID"]) <= 232


def test_each_fresh_domain_is_new_and_not_the_tests_own():
    from epuck_common.ros_env import domain_pool, fresh_domain, private_domain
    pool = domain_pool()
    domains = [fresh_domain() for _ in range(len(pool) - 1)]
    assert len(set(domains)) == len(pool) - 1 and private_domain() not in domains
    assert all(int(d) in pool for d in domains) and all(0 < int(d) <= 232 for d in domains)


def test_publish_and_receive_in_process(add_node, spin_until):
    talker = add_node("talker")
    listener = add_node("listener")
    got = Future()
    listener.create_subscription(String, "chatter", lambda m: got.done() or got.set_result(m.data), 10)
    pub = talker.create_publisher(String, "chatter", 10)

    def publish():
        msg = String()
        msg.data = "hello e-puck"
        pub.publish(msg)

    assert spin_until(got, timeout=10.0, on_tick=publish) == "hello e-puck"


def test_nodes_live_on_the_tests_own_context(ros_context, add_node):
    from rclpy.utilities import get_default_context

    node = add_node("probe")
    assert node.context is ros_context
    assert ros_context is not get_default_context()
    assert ros_context.ok()
