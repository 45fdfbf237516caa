"""`python -m epuck_bringup`: the simulator and the controller nodes as one system.

What epuck.launch.py does, without the launch package (none installs from PyPI), and more:
start every node of the system table as a process of its own with `python -m`, pass
parameters, run them on sim time and in an optional namespace, prefix each node's output
with its name, restart a node that dies, and on Ctrl-C or SIGTERM stop every child (no orphans: each child also gets SIGTERM from
the kernel should the launcher itself die).  At the end: a one-line summary and, with
`--report DIR`, DIR/metrics.json and DIR/trajectory.png.
"""
from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from epuck_bringup.params_file import check_params_file, in_any_namespace, params_file_sets
from epuck_bringup.system import CONTROLLERS, SYSTEM, RunOptions, outputs_for, ros_args, system_for
from epuck_common import topics
from epuck_common.node_main import EXECUTOR_ENV, EXECUTORS, executor_kind, make_executor
from epuck_common.ros_env import DEFAULT_DOMAIN, keep_dds_local
from epuck_control.color import color_problem
from epuck_control.fusion import Fusion
from epuck_control.settings import REFLEX, SEEK_WEIGHT, seek_weight_problem
from epuck_eval.evaluate import spl
from epuck_eval.families import robots_world
from epuck_eval.figure import draw
from epuck_eval.shortest_path import shortest_path_length
from epuck_eval.targets import check_targets, target_color
from epuck_sim_node.world import MAX_SEED, World
from epuck_sim_node.world_config import ROBOT_TARGETS, load_world
from epuck_tools.bag import check_new_bag
from safeio import atomic
from safeio.errors import InputError, did_you_mean

RESPAWN_DELAY = 0.5          # wall s before a dead node is started again, doubled at each restart
MAX_RESPAWNS = 5             # restarts of one node before the launcher gives up
BAD_INPUT = 2                # a node's exit code for bad input: restarting it cannot help
STOP_GRACE = 5.0             # wall s a child gets to exit after SIGINT
_print_lock = threading.RLock()


def say(prefix: str, text: str) -> None:
    with _print_lock:
        print(f"{prefix:<14}| {text}", flush=True)


