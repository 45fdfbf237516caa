"""Where the episodes of an evolution run: this process, local worker processes, or Ray.

Every backend maps one plain function over a list of jobs and returns the results in the
jobs' order, so the search sees the same numbers whichever ran them.

Ray, kept on this machine: a local Ray (no `address`) is started with its node address
127.0.0.1, usage statistics off and no dashboard, so that every listener binds loopback
and nothing is advertised to the network.  For a real cluster, start it yourself
(`ray start --head --node-ip-address=<this host's cluster address>` on the head,
`ray start --address=<head>:6379` on the others, with a firewall around them) and pass
`--backend ray --address <head>:6379`.
"""
from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from typing import Callable, Sequence

BACKENDS = ("local", "ray")


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)))


class LocalBackend:
    """`workers` processes (1: in this process, no pool)."""

    def __init__(self, workers: int | None = None) -> None:
        self.workers = workers or default_workers()
        self._pool = None
        if self.workers > 1:
            # spawn: a clean interpreter, whatever threads this one runs
            self._pool = ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"))

    def map(self, fn: Callable, jobs: Sequence, done: Callable[[], None] = lambda: None) -> list:
        if self._pool is None:
            out = []
            for job in jobs:
                out.append(fn(job))
                done()
            return out
        futures = [self._pool.submit(fn, job) for job in jobs]
        for f in futures:
            f.add_done_callback(lambda _: done())
        return [f.result() for f in futures]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)

    def describe(self) -> str:
        return f"{self.workers} local worker process{'es' if self.workers != 1 else ''}" if self._pool else "this process"


LOOPBACK_ENV = {"RAY_USAGE_STATS_ENABLED": "0", "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}


class RayBackend:
    """Ray tasks, one per job, on the cluster at `address`, or on a local Ray of `workers`
    CPUs bound to 127.0.0.1."""

    def __init__(self, address: str | None = None, workers: int | None = None) -> None:
        for key, value in LOOPBACK_ENV.items():
            os.environ.setdefault(key, value)
        import ray
        self.ray = ray
        self.address = address
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers or default_workers(), include_dashboard=False, log_to_driver=False,
                     _node_ip_address="127.0.0.1")
        self._remote: dict[Callable, object] = {}

    def map(self, fn: Callable, jobs: Sequence, done: Callable[[], None] = lambda: None) -> list:
        remote = self._remote.setdefault(fn, self.ray.remote(fn))
        refs = [remote.remote(job) for job in jobs]
        pending = list(refs)
        while pending:
            ready, pending = self.ray.wait(pending, num_returns=1)
            done()
        return self.ray.get(refs)

    def close(self) -> None:
        self.ray.shutdown()

    def describe(self) -> str:
        cpus = int(self.ray.cluster_resources().get("CPU", 0))
        return f"Ray at {self.address}, {cpus} CPUs" if self.address else f"a local Ray on 127.0.0.1, {cpus} CPUs"


def make(backend: str = "local", workers: int | None = None, address: str | None = None):
    if backend == "ray":
        return RayBackend(address, workers)
    if address:
        raise ValueError("--address is for --backend ray")
    return LocalBackend(workers)
