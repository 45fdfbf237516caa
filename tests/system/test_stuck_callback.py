"""Faults at run time, one by one: narrow images, huge suggestions, a reset, a node stuck
in a callback."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time


STUCK_NODE = """
import time
from rclpy.node import Node
from epuck_common.node_main import run_node

class Stuck(Node):
    def __init__(self):
        super().__init__("stuck")
        self.create_timer(0.05, self.work)

    def work(self):
        print("working", flush=True)
        time.sleep(60)            # a callback that does not come back

raise SystemExit(run_node(Stuck))
"""


def test_a_node_stuck_in_a_callback_still_stops_on_a_signal():
    for sig in (signal.SIGINT, signal.SIGTERM):
        proc = subprocess.Popen([sys.executable, "-c", STUCK_NODE], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=dict(os.environ))
        try:
            assert proc.stdout.readline().strip() == "working"
            t0 = time.monotonic()
            proc.send_signal(sig)
            _, err = proc.communicate(timeout=15)
            took = time.monotonic() - t0
        finally:
            proc.kill()
        assert proc.returncode == 1 and took < 6.0, (proc.returncode, took)
        assert err.strip().splitlines() == ["error: still busy in a callback 3 s after the signal: exiting"]
