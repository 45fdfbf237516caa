"""Benchmark: the whole system, a process per node, next to the transport's own limit.

  latency   from a sensor frame to the cmd_vel that answers it, at real time: a probe takes
            the wall time at which each frame's first message (its /clock tick, its image or
            its ps5 reading, whichever comes first) and the TwistStamped carrying the same
            stamp arrive (p50, p99); also with one core kept busy by a background load
  lockstep  sim time per wall time of a lockstep run at full speed, a process per node (read
            off /clock by a probe), and the same run with all the nodes in one process
  evaluate  episodes per second of the evaluation's fast path, next to its --ros path
The peer, measured in the same run the same way: `minimal_chain.py`, four processes shaped
like the report's two-layer frame with no computation, and the same chain with a third
layer (five processes, the shape of today's system with its wander layer); and the fair
chain (`--work`): those five processes doing the project's computation with its own
classes (the simulation, the three layers, the arbiter), so that the ratio measures what
the project's nodes add beyond their work.  The project's
nodes are started as the launcher starts them (a process each, five), without the
launcher's own process; and also as the report's two layers (no wander node, the arbiter
with `wander_layer:=false`: four processes, the minimal chain's shape).  Prints ratios;
writes out/bench/system.json.
Run with `make bench`.
"""
from __future__ import annotations

import contextlib
import multiprocessing
import subprocess
import sys
import time
from pathlib import Path

from epuck_common.ros_env import keep_dds_local, private_domain

keep_dds_local(private_domain())

import numpy as np  # noqa: E402

import results  # noqa: E402

HERE = Path(__file__).resolve().parent
CHAIN = [[sys.executable, str(HERE / "minimal_chain.py"), role] for role in ("ranges", "image", "pair", "source")]
# The same chain in the shape of today's system: a third layer reading the image and the
# ranges (the wander layer), and a pair that waits for three suggestions; five processes.
CHAIN_3 = [[sys.executable, str(HERE / "minimal_chain.py"), *role] for role in
           (["ranges"], ["image"], ["both"], ["pair", "--layers", "3"], ["source"])]
# The fair chain: the five processes doing the project's computation (minimal_chain.py --work).
CHAIN_FAIR = [c + ["--work"] for c in CHAIN_3]
CHAINS = {"minimal_chain": CHAIN, "minimal_chain_3_layers": CHAIN_3, "fair_chain": CHAIN_FAIR}


def _busy(stop_at: float) -> None:
    while time.monotonic() < stop_at:
        pass


