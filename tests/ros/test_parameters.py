"""What `ros2 param` shows and does on each node: every parameter described, bounded where it
has bounds, read-only where it is read at start; a node's own dump loaded back through the
services `ros2 param load` calls succeeds; a read-only one set to another value is refused
with the reason."""
from __future__ import annotations

import pytest
import yaml
from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient

from arbiter_node.arbiter_node import ArbiterNode
from avoid_node.avoid_node import AvoidNode
from epuck_sim_node.sim_node import EpuckSimNode
from seek_node.seek_node import SeekNode
from wander_node.wander_node import WanderNode

NODES = {
    "epuck_sim": (EpuckSimNode, [Parameter("real_time_factor", value=0.0), Parameter("free_run", value=True)]),
    "avoid_node": (AvoidNode, []),
    "seek_node": (SeekNode, []),
    "wander_node": (WanderNode, []),
    "arbiter_node": (ArbiterNode, []),
}
RCLPY_OWN = {"use_sim_time", "start_type_description_service"}
# what takes effect at run time (the rest shapes topics, timers or the loaded networks)
LIVE = {"epuck_sim": {"seed", "world", "topdown_period"}, "avoid_node": {"threshold"},
        "seek_node": {"target_color", "threshold"}, "wander_node": {"target_color", "threshold", "ir_threshold"},
        "arbiter_node": {"seek_weight", "bias", "max_wheel_speed", "quiet", "wander_weight", "avoid_timeout",
                         "seek_timeout", "wander_timeout", "inhibit_limit", "reflex", "reflex_hold",
                         "reflex_turn", "reflex_spot"}}


def client_of(add_node, name):
    cls, overrides = NODES[name]
    node = add_node(cls, parameter_overrides=overrides)
    return node, AsyncParameterClient(add_node("probe"), name)


@pytest.mark.parametrize("name", NODES)
def test_a_nodes_own_dump_loads_back(add_node, spin_until, tmp_path, name):
    """As `ros2 param dump NODE > f.yaml; ros2 param load NODE f.yaml`: every parameter is
    set again to the value it has, read-only ones included, and each set succeeds."""
    node, client = client_of(add_node, name)
    assert spin_until(_ready(client), timeout=10)
    names = spin_until(client.list_parameters()).result.names
    values = spin_until(client.get_parameters(names)).values
    dump = tmp_path / "dump.yaml"
    dump.write_text(yaml.safe_dump({f"/{name}": {"ros__parameters": {
        n: parameter_value_to_python(v) for n, v in zip(names, values)}}}))
    results = spin_until(client.load_parameter_file(str(dump)), timeout=10).results
    assert len(results) == len(names) and all(r.successful for r in results), \
        [(n, r.reason) for n, r in zip(names, results) if not r.successful]


@pytest.mark.parametrize("name", NODES)
def test_every_parameter_is_described_bounded_and_read_only_when_read_at_start(add_node, spin_until, name):
    node, client = client_of(add_node, name)
    assert spin_until(_ready(client), timeout=10)
    names = [n for n in spin_until(client.list_parameters()).result.names if n not in RCLPY_OWN]
    described = spin_until(client.describe_parameters(names)).descriptors
    assert names and all(d.description for d in described)
    assert {d.name for d in described if not d.read_only} == LIVE[name]
    numbers = [d for d in described if d.type in (ParameterType.PARAMETER_DOUBLE, ParameterType.PARAMETER_INTEGER)]
    assert numbers and all(d.floating_point_range or d.integer_range for d in numbers), \
        [d.name for d in numbers if not (d.floating_point_range or d.integer_range)]


def test_a_read_only_parameter_set_to_another_value_is_refused_with_the_reason(add_node, spin_until):
    node, client = client_of(add_node, "arbiter_node")
    assert spin_until(_ready(client), timeout=10)
    [same, other] = spin_until(client.set_parameters([Parameter("watchdog_period", value=node.get_parameter(
        "watchdog_period").value), Parameter("wander_layer", value=False)])).results
    assert same.successful
    assert not other.successful and "read at start" in other.reason and node.get_parameter("wander_layer").value


def test_a_live_parameter_out_of_its_bounds_is_refused_and_the_old_value_kept(add_node, spin_until):
    node, client = client_of(add_node, "arbiter_node")
    assert spin_until(_ready(client), timeout=10)
    [bad] = spin_until(client.set_parameters([Parameter("seek_weight", value=-1.0)])).results
    assert not bad.successful and "seek_weight out of range" in bad.reason        # rclpy checks the bounds
    assert node.get_parameter("seek_weight").value == node.arbiter.config.fusion.seek_weight == 0.6


def test_the_simulator_is_the_clock_whatever_use_sim_time_says(add_node, spin_until, capfd):
    node = add_node(EpuckSimNode, parameter_overrides=[*NODES["epuck_sim"][1], Parameter("use_sim_time", value=True)])
    assert node.get_parameter("use_sim_time").value is False
    assert "use_sim_time: true ignored: this node is the clock" in capfd.readouterr().err
    client = AsyncParameterClient(add_node("probe"), "epuck_sim")
    assert spin_until(_ready(client), timeout=10)
    [refused] = spin_until(client.set_parameters([Parameter("use_sim_time", value=True)])).results
    assert not refused.successful and "this node is the clock" in refused.reason


def _ready(client):
    from rclpy.task import Future
    done = Future()

    def poll():
        if client.services_are_ready() and not done.done():
            done.set_result(True)
    client.node.create_timer(0.05, poll)
    return done


def test_a_colour_threshold_set_at_run_time_is_checked_against_the_colour_sought(add_node, spin_until):
    node, client = client_of(add_node, "seek_node")
    assert spin_until(_ready(client), timeout=10)
    [ok, too_high] = spin_until(client.set_parameters([Parameter("threshold", value=120.0),
                                                       Parameter("threshold", value=255.0)])).results  # green: V at most 255
    assert ok.successful and not too_high.successful and "never be in view" in too_high.reason
    assert node.layer.threshold == node.get_parameter("threshold").value == 120.0
