"""Process set-up shared by every node's main()."""
from __future__ import annotations

import os


def keep_dds_local() -> None:
    """Keep DDS discovery on this machine unless the user chose otherwise.

    Must run before rclpy initialises.  Set ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET yourself to
    run the nodes on several machines.
    """
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