@contextlib.contextmanager
def probe_among(commands: list[list[str]], name: str):
    """Start the processes, and a probe node on its own executor here; stop them all after."""
    import rclpy

    from epuck_common.node_main import make_executor
    procs = [subprocess.Popen(c, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for c in commands]
    rclpy.init()
    node = rclpy.create_node(name)
    ex = make_executor()
    ex.add_node(node)
    try:
        yield node, ex, procs
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            p.wait(timeout=30)
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()


def latency(commands: list[list[str]], seconds: float = 30.0, busy: bool = False) -> np.ndarray:
    """ms from each frame's first message to its cmd_vel, as seen by a probe process."""
    from geometry_msgs.msg import TwistStamped
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Image, Range

    from epuck_common.conversions import stamp_ns

    load = None
    if busy:
        load = multiprocessing.Process(target=_busy, args=(time.monotonic() + seconds + 30,), daemon=True)
        load.start()
    seen, answered = {}, {}
    try:
        with probe_among(commands, "latency_probe") as (node, ex, procs):
            node.create_subscription(Clock, "/clock", lambda m: seen.setdefault(stamp_ns(m.clock), time.perf_counter()),
                                     QoSProfile(depth=50))
            for msg_type, topic in ((Range, "/ps5"), (Image, "/camera/image_raw")):
                node.create_subscription(msg_type, topic, lambda m: seen.setdefault(stamp_ns(m.header.stamp),
                                                                                    time.perf_counter()),
                                         QoSProfile(depth=50))
            node.create_subscription(TwistStamped, "/cmd_vel",
                                     lambda m: answered.setdefault(stamp_ns(m.header.stamp), time.perf_counter()),
                                     QoSProfile(depth=50))
            t0 = time.monotonic()
            while time.monotonic() - t0 < seconds + 8 and all(p.poll() is None for p in procs):
                ex.spin_once(timeout_sec=0.05)
    finally:
        if load is not None:
            load.terminate()
    both = sorted(set(seen) & set(answered))[20:]            # skip the start-up
    return np.array([answered[s] - seen[s] for s in both]) * 1e3


def project_nodes(run, layers: int = 3) -> list[list[str]]:
    """The nodes of the system table, a process each, as the launcher starts them (without
    the launcher's own monitor process); `layers` 2: the report's two, without the wander node."""
    from epuck_bringup.system import SYSTEM, ros_args
    specs = [s for s in SYSTEM if layers == 3 or s.name != "wander_node"]
    return [[sys.executable, "-m", spec.package]
            + ros_args(spec, run, extra={"wander_layer": False} if layers == 2 and spec.name == "arbiter_node" else None)
            for spec in specs]


def project_latency(seconds: float, busy: bool, layers: int = 3) -> np.ndarray:
    from epuck_bringup.system import RunOptions
    return latency(project_nodes(RunOptions(rtf=1.0, cmd_vel_stamped=True), layers), seconds, busy)


def chain_latency(seconds: float, busy: bool, chain=CHAIN) -> np.ndarray:
    return latency([c + ["--seconds", str(seconds + 3)] for c in chain], seconds, busy)


def clock_rate(commands: list[list[str]], seconds: float = 20.0, warmup: float = 3.0) -> float:
    """Sim time per wall time of a run, read off /clock by a probe process over `seconds`
    of wall time once `warmup` seconds have passed since the first tick."""
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock

    from epuck_common.conversions import stamp_ns

    ticks: list[tuple[float, int]] = []
    with probe_among(commands, "rate_probe") as (node, ex, _):
        node.create_subscription(Clock, "/clock", lambda m: ticks.append((time.perf_counter(), stamp_ns(m.clock))),
                                 QoSProfile(depth=100))
        deadline = time.monotonic() + 60
        while not ticks and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.05)
        start = time.perf_counter()
        while time.perf_counter() - start < warmup + seconds:
            ex.spin_once(timeout_sec=0.05)
    window = [(w, t) for w, t in ticks if w >= start + warmup]
    (w0, t0), (w1, t1) = window[0], window[-1]
    return (t1 - t0) * 1e-9 / (w1 - w0)


def project_lockstep(duration: float = 60.0) -> tuple[float, float, float]:
    """Lockstep rates: a process per node (three layers, then two), and one process."""
    from epuck_bringup.inprocess import run_ros
    from epuck_bringup.system import RunOptions
    each = clock_rate(project_nodes(RunOptions(rtf=0.0, lockstep=True)))
    each_2 = clock_rate(project_nodes(RunOptions(rtf=0.0, lockstep=True), layers=2))
    # as clock_rate skips its first seconds: a short run first takes the process's one-off
    # set-up (imports, the message definitions rosbags builds on first use, ~0.3 s)
    run_ros(None, 0, budget_s=2.0, until_target=False)
    one = run_ros(None, 0, budget_s=duration, until_target=False)
    return each, each_2, one.sim_time_s / one.wall_time_s


def chain_lockstep(seconds: float = 20.0, chain=CHAIN) -> float:
    return clock_rate([c + ["--lockstep", "--seconds", str(seconds + 30)] for c in chain], seconds)


def fair_lockstep_rounds(rounds: int = 5, seconds: float = 15.0) -> dict:
    """The project's five processes and the fair chain at full lockstep speed, in turns
    (project, chain, project, ...): every round's rates, and the median of their ratios (a
    ratio moves by up to 2x between runs on this machine)."""
    from epuck_bringup.system import RunOptions
    out = []
    for _ in range(rounds):
        project = clock_rate(project_nodes(RunOptions(rtf=0.0, lockstep=True)), seconds)
        fair = chain_lockstep(seconds, chain=CHAIN_FAIR)
        out.append({"project_rtf": round(project, 2), "fair_chain_rtf": round(fair, 2),
                    "ratio": round(project / fair, 3)})
        print(f"  round {len(out)}: project {project:.1f}x, fair chain {fair:.1f}x: {project / fair:.2f}", flush=True)
    return {"rounds": out, "ratio_median": float(np.median([r["ratio"] for r in out]))}


