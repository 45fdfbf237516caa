"""Probes shared by the tests that run nodes on the harness's executor: a future for the
first messages on a topic, publishers of the eight ranges and a frame of them, an action
repeated until a future is done, an arbiter of the report's two layers."""
from __future__ import annotations

import itertools

import yaml

from builtin_interfaces.msg import Time
from rclpy.parameter import Parameter
from rclpy.task import Future
from sensor_msgs.msg import Range

from arbiter_node.arbiter_node import ArbiterNode
from paths import package_dir
from epuck_common import epuck, qos


def first(node, msg_type, topic, n=1, qos_profile=qos.RELIABLE, where=lambda m: True):
    fut, got = Future(), []

    def cb(msg):
        if not fut.done() and where(msg):
            got.append(msg)
            if len(got) >= n:
                fut.set_result(list(got))
    node.create_subscription(msg_type, topic, cb, qos_profile)
    return fut


def ranges(probe):
    return {name: probe.create_publisher(Range, name, qos.RELIABLE) for name in epuck.IR_NAMES}


def send_frame(pubs, t: Time, row, skip=()):
    for name, bit in zip(epuck.FRONT_SIX, row):
        if name in skip:
            continue
        msg = Range()
        msg.header.stamp = t
        msg.header.frame_id = name
        msg.radiation_type = Range.INFRARED
        msg.range = 0.03 if bit else float("inf")
        pubs[name].publish(msg)


def repeat_until(fut, action, every: int = 4):
    """on_tick for spin_until: act again every few ticks until the future is done (discovery
    takes a moment).  Spinning several times per action lets the executor take every message
    of a burst before the next, so that keep-last queues never drop one kind of message."""
    ticks = itertools.count()

    def tick():
        if next(ticks) % every == 0 and not fut.done():
            action()
    return tick


def report_rule_values(node: str) -> dict:
    """What epuck_bringup's config/report_rule.yaml sets for `node`: the report's controller
    (the nodes' own defaults are the full controller's)."""
    doc = yaml.safe_load((package_dir("epuck_bringup").parent / "config" / "report_rule.yaml").read_text())
    return dict(doc[f"/**/{node}"]["ros__parameters"])


def report_rule(node: str) -> list[Parameter]:
    return [Parameter(k, value=v) for k, v in report_rule_values(node).items()]


def arbiter(add_node, **params):
    """An arbiter of the report's rule and two layers, unless `params` say otherwise (the
    wander layer's pairing: test_wander.py)."""
    params = {**report_rule_values("arbiter_node"), **params}
    over = [Parameter("use_sim_time", value=True)] + [Parameter(k, value=v) for k, v in params.items()]
    return add_node(ArbiterNode, parameter_overrides=over)
