"""Benchmark: faults over long runs.

  flood     the simulator alone at real time, read by a probe: its frame rate and memory
            for a stretch with nobody on cmd_vel (the peer), then for as long with a
            foreign publisher flooding cmd_vel at 1 kHz; ratios flood / quiet
  long_run  the whole system (the launcher, five processes) for an hour of sim time at
            full speed (lockstep, real-time factor 0): every node's resident memory,
            sampled as it goes, against its own at the end of the first sim minute

    python bench/bench_faults.py [--flood-s 20] [--sim-s 3600] [--plot docs/long-run.png]

Writes out/bench/faults.json (every sample kept).  Run with `make bench`.
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

from epuck_common.ros_env import keep_dds_local, private_domain

keep_dds_local(private_domain())

import results  # noqa: E402

FLOOD_HZ = 1000.0


def rss_mb(pid: int) -> float | None:
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        return None
    return None


def cpu_s(pid: int) -> float:
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / 100.0          # utime + stime, clock ticks


class Probe:
    """A node here: /clock's ticks (wall time of each), and a cmd_vel publisher."""

    def __init__(self) -> None:
        import rclpy
        from geometry_msgs.msg import Twist
        from rclpy.qos import QoSProfile
        from rosgraph_msgs.msg import Clock

        from epuck_common import qos
        from epuck_common.conversions import stamp_ns
        from epuck_common.node_main import make_executor
        rclpy.init()
        self.node = rclpy.create_node("faults_probe")
        self.ticks: list[tuple[float, int]] = []
        self.node.create_subscription(Clock, "/clock", lambda m: self.ticks.append(
            (time.monotonic(), stamp_ns(m.clock))), QoSProfile(depth=100))
        self.cmd = self.node.create_publisher(Twist, "cmd_vel", qos.RELIABLE)
        self.twist = Twist()
        self.executor = make_executor()
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self._spin = threading.Thread(target=self._spin_loop, daemon=True)
        self._spin.start()

    def _spin_loop(self) -> None:
        while not self._stop.is_set():
            self.executor.spin_once(timeout_sec=0.05)

    def sim_time(self) -> float:
        return self.ticks[-1][1] * 1e-9 if self.ticks else 0.0

    def rate(self, t0: float, t1: float) -> float:
        """Frames per wall second between t0 and t1 (monotonic)."""
        inside = [s for w, s in self.ticks if t0 <= w <= t1]
        return (len(inside) - 1) / (t1 - t0) if len(inside) > 1 else 0.0

    def flood(self, seconds: float) -> int:
        """cmd_vel at FLOOD_HZ for `seconds`, paced by the wall clock; messages sent."""
        sent, t0 = 0, time.monotonic()
        while (now := time.monotonic()) - t0 < seconds:
            due = int((now - t0) * FLOOD_HZ)
            while sent < due:
                self.twist.linear.x = 0.05 if sent % 2 else -0.05
                self.cmd.publish(self.twist)
                sent += 1
            time.sleep(0.0005)
        return sent

    def close(self) -> None:
        import rclpy
        self._stop.set()
        self._spin.join()
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown()


def phase(probe: Probe, pid: int, seconds: float, flood: bool) -> dict:
    rss0, cpu0, t0 = rss_mb(pid), cpu_s(pid), time.monotonic()
    if flood:
        sent = probe.flood(seconds)
    else:
        sent = 0
        time.sleep(seconds)
    t1 = time.monotonic()
    return {"frames_per_s": probe.rate(t0, t1), "rss_start_mb": rss0, "rss_end_mb": rss_mb(pid),
            "sim_cpu_share": (cpu_s(pid) - cpu0) / (t1 - t0), "commands_sent_per_s": sent / (t1 - t0)}