def evaluation_speed(episodes: int = 8) -> tuple[float, float]:
    """Episodes per second of the evaluation's two paths, run as `evaluate` runs them (the
    target colour known, the --ros path's episodes on one Runner: its nodes go on from one
    episode to the next), on the same generated worlds and noise seeds; one episode of each
    path first, not timed (imports, first-time set-up, the Runner's nodes)."""
    import tempfile

    from epuck_eval.controllers import AnnController
    from epuck_eval.episode import run_fast
    from epuck_eval.evaluate import episode_seed, shortest_for, write_worlds
    from epuck_bringup.inprocess import Runners
    with tempfile.TemporaryDirectory() as tmp:
        worlds = write_worlds(Path(tmp), 0, episodes + 1)
        runs = [(w, episode_seed(0, i), shortest_for(w, episode_seed(0, i))[1] or "green")
                for i, w in enumerate(worlds)]
        rates = []
        for one in (lambda w, seed, color, runners: run_fast(w, seed, AnnController(target_color=color)),
                    lambda w, seed, color, runners: runners.get().run(w, seed, target_color=color)):
            with Runners() as runners:
                one(*runs[0], runners)
                t0 = time.perf_counter()
                for run in runs[1:]:
                    one(*run, runners)
                rates.append(episodes / (time.perf_counter() - t0))
    return rates[0], rates[1]


def event_cost_us(n: int = 3000) -> dict:
    """us per message published and taken on one executor in one process (a Range and the
    camera Image, as Python messages and raw bytes): the executor's share of a frame."""
    import rclpy
    from rclpy.context import Context
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import Image, Range

    from epuck_common import epuck, qos
    from epuck_common.node_main import make_executor
    ctx = Context()
    rclpy.init(context=ctx)
    a, b = rclpy.create_node("event_pub", context=ctx), rclpy.create_node("event_sub", context=ctx)
    ex = make_executor(ctx)
    ex.add_node(a)
    ex.add_node(b)
    image = Image(height=epuck.CAMERA_HEIGHT, width=epuck.CAMERA_WIDTH, encoding="rgb8", step=3 * epuck.CAMERA_WIDTH,
                  data=bytes(3 * epuck.CAMERA_WIDTH * epuck.CAMERA_HEIGHT))
    out = {}
    try:
        for name, msg in (("range", Range(range=0.05)), ("image", image)):
            for raw in (False, True):
                got = [0]
                topic = f"bench_{name}_{'raw' if raw else 'msg'}"
                pub = a.create_publisher(type(msg), topic, qos.RELIABLE)
                b.create_subscription(type(msg), topic, lambda m: got.__setitem__(0, got[0] + 1), qos.RELIABLE, raw=raw)
                deadline = time.monotonic() + 10
                while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
                    ex.spin_once(timeout_sec=0.01)
                data = serialize_message(msg)
                t0 = time.perf_counter()
                for _ in range(n):
                    pub.publish(data)
                    ex.spin_once(timeout_sec=1.0)
                out[f"{name}_{'raw' if raw else 'message'}"] = round((time.perf_counter() - t0) / n * 1e6, 2)
    finally:
        ex.shutdown()
        b.destroy_node()
        a.destroy_node()
        rclpy.try_shutdown(context=ctx)
    return out


def pct(ms: np.ndarray) -> dict:
    return {"frames": int(len(ms)), "p50_ms": round(float(np.percentile(ms, 50)), 3),
            "p99_ms": round(float(np.percentile(ms, 99)), 3)}


