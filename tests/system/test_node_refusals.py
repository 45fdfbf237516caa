"""avoid_node, seek_node and arbiter_node in-process on the harness's executor."""
import subprocess
import sys

import pytest

from epuck_control.networks import packaged


@pytest.mark.parametrize("module,network,words", [
    ("avoid_node", "missing.net.yml", "no such file"),
    ("avoid_node", packaged("seek"), ":6: layers.input.size: the network is 5-in 2-out, the avoidance layer needs 6 inputs"),
    ("seek_node", packaged("avoidance"), "the network is 6-in 2-out, the seek layer needs 5 inputs"),
    ("seek_node", "CORRUPT", "invalid YAML"),
])
def test_bad_network_file_stops_the_node_with_one_line(tmp_path, module, network, words):
    if network == "CORRUPT":
        network = tmp_path / "bad.net.yml"
        network.write_text("format: ann_core-network\nversion: 1\nlayers: [unclosed\n")
    r = subprocess.run([sys.executable, "-m", module, "--ros-args", "-p", f"network:={network}"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and words in lines[0], r.stderr
    assert str(network) in lines[0]


def test_bad_target_colour_stops_seek_node(tmp_path):
    r = subprocess.run([sys.executable, "-m", "seek_node", "--ros-args", "-p", "target_color:=white"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.strip().startswith("error: seek_node parameters: target_color: ")
