"""`python -m epuck_bringup.multihost` (`make multihost`, needs root): the system spread
over two hosts, checked against one host.

The two "hosts" are two network namespaces made for the run and joined only by a veth
pair (10.63.0.1/24 and 10.63.0.2/24; no route to any real interface, nothing bridged).
The simulator runs in one, the controller nodes in the other, each half started by
its own launcher (`--nodes`), with `ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET` so that DDS
discovers across the link (multicast on the veth only).  The lockstep run is then compared
with the same run on one host: the trajectories must be equal byte for byte.  The
namespaces are removed afterwards, also when the run fails.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from epuck_bringup.system import SYSTEM
from epuck_common.ros_env import fresh_domain

SUBNET = "10.63.0"
def _controllers() -> str:
    return ",".join(spec.name for spec in SYSTEM if spec.per_robot)


CONTROLLERS = _controllers()          # every node but the simulator


def available() -> str | None:
    """Why the multi-host run cannot happen here, or None."""
    if os.geteuid() != 0:
        return "needs root (it creates network namespaces)"
    if shutil.which("ip") is None:
        return "needs the ip command (iproute2)"
    return None


def _ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, text=True)


@contextlib.contextmanager
def two_hosts(tag: str):
    """Two network namespaces joined by one veth pair; yields their names; always removed."""
    a, b = f"epuck_a_{tag}", f"epuck_b_{tag}"
    va, vb = f"epa{tag}"[:15], f"epb{tag}"[:15]
    made = []
    try:
        for ns in (a, b):
            _ip("netns", "add", ns)
            made.append(ns)
        _ip("link", "add", va, "netns", a, "type", "veth", "peer", "name", vb, "netns", b)
        for ns, dev, host in ((a, va, 1), (b, vb, 2)):
            _ip("-n", ns, "addr", "add", f"{SUBNET}.{host}/24", "dev", dev)
            _ip("-n", ns, "link", "set", dev, "up")
            _ip("-n", ns, "link", "set", "lo", "up")
            _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", dev)      # DDS discovery multicast
        yield a, b
    finally:
        for ns in made:                     # deleting a namespace deletes its end of the veth too
            subprocess.run(["ip", "netns", "del", ns], capture_output=True)


def launcher(args: list[str], domain: str, netns: str | None = None, discovery: str = "LOCALHOST"):
    env = dict(os.environ, ROS_DOMAIN_ID=domain, ROS_AUTOMATIC_DISCOVERY_RANGE=discovery, PYTHONUNBUFFERED="1")
    if netns:
        # Fast DDS would carry the data through shared memory between processes of one
        # machine, namespaces or not: UDP only, so that every message crosses the link as
        # it would between two hosts
        env["FASTDDS_BUILTIN_TRANSPORTS"] = "UDPv4"
    prefix = ["ip", "netns", "exec", netns] if netns else []
    return subprocess.Popen(prefix + [sys.executable, "-m", "epuck_bringup", *args], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def link_bytes(netns: str) -> int:
    """Bytes sent on a namespace's veth so far."""
    out = subprocess.run(["ip", "-n", netns, "-j", "-s", "link", "show", "type", "veth"], check=True,
                         capture_output=True, text=True).stdout
    return sum(dev["stats64"]["tx"]["bytes"] for dev in json.loads(out))


def run_split(run_args: list[str], report: Path, tag: str, domain: str, timeout: float = 300.0) -> tuple[int, str, int]:
    """The simulator on host A (with the report), the controllers on host B; returns the
    exit code, the output and the bytes host A sent over the link."""
    with two_hosts(tag) as (a, b):
        sim = launcher(["--nodes", "epuck_sim", *run_args, "--report", str(report)], domain, a, "SUBNET")
        ctl = launcher(["--nodes", CONTROLLERS, *run_args], domain, b, "SUBNET")
        try:
            out_sim, _ = sim.communicate(timeout=timeout)
            out_ctl, _ = ctl.communicate(timeout=60)
        finally:
            for p in (sim, ctl):
                if p.poll() is None:
                    p.kill()
                    p.wait()
        return sim.returncode or ctl.returncode, out_sim + out_ctl, link_bytes(a)


def run_one_host(run_args: list[str], report: Path, domain: str, timeout: float = 300.0) -> tuple[int, str]:
    p = launcher([*run_args, "--report", str(report)], domain)
    out, _ = p.communicate(timeout=timeout)
    return p.returncode, out


def first_difference(one: dict, two: dict) -> str:
    """Where two trajectory.json documents part (their rows: t, x, y, yaw)."""
    a, b = one.get("rows", []), two.get("rows", [])
    for i, (ra, rb) in enumerate(zip(a, b)):
        if ra != rb:
            return f"first at row {i}: {ra} and {rb}"
    if len(a) != len(b):
        return f"{len(a)} and {len(b)} rows, equal as far as both go"
    return "the rows are equal, other fields differ"


def warnings(log: str) -> str:
    """The lines of a launcher's output that say something went off the normal path."""
    keep = [line for line in log.splitlines()
            if any(w in line for w in ("WARN", "ERROR", "lockstep", "again", "restart"))]
    return "\n".join(keep[-20:]) or "(no warnings)"


def compare_with_one_host(run_args: list[str], folder: Path) -> tuple[bool, str]:
    """Run both ways; (equal, a line saying how it went)."""
    domain = fresh_domain()                 # nothing else on this machine is in it
    code, log_one = run_one_host(run_args, folder / "one_host", domain)
    if code != 0:
        return False, "the one-host run failed:\n" + log_one[-3000:]
    code, log_two, sent = run_split(run_args, folder / "two_hosts", str(os.getpid() % 10000), domain)
    if code != 0:
        return False, "the two-host run failed:\n" + log_two[-3000:]
    if sent < 1_000_000:
        return False, f"only {sent} bytes crossed the link: the data did not go between the hosts"
    one = (folder / "one_host" / "trajectory.json").read_bytes()
    two = (folder / "two_hosts" / "trajectory.json").read_bytes()
    frames = len(json.loads(one)["rows"])
    if one != two:
        return False, (f"the trajectories differ ({len(one)} and {len(two)} bytes): "
                       f"{first_difference(json.loads(one), json.loads(two))}\n"
                       f"one host:\n{warnings(log_one)}\ntwo hosts:\n{warnings(log_two)}")
    return True, (f"the two-host run is the one-host run, byte for byte ({frames} frames; "
                  f"{sent / 1e6:.1f} MB sent from the simulator's host over the link)")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m epuck_bringup.multihost", description=__doc__.splitlines()[0])
    p.add_argument("--duration", type=float, default=20.0, help="sim seconds of the lockstep run (20)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--keep", metavar="DIR", help="keep both reports in DIR (default: a temporary folder)")
    args = p.parse_args(argv)
    why = available()
    if why:
        print(f"error: the multi-host run {why}", file=sys.stderr)
        return 2
    run_args = ["--rtf", "0", "--seed", str(args.seed), "--duration", str(args.duration)]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(args.keep) if args.keep else Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        ok, line = compare_with_one_host(run_args, folder)
    print(("multihost: " if ok else "error: multihost: ") + line, file=sys.stdout if ok else sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
