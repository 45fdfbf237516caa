"""`python -m epuck_tools.graph` against a running system: the ros2 commands' answers."""
from __future__ import annotations

import re
import subprocess
import sys

import pytest
import yaml

from launch_helpers import Launched


def inspect(*args: str, timeout: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "epuck_tools.graph", *args], capture_output=True,
                          text=True, timeout=timeout)


def inspect_all(*commands: tuple[str, ...], timeout: float = 60.0) -> list[subprocess.CompletedProcess]:
    """Several commands run side by side; their results in order."""
    procs = [subprocess.Popen([sys.executable, "-m", "epuck_tools.graph", *args], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for args in commands]
    out = []
    for args, proc in zip(commands, procs):
        stdout, stderr = proc.communicate(timeout=timeout)
        out.append(subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr))
    return out


@pytest.fixture(scope="module")
def running():
    run = Launched("--rtf", "1.0", "--duration", "120")
    try:
        run.wait_for("every node is up", timeout=60)
        yield run
    finally:
        run.stop()
        run.kill()


SYSTEM_NODES = ["/arbiter_node", "/avoid_node", "/epuck_run_monitor", "/epuck_sim", "/seek_node", "/wander_node"]


def test_nodes_topics_info_echo_and_hz(running):
    # Without a daemon a listing is as complete as discovery got within its wait (as with
    # `ros2 node list --no-daemon`): on a loaded machine one more try may be needed.
    for _ in range(3):
        nodes = inspect("nodes")
        assert nodes.returncode == 0
        if nodes.stdout.split() == SYSTEM_NODES:
            break
    assert nodes.stdout.split() == SYSTEM_NODES

    # the other commands at once: each mostly waits for discovery to settle
    topics, info, echo = inspect_all(("topics", "-t"), ("info", "/arbiter_node"), ("echo", "/avoid/wheels", "--once"))
    topics = topics.stdout.splitlines()
    assert "/ps0 [sensor_msgs/msg/Range]" in topics and "/cmd_vel [geometry_msgs/msg/Twist]" in topics
    assert topics == sorted(topics)

    info = info.stdout
    subs, pubs = info.split("  Publishers:")
    assert "/avoid/wheels: sensor_msgs/msg/JointState" in subs and "/seek/wheels: sensor_msgs/msg/JointState" in subs
    assert "/wander/wheels: sensor_msgs/msg/JointState" in subs
    assert "/cmd_vel: geometry_msgs/msg/Twist" in pubs.split("  Service Servers:")[0]

    assert echo.returncode == 0 and echo.stdout.rstrip().endswith("---")
    msg = yaml.safe_load(echo.stdout.rstrip()[:-3])
    assert msg["name"] == ["left_wheel_joint", "right_wheel_joint", "caution", "caution_out_of_view"]
    assert len(msg["velocity"]) == 4 and 0.0 <= msg["velocity"][3] <= msg["velocity"][2] <= 1.0
    assert set(msg["header"]["stamp"]) == {"sec", "nanosec"}

    hz = inspect("hz", "/clock", "--duration", "3")
    rates = [float(x) for x in re.findall(r"average rate: ([\d.]+)", hz.stdout)]
    assert rates and 12.0 < rates[-1] < 19.0                # 15.6 Hz at real time
    assert re.search(r"\tmin: [\d.]+s max: [\d.]+s std dev: [\d.]+s window: \d+", hz.stdout)


def test_an_unknown_topic_or_node_is_one_line_and_exit_2(running):
    for args, words in ((("echo", "/no/such/topic", "--once"), "not being published"),
                        (("info", "/no_such_node"), "not in the graph")):
        r = inspect("--wait", "2", *args)
        assert r.returncode == 2 and r.stderr.strip().splitlines() == [r.stderr.strip()]
        assert words in r.stderr and "Traceback" not in r.stderr
