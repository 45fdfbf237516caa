"""`python -m epuck_bringup.replay DIR`: play a recorded run's sensor data into the
controller nodes and compare their cmd_vel with the recorded one.

    python -m epuck_bringup.replay out/run1                               # the shipped networks
    python -m epuck_bringup.replay out/run1 --avoid-network my.net.yml    # a retrained one
    python -m epuck_bringup.replay out/run1 --plot out/run1.png --json out/run1.json

The way to check that a retrained network still behaves on a recorded run.  The avoid,
seek and arbiter nodes (the same classes the launcher starts) run in this process on sim
time, on a private ROS domain of their own so that a running system is not disturbed.
Each recorded frame (/clock, then the IR ranges, the camera, odometry, as recorded) is
played once, in lockstep: the next frame goes out when the controllers have answered.
Exit code 0 when every command agrees within --tolerance, 1 when some do not, 2 for a bad
bag or file.
"""
from __future__ import annotations

import argparse
import io
import json
import math
import os
import sys
import time
from pathlib import Path

from epuck_bringup.params_file import check_params_file
from epuck_bringup.system import SYSTEM, RunOptions
from epuck_common import qos, topics
from epuck_common.conversions import stamp_ns
from epuck_common.node_main import make_executor
from epuck_common.ros_env import private_domain
from epuck_control.avoid import AvoidanceLayer
from epuck_control.seek import SeekLayer
from epuck_tools import bag_frames
from safeio import atomic
from safeio.errors import InputError
from safeio.yamlfile import read_yaml

ANSWER_TIMEOUT = 2.0         # wall s to wait for the controllers' answer to one frame
DISCOVERY_TIMEOUT = 30.0     # wall s for the player and the controllers to find each other


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m epuck_bringup.replay", description=__doc__.splitlines()[0])
    p.add_argument("bag", metavar="DIR", help="a rosbag2 folder recorded with --record or epuck_tools.record")
    p.add_argument("--avoid-network", help="avoidance network file (default: the shipped one)")
    p.add_argument("--seek-network", help="seek network file (default: the shipped one)")
    p.add_argument("--params-file", help="ROS 2 parameter file for the controller nodes (keyed by node name)")
    p.add_argument("--tolerance", type=float, default=1e-9,
                   help="largest difference in v (m/s) and w (rad/s) that counts as agreeing (default 1e-9)")
    p.add_argument("--plot", metavar="PNG", help="draw recorded and replayed commands over time")
    p.add_argument("--json", metavar="FILE", help="write the comparison as JSON")
    return p


def check_args(args) -> None:
    """Every input checked before anything runs (InputError otherwise)."""

    if not (math.isfinite(args.tolerance) and args.tolerance >= 0):
        raise InputError(f"must be a number >= 0, got {args.tolerance}", file="--tolerance")
    if args.avoid_network is not None:
        AvoidanceLayer.from_file(args.avoid_network)     # raises InputError naming the file
    if args.seek_network is not None:
        SeekLayer.from_file(args.seek_network)
    if args.params_file:
        check_params_file(args.params_file)
    if args.plot:
        atomic.check_target(args.plot, "--plot", ".png")
    if args.json:
        atomic.check_target(args.json, "--json")


def node_parameters(args, stamped: bool) -> dict[str, dict]:
    """Parameters of each controller node: the params file, then this command's options."""

    run = RunOptions(rtf=0.0, lockstep=True, cmd_vel_stamped=stamped)
    out = {spec.name: spec.parameters(run) for spec in SYSTEM if spec.sim_time}
    if args.params_file:
        for key, body in read_yaml(args.params_file).data.items():
            name = str(key).rsplit("/", 1)[-1]
            for spec_name in out:
                if name in (spec_name, "**"):
                    out[spec_name] = {**body["ros__parameters"], **out[spec_name]}
    if args.avoid_network:
        out["avoid_node"]["network"] = str(Path(args.avoid_network).resolve())
    if args.seek_network:
        out["seek_node"]["network"] = str(Path(args.seek_network).resolve())
    return out


class Player:
    """Publishes the recorded frames and takes the controllers' commands (a plain object on
    a node, so the node stays the standard rclpy Node)."""

    def __init__(self, node, recording) -> None:
        from epuck_tools.topic_tap import message_class    # heavy: loads rclpy
        from geometry_msgs.msg import Twist, TwistStamped
        from rosgraph_msgs.msg import Clock


        self.node, self.rec = node, recording
        self.stamped = recording.cmd_vel_type.endswith("TwistStamped")
        self.clock_pub = node.create_publisher(Clock, topics.CLOCK, qos.CLOCK)
        self.pubs = {t: node.create_publisher(message_class(m), t, qos.RELIABLE)
                     for t, m in recording.topic_types.items() if t != topics.CLOCK}
        self.answers = 0
        self.last: tuple[int | None, tuple[float, float]] | None = None
        self.cmd_sub = node.create_subscription(TwistStamped if self.stamped else Twist,
                                 f"{recording.namespace}/{topics.CMD_VEL}", self._on_cmd, qos.RELIABLE)
        self.ir0 = self.pubs[f"{recording.namespace}/{topics.IR['ps0']}"]
        self.camera = self.pubs[f"{recording.namespace}/{topics.CAMERA_IMAGE}"]

    def _on_cmd(self, msg) -> None:
        twist = msg.twist if self.stamped else msg
        t = stamp_ns(msg.header.stamp) if self.stamped else None
        self.answers += 1
        self.last = (t, (twist.linear.x, twist.angular.z))

    def connected(self) -> bool:
        return (self.ir0.get_subscription_count() > 0 and self.camera.get_subscription_count() > 0
                and self.cmd_sub.get_publisher_count() > 0)

    def play(self, frame) -> None:
        self.clock_pub.publish(frame.clock)
        for topic, _, raw in frame.messages:
            self.pubs[topic].publish(raw)


