"""Process set-up shared by every node's main(), the launcher, the evaluation and benchmarks.

Imports nothing from ROS: it must run before rclpy initialises.
"""
from __future__ import annotations

import os

# The project's ROS_DOMAIN_ID when none is set: the launcher, every node started by hand and
# the README's inspection commands all meet there.
DEFAULT_DOMAIN = "42"


def domain_pool() -> range:
    """The ROS_DOMAIN_IDs this process draws its own from: EPUCK_DOMAINS="first-last" when set
    (so that test runs side by side on one machine draw from ranges of their own), else 100..199
    (Fast DDS takes 0..232)."""
    spec = os.environ.get("EPUCK_DOMAINS", "100-199")
    try:
        first, last = (int(v) for v in spec.split("-"))
    except ValueError:
        raise ValueError(f"EPUCK_DOMAINS: {spec!r} is not 'first-last', e.g. 100-199") from None
    if not 0 < first < last <= 232:
        raise ValueError(f"EPUCK_DOMAINS: {spec!r} is not two ids in 1..232, the first below the last")
    return range(first, last + 1)


def private_domain() -> str:
    """A ROS_DOMAIN_ID of this process's own, from `domain_pool`."""
    pool = domain_pool()
    return str(pool[os.getpid() % len(pool)])


_fresh = 0


def fresh_domain() -> str:
    """A ROS_DOMAIN_ID that neither this process's own (`private_domain`) nor any earlier
    call has given (the pool's size less one of them, then they repeat): one per system a test
    starts, so that nothing an earlier system left behind can reach it."""
    global _fresh
    pool = domain_pool()
    _fresh = _fresh % (len(pool) - 1) + 1
    return str(pool[(os.getpid() + _fresh) % len(pool)])


def keep_dds_local(domain: str | None = None) -> None:
    """Keep DDS discovery on this machine unless the user chose otherwise, and use `domain`
    unless ROS_DOMAIN_ID is already set.

    Set ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET yourself to run the nodes on several machines.
    """
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    if domain is not None:
        os.environ.setdefault("ROS_DOMAIN_ID", domain)
