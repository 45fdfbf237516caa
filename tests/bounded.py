"""Running a command with a clock and a memory gauge: what a bad-input test needs to show
that refusing the input was quick and cheap, not only that it was refused.

Linux counts a child's peak memory from before its exec, so a child of a large test
process would inherit that process's size.  The command is therefore started from a small
fresh Python process (this file run as a script), which measures it with wait4.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path


@dataclass
class Run:
    code: int
    out: str
    err: str
    wall_s: float
    peak_mb: float           # the command's own peak resident memory

    @property
    def lines(self) -> list[str]:
        return self.err.strip().splitlines()


def run(*argv, timeout: float = 20.0, cwd: str | Path | None = None, env: dict | None = None) -> Run:
    """`python *argv` with its wall time and peak memory; killed (code -9) past `timeout`."""
    with tempfile.TemporaryDirectory() as tmp:
        out, err, gauge = (Path(tmp) / n for n in ("out", "err", "gauge.json"))
        subprocess.run([sys.executable, __file__, str(timeout), str(out), str(err), str(gauge), sys.executable,
                        *map(str, argv)], cwd=cwd, env={**os.environ, **(env or {})}, check=True,
                       stdin=subprocess.DEVNULL)
        g = json.loads(gauge.read_text())
        return Run(g["code"], out.read_text(), err.read_text(), g["wall_s"], g["peak_mb"])


def _measure(timeout: float, out: str, err: str, gauge: str, argv: list[str]) -> None:
    with open(out, "w") as fo, open(err, "w") as fe:
        t0 = time.monotonic()
        proc = subprocess.Popen(argv, stdout=fo, stderr=fe, stdin=subprocess.DEVNULL)
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() - t0 > timeout:
                proc.send_signal(signal.SIGKILL)
                pid, status, usage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.005)
    Path(gauge).write_text(json.dumps({"code": os.waitstatus_to_exitcode(status), "wall_s": time.monotonic() - t0,
                                       "peak_mb": usage.ru_maxrss / 1024}))


if __name__ == "__main__":
    _measure(float(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:])
