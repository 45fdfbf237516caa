"""Process set-up shared by every node's main(), the launcher, the evaluation and benchmarks.

Imports nothing from ROS: it must run before rclpy initialises.
"""
from __future__ import annotations

import os

# The project's ROS_DOMAIN_ID when none is set: the launcher, every node started by hand and
# the README's inspection commands all meet there.
DEFAULT_DOMAIN = "42"


def private_domain() -> str:
    """A ROS_DOMAIN_ID of this process's own (100..199; Fast DDS takes 0..232)."""
    return str(100 + os.getpid() % 100)


_fresh = 0


def fresh_domain() -> str:
    """A ROS_DOMAIN_ID that neither this process's own (`private_domain`) nor any earlier
    call has given (99 of them, then they repeat): one per system a test starts, so that
    nothing an earlier system left behind can reach it."""
    global _fresh
    _fresh = _fresh % 99 + 1
    return str(100 + (os.getpid() + _fresh) % 100)


def keep_dds_local(domain: str | None = None) -> None:
    """Keep DDS discovery on this machine unless the user chose otherwise, and use `domain`
    unless ROS_DOMAIN_ID is already set.

    Set ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET yourself to run the nodes on several machines.
    """
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    if domain is not None:
        os.environ.setdefault("ROS_DOMAIN_ID", domain)
