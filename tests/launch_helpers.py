"""Running `python -m epuck_bringup` from a test and reading what it says."""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time


class Launched:
    def __init__(self, *args: str, domain: str | None = None, env: dict | None = None) -> None:
        """`domain`: a ROS_DOMAIN_ID of the run's own (a run whose result is compared bit for
        bit: nothing left over from another test can reach it); default the tests' domain,
        where the test's own nodes can join it.  `env`: more environment variables."""
        self.lines: list[str] = []
        self._cond = threading.Condition()
        env = dict(os.environ, **(env or {}))
        if domain is not None:
            env["ROS_DOMAIN_ID"] = domain
        self.proc = subprocess.Popen([sys.executable, "-m", "epuck_bringup", *args], stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, text=True, bufsize=1,
                                     env=env)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            with self._cond:
                self.lines.append(line.rstrip("\n"))
                self._cond.notify_all()

    def wait_for(self, pattern: str, timeout: float = 60.0, after: int = 0) -> re.Match:
        """The first line (from index `after`) matching pattern; fails the test on timeout."""
        rx = re.compile(pattern)
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                for i, line in enumerate(self.lines[after:], start=after):
                    m = rx.search(line)
                    if m:
                        self.matched_at = i
                        return m
                left = deadline - time.monotonic()
                if left <= 0 or (self.proc.poll() is not None and not self._reader.is_alive()):
                    raise AssertionError(f"no line matching {pattern!r} within {timeout} s; output:\n"
                                         + "\n".join(self.lines[-40:]))
                self._cond.wait(timeout=min(left, 0.5))

    def pids(self, name: str) -> list[int]:
        with self._cond:
            return [int(m.group(1)) for line in self.lines
                    if (m := re.search(rf"started {name} \(pid (\d+)\)", line))]

    def stop(self, sig=signal.SIGINT, timeout: float = 30.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout=timeout)
        finally:
            self._reader.join(timeout=5.0)

    def wait_exit(self, timeout: float = 60.0) -> int:
        """The exit code of a run that ends by itself (--duration, --until-target)."""
        try:
            return self.proc.wait(timeout=timeout)
        finally:
            self._reader.join(timeout=5.0)

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


def alive(pid: int) -> bool:
    """True while the process exists and is not a zombie."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False
