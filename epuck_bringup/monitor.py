"""The launcher's observer: it follows the run on the simulator's ground-truth topics."""
from __future__ import annotations

import time

from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import QoSProfile
from std_msgs.msg import Bool, UInt32

from epuck_common import qos, topics
from epuck_common.conversions import quaternion_yaw, stamp_ns

from .episode import Outcome

# Deep enough that no ground-truth frame is lost even when the simulator runs far ahead.
TRAJECTORY_QOS = QoSProfile(depth=1000)


class RunMonitor(Node):
    def __init__(self, world: str, seed: int, **kwargs) -> None:
        super().__init__("epuck_run_monitor", **kwargs)
        self.world, self.seed = world, seed
        self.outcome = Outcome(world=world, seed=seed)
        self.last_ns: int | None = None
        self._t0 = time.monotonic()
        # Readers of the simulator's own reliable topics: no mismatch possible, so no event
        # handlers to wait on (see epuck_common.qos).
        quiet = qos.no_event_handlers_sub
        self.truth_sub = self.create_subscription(Odometry, topics.SIM_GROUND_TRUTH, self._on_truth, TRAJECTORY_QOS,
                                                  event_callbacks=quiet())
        self.create_subscription(UInt32, topics.SIM_COLLISIONS, self._on_collisions, TRAJECTORY_QOS,
                                 event_callbacks=quiet())
        self.create_subscription(Bool, topics.SIM_TARGET_REACHED, self._on_reached, TRAJECTORY_QOS,
                                 event_callbacks=quiet())

    @property
    def sim_time(self) -> float:
        return 0.0 if self.last_ns is None else self.last_ns * 1e-9

    def _on_truth(self, msg: Odometry) -> None:
        t = stamp_ns(msg.header.stamp)
        if self.last_ns is not None and t < self.last_ns:
            # The simulator was restarted: its run begins again at t = 0.
            self.get_logger().warn("the simulator restarted: the run starts over")
            self.outcome = Outcome(world=self.world, seed=self.seed)
        if self.last_ns is not None and t == self.last_ns:
            return                                   # a lockstep frame sent again
        self.last_ns = t
        p = msg.pose.pose
        self.outcome.record(t * 1e-9, p.position.x, p.position.y, quaternion_yaw(p.orientation))
        self.outcome.sim_time_s = t * 1e-9

    def _on_collisions(self, msg: UInt32) -> None:
        self.outcome.count_collisions(int(msg.data))

    def _on_reached(self, msg: Bool) -> None:
        if msg.data and not self.outcome.reached_target:
            self.outcome.reached_target = True
            self.outcome.time_to_target_s = self.sim_time

    def restart_wall_clock(self) -> None:
        """The run's wall time counts from now (the simulator was waiting for the nodes)."""
        self._t0 = time.monotonic()

    def finish(self) -> Outcome:
        self.outcome.wall_time_s = time.monotonic() - self._t0
        return self.outcome
