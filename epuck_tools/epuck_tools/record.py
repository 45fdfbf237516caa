"""`python -m epuck_tools.record DIR [TOPIC...]`: record a running system, as `ros2 bag record`.

    python -m epuck_tools.record out/run1                 # every topic (ros2 bag record -a)
    python -m epuck_tools.record out/run1 ps0 cmd_vel     # only these (and /tf from odom + truth)
    python -m epuck_tools.record out/run1 --duration 30   # stop after 30 s of sim time

Joins the system on its domain (42, LOCALHOST, unless set) and writes a rosbag2 folder
with MCAP storage until Ctrl-C (or --duration).  DIR must not exist yet.  Read it with
`ros2 bag info DIR` on a ROS install, Foxglove, or `python -m epuck_bringup.replay DIR`.
"""
from __future__ import annotations

import argparse
import math
import sys

from epuck_common import topics
from epuck_common.node_main import run_node
from epuck_common.ros_env import DEFAULT_DOMAIN, keep_dds_local
from epuck_tools import bag
from safeio.errors import InputError


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m epuck_tools.record", description=__doc__.splitlines()[0])
    p.add_argument("bag", metavar="DIR", help="the bag folder to create")
    p.add_argument("topics", nargs="*", metavar="TOPIC", help="topics to record (default: all)")
    p.add_argument("--duration", type=float, help="stop after this many seconds of the recorder's clock, counted "
                                                  "from the first message (with TOPICs: once each has sent one); "
                                                  "messages stamped before the end that are still on their way "
                                                  "are taken for 0.3 s of wall time more")
    p.add_argument("--namespace", default="", help="relative topic names are resolved in this namespace")
    p.add_argument("--wall-time", action="store_true",
                   help="stamp messages with wall time (default: sim time from /clock, which is then recorded too)")
    return p


def main(argv: list[str] | None = None) -> int:
    from epuck_tools.recorder_node import Recorder    # heavy: loads rclpy
    args = build_parser().parse_args(argv)
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        print(f"error: --duration: must be a positive number of seconds, got {args.duration}", file=sys.stderr)
        return 2

    try:
        bag.check_new_bag(args.bag)
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    keep_dds_local(DEFAULT_DOMAIN)

    wanted = None
    if args.topics:
        wanted = list(args.topics) + ([] if args.wall_time or topics.CLOCK in args.topics else [topics.CLOCK])

    def make():
        return Recorder(args.bag, wanted, args.duration, sim_time=not args.wall_time,
                        namespace=args.namespace or None)
    return run_node(make)


if __name__ == "__main__":
    sys.exit(main())