def _die_with_parent() -> None:
    """In the child, before exec: ask the kernel for SIGTERM when the launcher dies."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)   # PR_SET_PDEATHSIG
    except OSError:
        pass


@dataclass
class Child:
    name: str
    argv: list[str]
    proc: subprocess.Popen | None = None
    restarts: int = 0
    last_error: str | None = None       # the last "error: ..." line the node printed
    died_at: float | None = None
    _reader: threading.Thread | None = field(default=None, repr=False)

    def start(self) -> None:
        self.proc = subprocess.Popen(self.argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, text=True, bufsize=1,
                                     start_new_session=True, preexec_fn=_die_with_parent)
        self.died_at = None
        say("launch", f"started {self.name} (pid {self.proc.pid}): {' '.join(self.argv[1:])}")
        self._reader = threading.Thread(target=self._pump, args=(self.proc,), daemon=True)
        self._reader.start()

    def _pump(self, proc: subprocess.Popen) -> None:
        for line in proc.stdout:
            line = line.rstrip("\n")
            if line.startswith("error: "):
                self.last_error = line
            say(self.name, line)

    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def stop(self) -> None:
        if self.alive():
            self.proc.send_signal(signal.SIGINT)

    def wait(self, deadline: float) -> None:
        if self.proc is None:
            return
        try:
            self.proc.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            say("launch", f"{self.name} did not stop within {STOP_GRACE:.0f} s: killing it")
            self.proc.kill()
            self.proc.wait()
        if self._reader is not None:
            self._reader.join(timeout=2.0)


def run_options(args: argparse.Namespace) -> RunOptions:
    return RunOptions(world=args.world, seed=args.seed, rtf=args.rtf, lockstep=args.lockstep,
                      free_run=args.free_run, cmd_vel_stamped=args.cmd_vel_stamped, reflex=args.reflex,
                      seek_weight=args.seek_weight, start_paused=True, controller=args.controller)


def node_commands(args: argparse.Namespace, config) -> list[Child]:
    """One child per row of the system table, with this run's parameters; in a world with
    several robots, the controller rows once per robot, in its namespace."""
    run = run_options(args)
    params = None
    if args.params_file:
        namespaced = bool(args.namespace) or config.multi_robot
        params = (in_any_namespace(args.params_file, Path(args.scratch)) if namespaced
                  else str(Path(args.params_file).resolve()))
    children = []
    for spec in system_for(run):
        if args.nodes and spec.name not in args.nodes:
            continue                         # started elsewhere (another host, another launcher)
        if spec.per_robot and config.multi_robot:
            for robot in config.robots:
                ns = f"{args.namespace.rstrip('/')}/{robot.name}"
                extra = spec.robot_params(target_color(config, robot))
                children.append(Child(f"{robot.name}/{spec.package}", [sys.executable, "-m", spec.package]
                                      + ros_args(spec, run, ns, params, extra)))
        else:
            # the one robot seeks --target-color, else its world's target colour (unless the
            # parameter file sets the seek node's target_color)
            color = args.target_color or (None if params_file_sets(args.params_file, "target_color")
                                          else target_color(config, config.robots[0]))
            extra = spec.robot_params(color) if spec.per_robot else {}
            children.append(Child(spec.package, [sys.executable, "-m", spec.package]
                                  + ros_args(spec, run, args.namespace, params, extra)))
    return children


class Starter:
    """Lets the simulator run once every node is up.

    The simulator starts paused (`start_paused`), sending its first frame again every 0.2 s;
    the run begins when the monitor has received that frame, the run's controller nodes are in
    the graph (someone publishes each one's `outputs`, for every robot), `sim/pause` answers,
    and a recorder has every topic and that first frame.  So the recorded trajectory starts
    at t = 0 and no node misses the first frames.
    """
    WAIT = 30.0                  # wall s before starting anyway, with a warning

    def __init__(self, monitor, outputs: tuple[str, ...], recorder=None) -> None:
        from std_srvs.srv import SetBool

        self.monitor, self.topics, self.outputs, self.recorder = monitor, topics, outputs, recorder
        self.client = monitor.create_client(SetBool, topics.SIM_PAUSE)
        self.request = SetBool.Request(data=False)
        self.reset()

    def reset(self) -> None:
        self.started, self.future, self.since = False, None, time.monotonic()

    def _ready(self) -> bool:
        m, t = self.monitor, self.topics
        ns = m.get_namespace().rstrip("/")
        prefixes = [f"{ns}/{name}/" if name else f"{ns}/" for name in m.robots]
        # every layer node and the arbiter are up: each publishes its own topic (a reader of
        # ps0 or of the camera proves little: avoid_node and wander_node both read ps0, seek_node
        # and wander_node the camera, and a recorder reads everything)
        outputs = [f"{p}{topic}" for p in prefixes for topic in self.outputs]
        return (m.last_ns is not None                 # the monitor has the first frame (sent while paused)
                and all(m.count_publishers(topic) > 0 for topic in outputs)
                and self.client.service_is_ready()
                and (self.recorder is None or self._recording(ns, prefixes, outputs)))

    def _recording(self, ns: str, prefixes: list[str], outputs: list[str]) -> bool:
        """The recorder has every topic of the run, and the first frame of each robot."""
        t = self.topics
        once = [topic if topic.startswith("/") else f"{ns}/{topic}" for topic in t.RUN]     # /clock, the top view
        frame = [t.CLOCK] + [f"{p}{topic}" for p in prefixes for topic in t.ROBOT_FRAME]
        return self.recorder.ready([*once, *frame, *outputs]) and self.recorder.heard(frame)

    def poll(self, sim: "Child") -> None:
        if self.started or not sim.alive():
            return
        if self.future is None:
            late = time.monotonic() - self.since > self.WAIT
            if self._ready() or (late and self.client.service_is_ready()):
                if late and not self._ready():
                    say("launch", f"not every node is up after {self.WAIT:.0f} s: starting anyway")
                self.future = self.client.call_async(self.request)
        elif self.future.done():
            self.started = True
            self.monitor.restart_wall_clock()
            say("launch", "every node is up: the simulation runs")


COLUMNS = ["t_s", "x_m", "y_m", "yaw_rad"]


def write_report(folder: Path, outcomes: dict, world: str | None, seed: int) -> tuple[Path, Path]:
    """metrics.json, trajectory.json and trajectory.png of a run; `outcomes` by robot name.
    One robot: its metrics at the top level.  Several: a `robots` list of them, each with
    its `name`, and the trajectories likewise."""



    world_obj = World(load_world(world), seed=seed)       # the same layout the simulator built

    def with_spl(i: int, o) -> dict:
        m = o.metrics()
        L = shortest_path_length(world_obj, i)
        m["shortest_path_m"] = round(L, 4) if math.isfinite(L) else None
        m["spl"] = round(spl(o.reached_target, L, o.path_length_m), 4)
        return m
    names = list(outcomes)
    if names == [""]:
        o = outcomes[""]
        metrics = with_spl(0, o)
        trajectory = {"columns": COLUMNS, "rows": o.trajectory, "collisions": o.collision_points}
    else:
        metrics = {"robots": [{"name": n, **with_spl(i, o)} for i, (n, o) in enumerate(outcomes.items())], "seed": seed,
                   "world": next(iter(outcomes.values())).world}
        trajectory = {"columns": COLUMNS, "robots": [{"name": n, "rows": o.trajectory, "collisions": o.collision_points}
                                                     for n, o in outcomes.items()]}
    metrics_file = atomic.write_text(folder / "metrics.json", json.dumps(metrics, indent=2) + "\n")
    atomic.write_text(folder / "trajectory.json", json.dumps(trajectory) + "\n")
    return metrics_file, draw(world_obj, list(outcomes.values()), folder / "trajectory.png", names)


def summary_line(o) -> str:
    target = (f"reached the target at t = {o.time_to_target_s:.2f} s" if o.reached_target
              else "did not reach the target")
    rtf = o.sim_time_s / o.wall_time_s if o.wall_time_s > 0 else 0.0
    return (f"run: {target}; {o.collisions} collisions; {o.path_length_m:.2f} m driven in "
            f"{o.sim_time_s:.1f} s of sim time ({o.wall_time_s:.1f} s wall, {rtf:.1f}x real time)")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m epuck_bringup",
                                description="Start the e-puck simulator and the neural controller (one process per node).")
    p.add_argument("--world", help="world file (default: the packaged default world)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--rtf", type=float, default=1.0, help="real-time factor, 0 for as fast as possible (default 1)")
    p.add_argument("--lockstep", action="store_true",
                   help="the simulator waits for each frame's command (always, at --rtf 0, unless --free-run)")
    p.add_argument("--free-run", action="store_true",
                   help="at --rtf 0, step without waiting for the controllers (they may fall behind)")
    p.add_argument("--executor", choices=EXECUTORS,
                   help="executor of every node: events (rclpy's EventsExecutor, the default) or single")
    p.add_argument("--duration", type=float, help="stop after this many seconds of sim time")
    p.add_argument("--until-target", action="store_true", help="stop when the robot reaches the target")
    p.add_argument("--report", help="write metrics.json, trajectory.json and trajectory.png to this folder")
    p.add_argument("--namespace", default="", help="run every node in this namespace, e.g. /robot1")
    p.add_argument("--no-respawn", dest="respawn", action="store_false", help="do not restart nodes that die")
    p.add_argument("--params-file", help="ROS 2 parameter file (YAML keyed by node name, each with "
                                         "ros__parameters) passed to every node; the launcher's own options win")
    p.add_argument("--robots", type=int, metavar="N",
                   help="N robots (epuck1..epuckN, each in its namespace, each seeking its own colour) in a "
                        "generated world; with --world, use the robots: that file lists")
    p.add_argument("--target-color", help="the colour the seek layer drives to: a name (green, red, blue, yellow, "
                                          "cyan, magenta) or 'r,g,b' in 0..1 (default: the world's target block's)")
    p.add_argument("--nodes", type=lambda text: [n for n in text.split(",") if n], metavar="NODE,...",
                   help="start only these nodes of the system (epuck_sim, avoid_node, seek_node, wander_node, arbiter_node): "
                        "the others run elsewhere, e.g. on another host")
    p.add_argument("--record", metavar="DIR", help="record every topic, /tf and /tf_static into a new rosbag2 "
                                                   "folder (MCAP), as ros2 bag record -a -s mcap")
    p.add_argument("--foxglove", nargs="?", type=int, const=8765, metavar="PORT",
                   help="serve a Foxglove live view on ws://127.0.0.1:PORT (default 8765, as foxglove_bridge; "
                        "0: any free port); open docs/foxglove_layout.json in Foxglove")
    p.add_argument("--foxglove-host", default="127.0.0.1",
                   help="address the live view binds (default 127.0.0.1: this machine only)")
    p.add_argument("--cmd-vel-stamped", action="store_true",
                   help="geometry_msgs/TwistStamped on cmd_vel (as the Webots e-puck driver on Jazzy)")
    p.add_argument("--controller", choices=CONTROLLERS, default="full",
                   help="full (default: the report's networks with the reflex, the caution and the wander "
                        "layer) or learned (networks learned from the world by epuck_gym.learn)")
    p.add_argument("--reflex", action=argparse.BooleanOptionalAction, default=REFLEX,
                   help="the arbiter's safety reflex: slow down and turn as an obstacle comes into the way "
                        "(arbiter parameter reflex; default: on; not in the report)")
    p.add_argument("--seek-weight", type=float, default=SEEK_WEIGHT,
                   help=f"the seek layer's weight in the fusion (arbiter parameter seek_weight; default "
                        f"{SEEK_WEIGHT:g}, the report's {Fusion().seek_weight:g})")
    return p


NAMESPACE = re.compile(r"(/[A-Za-z_][A-Za-z0-9_]*)*/?")
MIN_RTF, MAX_RTF = 0.01, 1000.0


def check_args(args: argparse.Namespace) -> None:
    """Every argument checked before anything starts: InputError naming the option (or the
    file) otherwise."""
    check_numbers(args)
    check_names(args)
    check_outputs(args)
    check_inputs(args)


def check_numbers(args: argparse.Namespace) -> None:
    if not (math.isfinite(args.rtf) and (args.rtf == 0 or MIN_RTF <= args.rtf <= MAX_RTF)):
        raise InputError(f"must be 0 (as fast as possible) or in {MIN_RTF:g}..{MAX_RTF:g}, got {args.rtf}",
                         file="--rtf")
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        raise InputError(f"must be a positive number of sim seconds, got {args.duration}", file="--duration")
    problem = seek_weight_problem(args.seek_weight)
    if problem:
        raise InputError(problem, file="--seek-weight")
    if not 0 <= args.seed <= MAX_SEED:
        raise InputError(f"must be in 0..{MAX_SEED}, got {args.seed}", file="--seed")
    if args.robots is not None:
        if args.world:
            raise InputError("give --world (its robots: list) or --robots N (a generated world), not both",
                             file="--robots")
        if not 1 <= args.robots <= len(ROBOT_TARGETS):
            raise InputError(f"1..{len(ROBOT_TARGETS)} robots (one target colour each), got {args.robots}",
                             file="--robots")
    if args.foxglove is not None:
        from epuck_viz.live_view import check_port    # heavy: loads foxglove, rclpy
        check_port(args.foxglove)


def check_names(args: argparse.Namespace) -> None:
    if args.namespace and not NAMESPACE.fullmatch(args.namespace if args.namespace.startswith("/")
                                                  else "/" + args.namespace):
        raise InputError(f"'{args.namespace}' is not a ROS namespace (names of letters, digits and _, not "
                         f"starting with a digit, separated by /)", file="--namespace")
    if args.target_color and color_problem(args.target_color):
        raise InputError(color_problem(args.target_color), file="--target-color")
    if args.nodes is not None:
        known = [spec.name for spec in SYSTEM]
        unknown = [n for n in args.nodes if n not in known]
        if unknown or not args.nodes:
            what = f"unknown node {unknown[0]!r}{did_you_mean(unknown[0], known)}" if unknown else "no node given"
            raise InputError(f"{what}; the system's nodes are {', '.join(known)}", file="--nodes")
    executor_kind()


def check_outputs(args: argparse.Namespace) -> None:
    """--report and --record: folders that can be made, their nearest existing parent
    shown to take a file."""
    if args.report:
        atomic.check_folder(args.report, "--report")
    if args.record:
        check_new_bag(args.record, "--record")


def check_inputs(args: argparse.Namespace) -> None:
    if args.params_file:
        check_params_file(args.params_file)
    if args.world:
        if not Path(args.world).is_file():
            raise InputError("no such file", file=args.world)
        world = World(load_world(args.world), seed=args.seed)       # as the simulator will build it
        check_targets(args.world, world.config)


def supervise(children: list[Child], monitor, starter: Starter | None, executor, args, stop: threading.Event) -> int:
    """Spin the monitor and keep the children running until the run is over; returns 0, or
    the exit code when a node cannot be kept running (2: it stopped on bad input).  No
    starter when the simulator is not one of the children (it runs elsewhere)."""
    while not stop.is_set():
        executor.spin_once(timeout_sec=0.05)
        if starter is not None:
            starter.poll(children[0])
        if args.until_target and monitor.all_reached:
            times = ", ".join(f"{n + ' ' if n else ''}at t = {o.time_to_target_s:.2f} s" for n, o in monitor.outcomes.items())
            say("launch", f"target reached {times}")
            return 0
        if args.duration is not None and monitor.sim_time >= args.duration:
            say("launch", f"{args.duration:g} s of sim time done")
            return 0
        for child in children:
            if child.alive():
                continue
            now = time.monotonic()
            if child.died_at is None:
                child.died_at = now
                verdict, delay = after_exit(child.proc.returncode, child.restarts, args.respawn)
                code = child.proc.returncode
                if verdict == "bad input":
                    say("launch", f"{child.name} stopped on bad input: {child.last_error or 'exit code 2'}")
                    return BAD_INPUT
                if verdict == "give up":
                    say("launch", f"{child.name} exited with code {code} after {child.restarts} restarts: giving up")
                    return 1
                what = "was not restarted (--no-respawn)" if verdict == "leave" else f"restarting it in {delay:g} s"
                say("launch", f"{child.name} exited with code {code}; {what}")
            verdict, delay = after_exit(child.proc.returncode, child.restarts, args.respawn)
            if verdict == "restart" and now - child.died_at >= delay:
                child.restarts += 1
                child.start()
                if child is children[0] and starter is not None:
                    starter.reset()          # a new simulator starts paused again
    return 0


def after_exit(code: int, restarts: int, respawn: bool) -> tuple[str, float]:
    """What to do about a node that exited: ("bad input" | "give up" | "leave" | "restart",
    wall s to wait before the restart).  Bad input is not retried; restarts back off."""
    if code == BAD_INPUT:
        return "bad input", 0.0
    if not respawn:
        return "leave", 0.0
    if restarts >= MAX_RESPAWNS:
        return "give up", 0.0
    return "restart", RESPAWN_DELAY * 2 ** restarts


def generated_world(n: int, seed: int, folder: Path) -> Path:
    """The world of `--robots N`, written into `folder`: a 1 m arena for one or two robots,
    1.5 m for more."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"robots_{n}_seed_{seed}.yml"
    path.write_text(robots_world(n, seed, comment=f"{n} e-pucks, each with a target block of its own colour, "
                                                  f"placed from seed {seed} (python -m epuck_bringup --robots {n} "
                                                  f"--seed {seed})"))
    return path


def start_recorder(args, executor):
    """The recorder of `--record`, in the launcher's process, on sim time."""
    from epuck_tools.recorder_node import Recorder    # heavy: loads rclpy
    recorder = Recorder(args.record, namespace=args.namespace or None)
    executor.add_node(recorder)
    return recorder


def stop_children(children: list[Child]) -> None:
    for child in reversed(children):
        child.stop()
    deadline = time.monotonic() + STOP_GRACE
    for child in reversed(children):
        child.wait(deadline)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.executor:
        os.environ[EXECUTOR_ENV] = args.executor      # the children inherit it
    try:
        check_args(args)
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    # what the run writes for its nodes (a namespaced parameter file, --robots' world): gone with the run
    with tempfile.TemporaryDirectory(prefix="epuck_launch_") as scratch:
        args.scratch = scratch
        return launch(args)


def launch(args: argparse.Namespace) -> int:
    """The run of checked `args`: the children, the monitor, the report; the exit code."""
    from epuck_bringup.monitor import RunMonitor    # heavy: loads rclpy
    prepare(args)
    stop = SignalStop()
    import rclpy                                      # heavy: once the arguments are known good
    from rclpy.signals import SignalHandlerOptions
    config = World(load_world(args.world), seed=args.seed).config       # robots placed as the simulator will
    children = node_commands(args, config)
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    monitor = RunMonitor(args.world or "default", args.seed, tuple(r.name for r in config.robots),
                         until_s=args.duration, until_target=args.until_target,
                         namespace=args.namespace or None)
    executor = make_executor()
    executor.add_node(monitor)
    try:
        view = start_view(args, executor)
    except InputError as err:
        executor.shutdown()
        monitor.destroy_node()
        rclpy.try_shutdown()
        print(f"error: {err}", file=sys.stderr)
        return 2
    recorder = start_recorder(args, executor) if args.record else None
    failed = 0
    try:
        failed = run_children(children, monitor, executor, args, stop, recorder)
    finally:
        if stop.received:
            say("launch", f"{signal.Signals(stop.received[0]).name}: stopping every node")
        stop_children(children)
        shut_down(executor, monitor, view, recorder)
    return finish(args, monitor, children, failed)


def prepare(args: argparse.Namespace) -> None:
    """The run's namespace made absolute, --robots' generated world (in the report's folder,
    to be kept with it, or the run's scratch folder), DDS kept local."""
    if args.namespace and not args.namespace.startswith("/"):
        args.namespace = "/" + args.namespace
    if args.robots is not None:
        args.world = str(generated_world(args.robots, args.seed, Path(args.report or args.scratch)))
        say("launch", f"{args.robots} robots in a generated world: {args.world}")
    keep_dds_local(DEFAULT_DOMAIN)
    say("launch", f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']}, "
                  f"ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']}")


class SignalStop:
    """Ctrl-C and SIGTERM set `event` (and are noted in `received`): the run loop stops and
    the launcher stops its children."""

    def __init__(self) -> None:
        self.event = threading.Event()
        self.received: list[int] = []
        signal.signal(signal.SIGINT, self.on_signal)
        signal.signal(signal.SIGTERM, self.on_signal)

    def on_signal(self, signum, frame) -> None:
        # Only note it: the handler runs between two bytecodes of the main thread, which may
        # be holding the print lock right then.
        self.received.append(signum)
        self.event.set()


def start_view(args: argparse.Namespace, executor):
    """The Foxglove live view of `--foxglove`, on the launcher's executor, or None."""
    from epuck_viz.live_view import start    # heavy: loads foxglove, rclpy
    if args.foxglove is None:
        return None
    view = start(args.world, args.seed, args.foxglove, args.foxglove_host, args.namespace)
    executor.add_node(view)
    say("launch", f"Foxglove live view: ws://{args.foxglove_host}:{view.port}")
    return view


def run_children(children: list[Child], monitor, executor, args, stop: SignalStop, recorder) -> int:
    """Start every child and supervise them until the run is over (see `supervise`)."""
    for child in children:
        child.start()
    starter = (Starter(monitor, outputs_for(run_options(args)), recorder)
               if children and children[0].name == SYSTEM[0].package else None)
    if starter is None:
        say("launch", f"{SYSTEM[0].name} runs elsewhere: following its run on the topics")
    return supervise(children, monitor, starter, executor, args, stop.event)


def shut_down(executor, monitor, view, recorder) -> None:
    """After the children: what the simulator sent last, the monitor's outcome, the view
    and the recording closed, then rclpy."""
    import rclpy
    for _ in range(5):                   # drain what the simulator sent last
        executor.spin_once(timeout_sec=0.01)
    monitor.finish()
    if view is not None:
        executor.remove_node(view)
        view.destroy_node()
    if recorder is not None:
        executor.remove_node(recorder)
        bag_path = recorder.close()
        say("launch", f"recorded {sum(recorder.bag.counts.values())} messages on "
                      f"{len(recorder.bag.counts)} topics into {bag_path}")
        recorder.destroy_node()
    executor.shutdown()
    monitor.destroy_node()
    rclpy.try_shutdown()


def finish(args: argparse.Namespace, monitor, children: list[Child], failed: int) -> int:
    """The summary lines and the report; the launcher's exit code."""
    if failed == BAD_INPUT:
        print(next((c.last_error for c in children if c.last_error), "error: a node stopped on bad input"),
              file=sys.stderr)
        return BAD_INPUT
    for name, o in monitor.outcomes.items():
        say("launch", (f"{name}: " if name else "") + summary_line(o))
    if failed:
        return failed
    if args.report:
        metrics, picture = write_report(Path(args.report), monitor.outcomes, args.world, args.seed)
        say("launch", f"wrote {metrics}, {Path(args.report) / 'trajectory.json'} and the picture {picture}")
    return 1 if args.until_target and not monitor.all_reached else 0
