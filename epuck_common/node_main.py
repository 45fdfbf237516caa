"""The one `main()` every node shares: set-up, spin, clean shutdown, exit codes."""
from __future__ import annotations

import signal
import sys
import threading
from typing import Callable

from .ros_env import keep_dds_local


def run_node(make_node: Callable[[], object], args=None) -> int:
    """Start a node and spin it until Ctrl-C, SIGTERM or shutdown.

    Bad input found at start (a missing or malformed world or network file) is one line on
    stderr and exit code 2, without a traceback.

    Ctrl-C and SIGTERM only set a flag that the spin loop checks.  rclpy's own handler
    raises KeyboardInterrupt wherever the main thread happens to be, and inside a
    message's deserialisation that surfaces as a RuntimeError from pybind11 and a
    traceback; a node stopped by its launcher at full speed hits that race often.
    """
    keep_dds_local()
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    from rclpy.signals import SignalHandlerOptions

    from ann_core.errors import AnnInputError

    stopping = threading.Event()

    def on_signal(signum, frame) -> None:
        stopping.set()

    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    try:
        node = make_node()
    except AnnInputError as err:
        print(f"error: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while rclpy.ok() and not stopping.is_set():
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