def replay(recording, params: dict[str, dict], context, progress=None) -> dict[int, tuple[float, float]]:
    """Play every frame into fresh controller nodes; the command answering each frame."""
    from rclpy.parameter import Parameter


    ex = make_executor(context)
    nodes = []
    try:
        for spec in SYSTEM:
            if spec.name in params:
                overrides = [Parameter(k, value=v) for k, v in params[spec.name].items()]
                nodes.append(spec.load()(context=context, parameter_overrides=overrides,
                                         namespace=recording.namespace or None))
                ex.add_node(nodes[-1])
        from rclpy.node import Node
        host = Node("epuck_replay", context=context)
        nodes.append(host)
        ex.add_node(host)
        player = Player(host, recording)
        deadline = time.monotonic() + DISCOVERY_TIMEOUT
        while not player.connected():
            if time.monotonic() > deadline:
                raise RuntimeError("the controller nodes did not connect to the player")
            ex.spin_once(timeout_sec=0.05)
        answers: dict[int, tuple[float, float]] = {}
        for i, frame in enumerate(recording.frames):
            before = player.answers
            player.play(frame)
            deadline = time.monotonic() + ANSWER_TIMEOUT
            while time.monotonic() < deadline:
                ex.spin_once(timeout_sec=0.05)
                if player.answers > before and (not player.stamped or player.last[0] == frame.t_ns):
                    answers[frame.t_ns] = player.last[1]
                    break
            if progress:
                progress(i + 1)
        return answers
    finally:
        for node in reversed(nodes):
            ex.remove_node(node)
            node.destroy_node()
        ex.shutdown()


def summary(path, c, tolerance: float) -> str:
    share = 100.0 * c.agree / c.compared if c.compared else 0.0
    return (f"replay of {path}: {c.frames} frames played, {c.compared} commands compared, {c.agree} agree "
            f"within {tolerance:g} ({share:.1f} %); max |dv| {c.max_dv:.3g} m/s, max |dw| {c.max_dw:.3g} rad/s"
            + (f"; {c.missing} frames not answered" if c.missing else ""))


def draw(path: Path, recording, replayed: dict, comparison) -> Path:
    """Recorded and replayed v and w against sim time; disagreements marked."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rec = recording.commands
    new = sorted(replayed.items())
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for ax, i, label, unit in ((axes[0], 0, "linear velocity v", "m/s"), (axes[1], 1, "angular velocity w", "rad/s")):
        ax.plot([k * 1e-9 for k, _ in rec], [c[i] for _, c in rec], color="0.6", lw=3, label="recorded")
        ax.plot([k * 1e-9 for k, _ in new], [c[i] for _, c in new], color="tab:blue", lw=1, label="replayed")
        bad = comparison.disagreements
        if bad:
            ax.scatter([t for t, _, _ in bad], [r[i] for _, _, r in bad], color="tab:red", s=12, zorder=3,
                       label="replayed, disagreeing")
        ax.set_ylabel(f"{label} ({unit})")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[1].set_xlabel("sim time (s)")
    share = 100.0 * comparison.agree / comparison.compared if comparison.compared else 0.0
    fig.suptitle(f"cmd_vel replayed against {recording.path.name}: {comparison.agree} of "
                 f"{comparison.compared} agree ({share:.1f} %)")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return atomic.write_bytes(path, buf.getvalue())


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    try:
        check_args(args)
        recording = bag_frames.load(args.bag)
        params = node_parameters(args, recording.cmd_vel_type.endswith("TwistStamped"))
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    # The player and the controllers talk on a domain of their own: never into a running system.
    os.environ["ROS_DOMAIN_ID"] = private_domain()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    import rclpy
    from rclpy.context import Context
    from tqdm import tqdm

    context = Context()
    rclpy.init(context=context)
    bar = tqdm(total=len(recording.frames), unit="frame", desc="replay", disable=None, file=sys.stderr)
    try:
        replayed = replay(recording, params, context, progress=lambda n: bar.update(n - bar.n))
    except KeyboardInterrupt:
        print("replay: interrupted", file=sys.stderr)
        return 130
    finally:
        bar.close()
        rclpy.try_shutdown(context=context)
    c = bag_frames.compare_commands(recording.commands, replayed, [f.t_ns for f in recording.frames], args.tolerance,
                         exact=recording.cmd_vel_type.endswith("TwistStamped"))
    print(summary(args.bag, c, args.tolerance))
    for t, r, n in c.disagreements[:5]:
        print(f"  frame t = {t:.3f} s: recorded v {r[0]:.6g} w {r[1]:.6g}, replayed v {n[0]:.6g} w {n[1]:.6g}")
    if len(c.disagreements) > 5:
        print(f"  ... and {len(c.disagreements) - 5} more")
    if args.json:
        atomic.write_text(args.json, json.dumps({
            "bag": str(args.bag), "frames": c.frames, "compared": c.compared, "agree": c.agree,
            "missing": c.missing, "tolerance": args.tolerance, "max_dv": c.max_dv, "max_dw": c.max_dw,
            "disagreements": [{"t_s": round(t, 6), "recorded": list(r), "replayed": list(n)}
                              for t, r, n in c.disagreements]}, indent=2) + "\n")
    if args.plot:
        print(f"wrote {draw(Path(args.plot), recording, replayed, c)}")
    return 0 if c.ok else 1


if __name__ == "__main__":
    sys.exit(main())
