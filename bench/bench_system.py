"""Benchmark: the whole system across four processes.

  latency   from a sensor frame to the cmd_vel that answers it, at real time: a probe takes
            the wall time at which each frame's first message (its /clock tick or its ps5
            reading, whichever comes first) and the TwistStamped carrying the same stamp
            arrive (p50, p99)
  lockstep  sim time per wall time of a lockstep run at full speed, four processes, next
            to the same run with all four nodes in one process
  evaluate  episodes per second of the evaluation's fast path, next to its --ros path
Run with `make bench`.
"""
from __future__ import annotations

import re
import subprocess
import sys
import time

from epuck_common.ros_env import keep_dds_local, private_domain

keep_dds_local(private_domain())

import numpy as np  # noqa: E402


def latency(seconds: float = 30.0) -> np.ndarray:
    import rclpy
    from geometry_msgs.msg import TwistStamped
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Range

    from epuck_common.conversions import stamp_ns

    proc = subprocess.Popen([sys.executable, "-m", "epuck_bringup", "--rtf", "1.0", "--cmd-vel-stamped",
                             "--duration", str(seconds + 5)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rclpy.init()
    node = rclpy.create_node("latency_probe")
    seen, answered = {}, {}
    node.create_subscription(Clock, "/clock", lambda m: seen.setdefault(stamp_ns(m.clock), time.perf_counter()),
                             QoSProfile(depth=50))
    node.create_subscription(Range, "/ps5", lambda m: seen.setdefault(stamp_ns(m.header.stamp), time.perf_counter()),
                             QoSProfile(depth=50))
    node.create_subscription(TwistStamped, "/cmd_vel",
                             lambda m: answered.setdefault(stamp_ns(m.header.stamp), time.perf_counter()),
                             QoSProfile(depth=50))
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < seconds + 8 and proc.poll() is None:
            rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        proc.terminate()
        proc.wait(timeout=30)
        node.destroy_node()
        rclpy.try_shutdown()
    both = sorted(set(seen) & set(answered))[20:]            # skip the start-up
    return np.array([answered[s] - seen[s] for s in both]) * 1e3


def lockstep_rtf(duration: float = 60.0) -> tuple[float, float]:
    out = subprocess.run([sys.executable, "-m", "epuck_bringup", "--lockstep", "--rtf", "0", "--duration",
                          str(duration)], capture_output=True, text=True, timeout=900).stdout
    four = float(re.search(r"\(([\d.]+) s wall, ([\d.]+)x real time\)", out).group(2))
    from epuck_bringup.inprocess import run_ros
    one = run_ros(None, 0, budget_s=duration, until_target=False)
    return four, one.sim_time_s / one.wall_time_s


def evaluation_speed(episodes: int = 10) -> tuple[float, float]:
    import tempfile
    from pathlib import Path

    from epuck_bringup.controllers import AnnController
    from epuck_bringup.episode import run_fast
    from epuck_bringup.evaluate import episode_seed, write_worlds
    from epuck_bringup.inprocess import run_ros
    with tempfile.TemporaryDirectory() as tmp:
        worlds = write_worlds(Path(tmp), 0, episodes)
        c = AnnController()
        t0 = time.perf_counter()
        for i, w in enumerate(worlds):
            run_fast(w, episode_seed(0, i), c)
        fast = episodes / (time.perf_counter() - t0)
        t0 = time.perf_counter()
        for i, w in enumerate(worlds[:3]):
            run_ros(w, episode_seed(0, i))
        ros = 3 / (time.perf_counter() - t0)
    return fast, ros


def main() -> None:
    ms = latency()
    print(f"latency frame -> cmd_vel, four processes at real time, {len(ms)} frames: "
          f"p50 {np.percentile(ms, 50):.2f} ms, p99 {np.percentile(ms, 99):.2f} ms "
          f"(control period 64 ms; target p99 < 5 ms)")
    four, one = lockstep_rtf()
    print(f"lockstep at full speed: four processes {four:.1f}x real time, one process {one:.1f}x "
          f"({four / one:.2f} of one process; target 20x)")
    fast, ros = evaluation_speed()
    print(f"evaluation: fast path {fast:.2f} episodes/s, --ros path {ros:.2f} episodes/s "
          f"({fast / ros:.1f}x faster)")


if __name__ == "__main__":
    main()
