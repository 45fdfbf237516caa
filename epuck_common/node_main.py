"""The one `main()` every node shares: set-up, spin, clean shutdown, exit codes."""
from __future__ import annotations

import sys
from typing import Callable

from .ros_env import keep_dds_local


def run_node(make_node: Callable[[], object], args=None) -> int:
    """Start a node and spin it until Ctrl-C or shutdown.

    Bad input found at start (a missing or malformed world or network file) is one line on
    stderr and exit code 2, without a traceback.
    """
    keep_dds_local()
    import rclpy
    from rclpy.executors import ExternalShutdownException

    from ann_core.errors import AnnInputError

    rclpy.init(args=args)
    try:
        node = make_node()
    except AnnInputError as err:
        print(f"error: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