def main(argv=None) -> None:
    if "--fair-only" in (sys.argv[1:] if argv is None else argv):
        fair = fair_lockstep_rounds()
        print(f"lockstep, the project against the fair chain: median ratio {fair['ratio_median']:.2f} (target >= 0.8)")
        results.write("system_fair", {"lockstep_fair": fair})
        return
    from epuck_bringup.system import SYSTEM
    n = len(SYSTEM)
    r: dict = {"project_processes": n, "project_2_layers_processes": n - 1, "minimal_chain_processes": len(CHAIN),
               "minimal_chain_3_layers_processes": len(CHAIN_3)}
    for busy in (False, True):
        key = "latency_busy_core" if busy else "latency"
        r[key] = {"project": pct(project_latency(30.0, busy)), "project_2_layers": pct(project_latency(30.0, busy, 2))}
        for name, chain in CHAINS.items():
            r[key][name] = pct(chain_latency(30.0, busy, chain))
        p, p2 = r[key]["project"], r[key]["project_2_layers"]
        c, c3 = r[key]["minimal_chain"], r[key]["minimal_chain_3_layers"]
        r[key]["p99_ratio"] = round(p["p99_ms"] / c["p99_ms"], 3)
        r[key]["p99_ratio_3_layers"] = round(p["p99_ms"] / c3["p99_ms"], 3)
        r[key]["p99_ratio_2_layers"] = round(p2["p99_ms"] / c["p99_ms"], 3)
        r[key]["p99_ratio_fair_chain"] = round(p["p99_ms"] / r[key]["fair_chain"]["p99_ms"], 3)
        print(f"{key}: project ({n} processes) p50 {p['p50_ms']:.2f} / p99 {p['p99_ms']:.2f} ms; minimal chain "
              f"p50 {c['p50_ms']:.2f} / p99 {c['p99_ms']:.2f} ms: p99 {r[key]['p99_ratio']:.2f}x (target <= 1.25x); "
              f"its 3-layer shape p50 {c3['p50_ms']:.2f} / p99 {c3['p99_ms']:.2f} ms: "
              f"p99 {r[key]['p99_ratio_3_layers']:.2f}x; the project's two layers ({n - 1} processes, the chain's "
              f"shape) p50 {p2['p50_ms']:.2f} / p99 {p2['p99_ms']:.2f} ms: p99 {r[key]['p99_ratio_2_layers']:.2f}x; "
              f"the fair chain (the project's work) p99 {r[key]['fair_chain']['p99_ms']:.2f} ms: "
              f"p99 {r[key]['p99_ratio_fair_chain']:.2f}x (target <= 1.25x)")
    each, each_2, one = project_lockstep()
    chain, chain3, fair = chain_lockstep(), chain_lockstep(chain=CHAIN_3), chain_lockstep(chain=CHAIN_FAIR)
    r["lockstep"] = {"project_processes_rtf": round(each, 2), "project_2_layers_processes_rtf": round(each_2, 2),
                     "project_one_process_rtf": round(one, 2),
                     "minimal_chain_rtf": round(chain, 2), "ratio_to_chain": round(each / chain, 3),
                     "ratio_2_layers_to_chain": round(each_2 / chain, 3),
                     "minimal_chain_3_layers_rtf": round(chain3, 2), "ratio_to_chain_3_layers": round(each / chain3, 3),
                     "fair_chain_rtf": round(fair, 2)}
    r["lockstep"]["fair_rounds"] = fair_lockstep_rounds()
    r["lockstep"]["ratio_to_fair_chain"] = round(r["lockstep"]["fair_rounds"]["ratio_median"], 3)
    print(f"lockstep at full speed: project ({n} processes) {each:.1f}x real time, minimal chain {chain:.1f}x "
          f"({each / chain:.2f} of it; target >= 0.8), its 3-layer shape {chain3:.1f}x ({each / chain3:.2f}); "
          f"the project's two layers ({n - 1} processes) {each_2:.1f}x ({each_2 / chain:.2f} of the chain); "
          f"one process {one:.1f}x (target >= 60x); against the fair chain (five processes doing the project's "
          f"work), the median of 5 rounds in turns: {r['lockstep']['ratio_to_fair_chain']:.2f} (target >= 0.8)")
    fast, ros = evaluation_speed()
    r["evaluate"] = {"fast_episodes_per_s": round(fast, 3), "ros_episodes_per_s": round(ros, 3),
                     "ros_to_fast": round(ros / fast, 3)}
    print(f"evaluation: fast path {fast:.2f} episodes/s, --ros path {ros:.2f} episodes/s "
          f"({ros / fast:.2f} of the fast path; target >= 0.33)")
    r["executor_event_us"] = event_cost_us()
    e = r["executor_event_us"]
    print(f"one message published and taken on one executor: Range {e['range_message']:.1f} us as a message, "
          f"{e['range_raw']:.1f} us raw; Image {e['image_message']:.1f} / {e['image_raw']:.1f} us")
    results.write("system", r)


if __name__ == "__main__":
    main()          # --fair-only: the lockstep rounds against the fair chain alone (system_fair.json)
