"""The one `main()` every node shares: set-up, spin, clean shutdown, exit codes; and the
executor every node, the launcher's monitor and the in-process runner spin on."""
from __future__ import annotations

import faulthandler
import os
import signal
import sys
import threading
from typing import Callable

from epuck_common.ros_env import DEFAULT_DOMAIN, keep_dds_local
from safeio.errors import InputError

# rclpy's EventsExecutor (C++) hands a message to its callback in a fraction of the time
# the Python SingleThreadedExecutor takes.  EPUCK_EXECUTOR=single switches back.
EXECUTOR_ENV = "EPUCK_EXECUTOR"
EXECUTORS = ("events", "single")
STOP_GRACE = 3.0             # wall s a node gets to stop after Ctrl-C or SIGTERM


def quiet_start() -> None:
    """Called first by every node's `__main__`: a SIGINT while the node is still importing
    (Ctrl-C, or the launcher stopping a run that another node refused to start) exits at
    once and quietly (130).  Nothing is open yet, and an exception raised there could
    surface inside a C extension's import as that import's own traceback.  `run_node`
    installs the handler that stops the spin loop."""
    signal.signal(signal.SIGINT, lambda signum, frame: os._exit(130))


def executor_kind() -> str:
    kind = os.environ.get(EXECUTOR_ENV, "events") or "events"
    if kind not in EXECUTORS:
        raise InputError(f"use one of {', '.join(EXECUTORS)}", file=f"{EXECUTOR_ENV}={kind!r}")
    return kind


def make_executor(context=None, kind: str | None = None):
    """An executor of the chosen kind (default: $EPUCK_EXECUTOR, else events)."""
    kind = kind or executor_kind()
    if kind == "events":
        from rclpy.experimental import EventsExecutor
        # It turns on faulthandler for sys.stderr, which must then be a real file (it is
        # not under a capturing test runner or a notebook).
        saved = sys.stderr
        try:
            saved.fileno()
        except (AttributeError, OSError, ValueError):
            sys.stderr = sys.__stderr__
        try:
            return EventsExecutor(context=context)
        finally:
            sys.stderr = saved
    from rclpy.executors import SingleThreadedExecutor
    return SingleThreadedExecutor(context=context)


def run_node(make_node: Callable[[], object], args=None) -> int:
    """Start a node and spin it until Ctrl-C, SIGTERM, shutdown or its `finished` turns true.

    Bad input found at start (a missing or malformed world or network file, an unknown
    executor) is one line on stderr and exit code 2, without a traceback.
    """
    keep_dds_local(DEFAULT_DOMAIN)
    import rclpy                         # heavy: only once the node is really to start
    from rclpy.signals import SignalHandlerOptions
    try:
        kind = executor_kind()
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    stop = GracefulStop()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stop.install()
    node = _make(make_node)
    if node is None:
        rclpy.try_shutdown()
        return 2
    try:
        _spin(node, kind, stop.stopping)
    finally:
        stop.stopped.set()
    return 0


class GracefulStop:
    """Ctrl-C and SIGTERM only set a flag that the spin loop checks.  rclpy's own handler
    raises KeyboardInterrupt wherever the main thread happens to be, and inside a
    message's deserialisation that surfaces as a RuntimeError from pybind11 and a
    traceback; a node stopped by its launcher at full speed hits that race often."""

    def __init__(self) -> None:
        self.stopping = threading.Event()
        self.stopped = threading.Event()

    def install(self) -> None:
        signal.signal(signal.SIGINT, self.on_signal)
        signal.signal(signal.SIGTERM, self.on_signal)

    def on_signal(self, signum, frame) -> None:
        if not self.stopping.is_set():
            self.stopping.set()
            threading.Thread(target=self.force_exit, daemon=True).start()
            # That thread needs the GIL, and a call stuck in C++ can hold it (a node's DDS
            # endpoints being torn down): faulthandler's watchdog is a C thread that exits
            # (code 1) without it, a second later; its thread dump is not wanted.
            faulthandler.dump_traceback_later(STOP_GRACE + 1.0, exit=True, file=open(os.devnull, "w"))

    def force_exit(self) -> None:
        # A callback that never returns (a bug, a huge input) must not keep the node alive.
        if not self.stopped.wait(STOP_GRACE):
            print(f"error: still busy in a callback {STOP_GRACE:g} s after the signal: exiting", file=sys.stderr,
                  flush=True)
            os._exit(1)


def _make(make_node: Callable[[], object]):
    """The node, or None after printing the one line of bad input it was refused for."""
    from rclpy.exceptions import ParameterException
    try:
        return make_node()
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
    except ParameterException as err:
        # rclpy's own parameters (use_sim_time) are declared inside Node.__init__, before
        # any of ours: a wrong type there is bad input too ("...: use_sim_time")
        message, _, name = str(err).rpartition(": ")
        package = getattr(make_node, "__module__", "node").split(".")[0]       # what `python -m` started
        print(f"error: {package} parameters: {name}: {message}", file=sys.stderr)
    return None


def _spin(node, kind: str, stopping: threading.Event) -> None:
    import rclpy
    from rclpy.executors import ExternalShutdownException
    executor = make_executor(kind=kind)
    executor.add_node(node)
    try:
        while rclpy.ok() and not stopping.is_set() and not getattr(node, "finished", False):
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        # Out of the executor before it stops and the node goes: the events executor keeps
        # the node's subscriptions' callbacks registered with DDS until the node is removed.
        executor.remove_node(node)
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
