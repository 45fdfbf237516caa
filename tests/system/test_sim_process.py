"""The simulator node in-process on the harness's executor."""
import os
import signal
import subprocess
import sys
import time

import pytest


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_process_starts_and_stops_cleanly_on_ctrl_c(sig):
    env = dict(os.environ)
    proc = subprocess.Popen([sys.executable, "-m", "epuck_sim_node", "--ros-args", "-p", "real_time_factor:=2.0"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    try:
        deadline = time.monotonic() + 20
        line = ""
        while "real-time factor" not in line and time.monotonic() < deadline:
            line = proc.stdout.readline()
        assert "real-time factor 2.0" in line
        proc.send_signal(sig)
        out, _ = proc.communicate(timeout=20)
    finally:
        proc.kill() if proc.poll() is None else None
    assert proc.returncode == 0, out
    assert "Traceback" not in out


def test_bad_world_file_is_one_line_and_exit_2(tmp_path):
    bad = tmp_path / "w.yml"
    bad.write_text("blocks:\n  - {pose: [0, 0], color: grean}\n")
    r = subprocess.run([sys.executable, "-m", "epuck_sim_node", "--ros-args", "-p", f"world:={bad}"],
                       capture_output=True, text=True, timeout=30)
    assert r.returncode == 2
    assert r.stderr.strip() == (f"error: {bad}:2: blocks.0.color: unknown colour 'grean' (did you mean 'green'?); "
                                f"give a name or [r, g, b] in 0..1")
