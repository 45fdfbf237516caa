"""A foreign publisher flooding cmd_vel at 1 kHz: the simulator (its own process) keeps
stepping, drives on the newest command, and its memory stays where it was.  (Its frame
rate under the flood is measured in bench/bench_faults.py.)"""
from __future__ import annotations

import subprocess
import sys
import threading
import time

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock

from epuck_common import qos
from epuck_common.conversions import stamp_ns

FLOOD_HZ = 1000.0


def rss_mb(pid: int) -> float:
    line = next(x for x in open(f"/proc/{pid}/status") if x.startswith("VmRSS:"))
    return int(line.split()[1]) / 1024


def flood(pub, seconds: float, twist: Twist) -> int:
    sent, t0 = 0, time.monotonic()
    while (now := time.monotonic()) - t0 < seconds:
        while sent < int((now - t0) * FLOOD_HZ):
            pub.publish(twist)
            sent += 1
        time.sleep(0.0005)
    return sent


def test_a_1khz_cmd_vel_flood_leaves_the_simulator_stepping_driving_and_its_memory_bounded(add_node, wait_until):
    sim = subprocess.Popen([sys.executable, "-m", "epuck_sim_node", "--ros-args", "-p", "real_time_factor:=1.0",
                            "-p", "sensor_noise:=false"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        probe = add_node("flood_probe")
        clock, truth = [], []
        probe.create_subscription(Clock, "/clock", lambda m: clock.append(stamp_ns(m.clock)), 10)
        probe.create_subscription(Odometry, "sim/ground_truth", lambda m: truth.append(m.pose.pose.position.x), 10)
        pub = probe.create_publisher(Twist, "cmd_vel", qos.RELIABLE)
        wait_until(lambda: len(clock) > 20 and truth, timeout=30)      # up and matched
        before_rss, x0, t0 = rss_mb(sim.pid), truth[-1], clock[-1]
        forward = Twist()
        forward.linear.x = 0.1
        result = {}
        worker = threading.Thread(target=lambda: result.setdefault("sent", flood(pub, 8.0, forward)))
        worker.start()
        wait_until(lambda: not worker.is_alive(), timeout=30)
        assert result["sent"] >= 7000                                  # the flood went out
        wait_until(lambda: clock[-1] > t0 + 4_000_000_000, timeout=10)  # it kept stepping
        assert truth[-1] > x0 + 0.2                     # and drove on the newest command (0.1 m/s)
        assert rss_mb(sim.pid) - before_rss < 15.0      # 8,000 commands kept nowhere
        assert sim.poll() is None
    finally:
        sim.terminate()
        assert sim.wait(timeout=30) == 0
