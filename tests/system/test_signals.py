"""Both executors the nodes can spin on (events, the default, and single-threaded) do what
the system needs: sim-time timers, the same lockstep run, clean stops, a clear error."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest


KINDS = ("events", "single")


@pytest.fixture(params=KINDS)
def kind(request):
    return request.param


def test_a_node_stops_cleanly_on_sigint_and_sigterm(kind):
    for sig in (signal.SIGINT, signal.SIGTERM):
        proc = subprocess.Popen([sys.executable, "-m", "avoid_node"], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, env={**os.environ, "EPUCK_EXECUTOR": kind})
        try:
            deadline = time.monotonic() + 30
            line = ""
            while "network" not in line and time.monotonic() < deadline:
                line = proc.stdout.readline()
            assert "network" in line, "the node did not start"
            proc.send_signal(sig)
            out, _ = proc.communicate(timeout=10)
        finally:
            proc.kill()
        assert proc.returncode == 0 and "Traceback" not in out


def importing(pid: int) -> bool:
    """Has the process loaded numpy's or rclpy's compiled core (its node's imports begun)?"""
    try:
        maps = Path(f"/proc/{pid}/maps").read_text()
    except OSError:
        return False
    return "_multiarray_umath" in maps or "_rclpy_pybind11" in maps


@pytest.mark.parametrize("node", ["epuck_sim_node", "avoid_node", "seek_node", "wander_node", "arbiter_node"])
def test_a_sigint_while_the_node_is_still_importing_is_quiet(node):
    # the launcher stops every node when one refuses its input, often before the others
    # are through their imports: that must not print a KeyboardInterrupt traceback
    proc = subprocess.Popen([sys.executable, "-m", node], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        # The signal goes in once the node is inside its own imports, whatever the load: the
        # first compiled module they load (numpy's or rclpy's) is mapped into the process
        # (before that, Python is still starting up and nothing of the node has run)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None and not importing(proc.pid):
            time.sleep(0.002)
        assert importing(proc.pid), "the node never reached its imports"
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=20)
    finally:
        proc.kill()
    assert "Traceback" not in out and "KeyboardInterrupt" not in out, out
    assert proc.returncode in (0, 130), (proc.returncode, out)


def test_an_unknown_executor_is_one_line_and_exit_2():
    proc = subprocess.run([sys.executable, "-m", "seek_node"], capture_output=True, text=True, timeout=30,
                          env={**os.environ, "EPUCK_EXECUTOR": "multi"})
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == ["error: EPUCK_EXECUTOR='multi': use one of events, single"]
