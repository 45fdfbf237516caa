"""`python -m epuck_tools.graph`: look at a running system without a ROS install.

The `ros2` command line does not install from PyPI; these are the commands a ROS user
reaches for first, with their output laid out as `ros2` lays it out:

    python -m epuck_tools.graph nodes                 # ros2 node list
    python -m epuck_tools.graph topics [-t]           # ros2 topic list [-t]
    python -m epuck_tools.graph hz TOPIC [--duration S]     # ros2 topic hz
    python -m epuck_tools.graph echo TOPIC [--once]   # ros2 topic echo
    python -m epuck_tools.graph info NODE             # ros2 node info

Same domain and discovery range as the launcher (42, LOCALHOST, unless set).  The
inspecting node is hidden (its name starts with `_`), as ros2's own are.
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import time

from epuck_common.node_main import make_executor
from epuck_common.ros_env import DEFAULT_DOMAIN, keep_dds_local
from epuck_tools.topic_tap import message_class  # noqa: F401  (the Python class of a type name)

DISCOVERY = 10.0         # wall s at most to let the graph fill in before answering
STABLE = 3.5             # ... it has, once nothing new has appeared for this long (measured:
                         # the last participant can take 3 s to show up on this machine)
UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"     # rmw's node name for an endpoint whose node is not known yet


def to_yaml(msg, indent: str = "") -> str:
    """A message as `ros2 topic echo` prints it: YAML, nested messages indented."""
    lines = []
    for field in msg.get_fields_and_field_types():
        value = getattr(msg, field)
        if hasattr(value, "get_fields_and_field_types"):
            lines.append(f"{indent}{field}:")
            lines.append(to_yaml(value, indent + "  "))
        elif isinstance(value, (list, tuple)) or hasattr(value, "tolist"):
            items = list(value.tolist() if hasattr(value, "tolist") else value)
            if items and hasattr(items[0], "get_fields_and_field_types"):
                lines.append(f"{indent}{field}:")
                for item in items:
                    body = to_yaml(item, indent + "  ").splitlines()
                    lines.append(f"{indent}- {body[0].strip()}")
                    lines += [f"{indent}  {b}" for b in body[1:]]
            elif not items:
                lines.append(f"{indent}{field}: []")
            elif len(items) > 64:
                lines.append(f"{indent}{field}: '<sequence of {len(items)} values>'")
            else:
                lines.append(f"{indent}{field}:")
                lines += [f"{indent}- {_scalar(v)}" for v in items]
        else:
            lines.append(f"{indent}{field}: {_scalar(value)}")
    return "\n".join(lines)


def _scalar(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return ".inf" if v == math.inf else "-.inf" if v == -math.inf else ".nan" if v != v else repr(v)
    if isinstance(v, str):
        return repr(v) if (not v or v.strip() != v or ":" in v) else v
    return str(v)


class Inspector:
    def __init__(self, wait: float = DISCOVERY) -> None:
        import rclpy
        from rclpy.signals import SignalHandlerOptions

        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)     # Ctrl-C: KeyboardInterrupt
        self.node = rclpy.create_node("_epuck_inspect")
        self.executor = make_executor()
        self.executor.add_node(self.node)
        self.settle(wait)

    def settle(self, most: float) -> None:
        """Spin until the graph is complete, or `most` s have passed.  Without a daemon,
        discovery takes a second or two: endpoints are seen before the nodes they belong to
        (their node name is unknown until then), and nodes appear one by one.  Complete:
        every endpoint seen has its node, and nothing has changed for STABLE s."""
        start = last_change = time.monotonic()
        seen = None
        while time.monotonic() - start < most:
            topics = sorted(n for n, _ in self.node.get_topic_names_and_types())
            owners = [e.node_name for t in topics for e in
                      self.node.get_publishers_info_by_topic(t) + self.node.get_subscriptions_info_by_topic(t)]
            now_seen = (set(self.node.get_node_names_and_namespaces()), tuple(topics), len(owners))
            if now_seen != seen:
                seen, last_change = now_seen, time.monotonic()
            elif time.monotonic() - last_change >= STABLE and UNKNOWN_NODE not in owners:
                return
            self.spin(0.1)

    def spin(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(0.0, end - time.monotonic())))

    def close(self) -> None:
        import rclpy
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown()

    # ---- the commands --------------------------------------------------------------------
    def nodes(self) -> list[str]:
        names = self.node.get_node_names_and_namespaces()
        return sorted(f"{ns.rstrip('/')}/{n}" for n, ns in names if not n.startswith("_"))

    def topics(self, types: bool) -> list[str]:
        return [f"{name} [{', '.join(t)}]" if types else name
                for name, t in sorted(self.node.get_topic_names_and_types())]

    def topic_type(self, topic: str) -> str:
        for name, types in self.node.get_topic_names_and_types():
            if name == topic:
                return types[0]
        raise LookupError(f"topic {topic} is not being published (see `topics`)")

    def subscribe(self, topic: str, callback) -> None:
        from rclpy.qos import qos_profile_sensor_data  # best effort: matches any publisher
        self.node.create_subscription(message_class(self.topic_type(topic)), topic, callback,
                                      qos_profile_sensor_data)

    def info(self, full_name: str) -> str:
        ns, _, name = full_name.rpartition("/")
        ns = ns or "/"
        if (name, ns) not in self.node.get_node_names_and_namespaces():
            raise LookupError(f"node {full_name} is not in the graph (see `nodes`)")
        sections = [("Subscribers", self.node.get_subscriber_names_and_types_by_node(name, ns)),
                    ("Publishers", self.node.get_publisher_names_and_types_by_node(name, ns)),
                    ("Service Servers", self.node.get_service_names_and_types_by_node(name, ns))]
        out = [full_name]
        for title, entries in sections:
            out.append(f"  {title}:")
            out += [f"    {topic}: {', '.join(types)}" for topic, types in sorted(entries)]
        return "\n".join(out)


def hz_line(stamps: list[float]) -> str:
    """`ros2 topic hz`'s report for the arrival times seen so far."""
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    mean = statistics.fmean(gaps)
    return (f"average rate: {1 / mean:.3f}\n\tmin: {min(gaps):.3f}s max: {max(gaps):.3f}s "
            f"std dev: {statistics.pstdev(gaps):.5f}s window: {len(stamps)}")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m epuck_tools.graph",
                                description="ros2 node/topic inspection for a pip-only install")
    p.add_argument("--wait", type=float, default=DISCOVERY,
                   help=f"s of discovery at most, before answering (default {DISCOVERY:g})")
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("nodes", help="ros2 node list")
    t = sub.add_parser("topics", help="ros2 topic list")
    t.add_argument("-t", "--show-types", action="store_true", help="with each topic's type")
    h = sub.add_parser("hz", help="ros2 topic hz")
    h.add_argument("topic")
    h.add_argument("--duration", type=float, help="stop after this many wall seconds (default: Ctrl-C)")
    e = sub.add_parser("echo", help="ros2 topic echo")
    e.add_argument("topic")
    e.add_argument("--once", action="store_true", help="print one message and exit")
    i = sub.add_parser("info", help="ros2 node info")
    i.add_argument("node")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if not (math.isfinite(args.wait) and 0 <= args.wait <= 60):
        print("error: --wait: must be 0..60 s", file=sys.stderr)
        return 2
    keep_dds_local(DEFAULT_DOMAIN)
    ins = Inspector(args.wait)
    try:
        if args.command == "nodes":
            print("\n".join(ins.nodes()))
        elif args.command == "topics":
            print("\n".join(ins.topics(args.show_types)))
        elif args.command == "info":
            print(ins.info(args.node))
        elif args.command == "echo":
            got: list = []
            ins.subscribe(args.topic, got.append)
            while True:
                ins.spin(0.05)
                for msg in got:
                    print(to_yaml(msg) + "\n---", flush=True)
                    if args.once:
                        return 0
                got.clear()
        elif args.command == "hz":
            stamps: list[float] = []
            ins.subscribe(args.topic, lambda _m: stamps.append(time.monotonic()))
            start = time.monotonic()
            while args.duration is None or time.monotonic() - start < args.duration:
                ins.spin(1.0)
                print(hz_line(stamps[-10_000:]) if len(stamps) > 1 else "no new messages", flush=True)
    except LookupError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        pass
    finally:
        ins.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
