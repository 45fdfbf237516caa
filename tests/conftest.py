"""Test harness.

ROS: DDS traffic must stay on this machine, so discovery is limited to localhost and the
tests use a private domain id.  Both are set here, at import time, before any test module
imports rclpy.  Each test that needs ROS gets a fresh rclpy Context, one executor for all
its nodes, and teardown in reverse order (nodes, executor, context).
"""
from __future__ import annotations

import os

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
# Test processes side by side (pytest -n N) draw their domains from ranges of their own.
if "PYTEST_XDIST_WORKER" in os.environ:
    _worker = int(os.environ["PYTEST_XDIST_WORKER"].removeprefix("gw"))
    _size = 100 // int(os.environ["PYTEST_XDIST_WORKER_COUNT"])
    os.environ["EPUCK_DOMAINS"] = f"{100 + _worker * _size}-{100 + (_worker + 1) * _size - 1}"
# A private domain per test run (0..232 is valid for Fast DDS; keep clear of 0, the default).
from epuck_common.ros_env import private_domain  # noqa: E402

os.environ["ROS_DOMAIN_ID"] = private_domain()

from typing import Callable  # noqa: E402

import pytest  # noqa: E402


@pytest.fixture
def ros_context():
    """A fresh rclpy context per test."""
    from epuck_bringup.inprocess import session
    with session() as ctx:
        yield ctx


@pytest.fixture
def executor(ros_context):
    """The executor the nodes run on (EventsExecutor unless EPUCK_EXECUTOR=single)."""
    from epuck_common.node_main import make_executor

    ex = make_executor(ros_context)
    try:
        yield ex
    finally:
        ex.shutdown()


@pytest.fixture
def add_node(ros_context, executor):
    """add_node(NodeClass, **kwargs) or add_node('name'): a node on the test's context and
    executor, destroyed in reverse order of creation at teardown."""
    from rclpy.node import Node

    nodes = []

    def add(node_cls=None, /, **kwargs):
        if isinstance(node_cls, str):
            node = Node(node_cls, context=ros_context, **kwargs)
        else:
            node = node_cls(context=ros_context, **kwargs)
        executor.add_node(node)
        nodes.append(node)
        return node

    try:
        yield add
    finally:
        for node in reversed(nodes):
            executor.remove_node(node)
            node.destroy_node()


@pytest.fixture
def spin_until(executor):
    """spin_until(future, timeout=5.0): spin the executor until the future is done;
    returns its result, fails the test on timeout."""
    def spin(future, timeout: float = 5.0, on_tick: Callable[[], None] | None = None):
        import time
        deadline = time.monotonic() + timeout
        while not future.done() and time.monotonic() < deadline:
            if on_tick is not None:
                on_tick()
            executor.spin_once(timeout_sec=0.05)
        assert future.done(), f"no result within {timeout} s"
        return future.result()
    return spin


@pytest.fixture
def wait_until(executor):
    """wait_until(condition, timeout=5.0, action=None): spin the executor until condition()
    is true (calling action() before each spin, e.g. to publish); returns condition()'s
    value, fails the test on timeout."""
    def wait(condition: Callable[[], object], timeout: float = 5.0, action: Callable[[], None] | None = None):
        import time
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            value = condition()
            if value:
                return value
            if action is not None:
                action()
            executor.spin_once(timeout_sec=0.05)
        value = condition()
        assert value, f"not within {timeout} s"
        return value
    return wait