def flood(seconds: float) -> dict:
    sim = subprocess.Popen([sys.executable, "-m", "epuck_sim_node", "--ros-args", "-p", "real_time_factor:=1.0"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    probe = Probe()
    try:
        while probe.sim_time() < 2.0:                         # up, and discovered
            time.sleep(0.1)
        quiet = phase(probe, sim.pid, seconds, flood=False)
        flooded = phase(probe, sim.pid, seconds, flood=True)
        after = phase(probe, sim.pid, seconds / 2, flood=False)
    finally:
        sim.terminate()
        sim.wait(timeout=30)
        probe.close()
    out = {"quiet": quiet, "flood": flooded, "after": after,
           "frame_rate_ratio": flooded["frames_per_s"] / quiet["frames_per_s"],
           "rss_growth_mb": after["rss_end_mb"] - quiet["rss_start_mb"]}
    print(f"flood: {flooded['commands_sent_per_s']:.0f} cmd_vel/s; frames {quiet['frames_per_s']:.2f}/s quiet, "
          f"{flooded['frames_per_s']:.2f}/s flooded ({out['frame_rate_ratio']:.3f}x); simulator's CPU "
          f"{quiet['sim_cpu_share']:.2f} -> {flooded['sim_cpu_share']:.2f} of a core; resident memory "
          f"{quiet['rss_start_mb']:.1f} -> {after['rss_end_mb']:.1f} MB")
    return out


def long_run(sim_s: float, sample_wall_s: float = 2.0) -> dict:
    run = subprocess.Popen([sys.executable, "-m", "epuck_bringup", "--rtf", "0", "--lockstep", "--duration", str(sim_s)],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    threading.Thread(target=lambda: [lines.append(x) for x in run.stdout], daemon=True).start()
    probe = Probe()
    samples: list[dict] = []
    t0 = time.monotonic()
    try:
        while run.poll() is None:
            pids = {m.group(1): int(m.group(2)) for line in list(lines)
                    if (m := re.search(r"started (\S+) \(pid (\d+)\)", line))}
            if pids and probe.sim_time() > 0:
                samples.append({"wall_s": time.monotonic() - t0, "sim_s": probe.sim_time(),
                                **{name: rss_mb(pid) for name, pid in pids.items()}})
            time.sleep(sample_wall_s if probe.sim_time() > 120.0 else 0.25)     # the first minutes closely
    finally:
        probe.close()
    nodes = [k for k in samples[-1] if k not in ("wall_s", "sim_s")] if samples else []
    growth = {}
    for name in nodes:
        first = [s[name] for s in samples if s["sim_s"] <= 60.0 and s.get(name)]
        later = [s[name] for s in samples if s["sim_s"] > 60.0 and s.get(name)]
        growth[name] = max(later) / first[-1] if first and later else None
    summary = next((x.strip() for x in reversed(lines) if "real time" in x), "")
    print(f"long run: {samples[-1]['sim_s'] if samples else 0:.0f} s of sim time in "
          f"{samples[-1]['wall_s'] if samples else 0:.0f} s; largest resident memory after the first sim "
          f"minute / at its end: " + ", ".join(f"{n} {g:.3f}x" for n, g in growth.items() if g))
    return {"sim_s": sim_s, "launcher_summary": summary, "growth_after_first_minute": growth,
            "max_growth": max((g for g in growth.values() if g), default=None), "samples": samples}


def plot(doc: dict, file: Path) -> None:
    import matplotlib.pyplot as plt
    samples = doc["samples"]
    fig, ax = plt.subplots(figsize=(9, 4.2))
    for name in doc["growth_after_first_minute"]:
        pts = [(s["sim_s"] / 60, s[name]) for s in samples if s.get(name)]
        ax.plot(*zip(*pts), label=f"{name} ({doc['growth_after_first_minute'][name]:.3f}x)")
    ax.axvline(1.0, color="0.6", lw=0.8, ls="--")
    ax.set_xlabel("sim time (min)")
    ax.set_ylabel("resident memory (MB)")
    ax.set_ylim(bottom=0)
    ax.set_title("an hour of sim time at full speed: each node's memory (largest after the first "
                 "minute / at its end)", fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(file, dpi=110)
    print(f"drew {file}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--flood-s", type=float, default=20.0, help="wall s of each flood phase")
    p.add_argument("--sim-s", type=float, default=3600.0, help="sim s of the long run (0: skip it)")
    p.add_argument("--plot", type=Path, help="draw the long run's memory over sim time")
    args = p.parse_args(argv)
    figures = {"flood": flood(args.flood_s)}
    if args.sim_s > 0:
        figures["long_run"] = long_run(args.sim_s)
        if args.plot:
            plot(figures["long_run"], args.plot)
    results.write("faults", figures)
    return 0


if __name__ == "__main__":
    sys.exit(main())
