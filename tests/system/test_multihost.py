"""One system over two hosts: network namespaces joined by a veth pair (root only)."""
from __future__ import annotations

import json
import subprocess

import pytest

from epuck_bringup import multihost

pytestmark = pytest.mark.skipif(multihost.available() is not None,
                                reason=f"the multi-host run {multihost.available()}")


def namespaces() -> set[str]:
    return set(subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout.split())


def test_the_two_hosts_reach_each_other_only_over_their_link():
    with multihost.two_hosts("t1") as (a, b):
        assert {a, b} <= {line.split()[0] for line in subprocess.run(["ip", "netns", "list"], capture_output=True,
                                                                     text=True).stdout.splitlines()}
        routes = json.loads(subprocess.run(["ip", "-n", a, "-j", "route"], capture_output=True, text=True).stdout)
        assert all(r["dst"] != "default" for r in routes)                       # no way out
        links = json.loads(subprocess.run(["ip", "-n", a, "-j", "link"], capture_output=True, text=True).stdout)
        assert sorted(link["ifname"] for link in links) == ["epat1", "lo"]   # nothing else, nothing bridged
    assert not {a, b} & namespaces()


def test_the_namespaces_are_removed_when_the_run_fails(tmp_path):
    code, log, _ = multihost.run_split(["--world", str(tmp_path / "no-such-world.yml"), "--duration", "1"],
                                       tmp_path / "r", "t2", "77", timeout=60)
    assert code == 2 and "no such file" in log
    assert not {"epuck_a_t2", "epuck_b_t2"} & namespaces()


def test_the_lockstep_run_over_two_hosts_is_the_one_host_run_byte_for_byte(tmp_path):
    ok, line = multihost.compare_with_one_host(["--rtf", "0", "--seed", "3", "--duration", "8"], tmp_path)
    assert ok, line
    one = json.loads((tmp_path / "one_host" / "trajectory.json").read_text())
    assert len(one["rows"]) == 126 and one["rows"][-1][0] == pytest.approx(8.0)   # 0 .. 8 s in 64 ms frames
    assert "MB sent from the simulator's host over the link" in line
