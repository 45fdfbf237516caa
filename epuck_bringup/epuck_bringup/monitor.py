"""The launcher's observer: it follows the run on the simulator's ground-truth topics,
for every robot of the world (each under its namespace when the world has several)."""
from __future__ import annotations

import time

from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import QoSProfile
from std_msgs.msg import Bool, UInt32

from epuck_common import qos, topics
from epuck_common.conversions import planar_pose, stamp_ns
from epuck_eval.episode import Outcome

# Deep enough that no ground-truth frame is lost even when the simulator runs far ahead.
TRAJECTORY_QOS = QoSProfile(depth=1000)


class RunMonitor(Node):
    def __init__(self, world: str, seed: int, robots: tuple[str, ...] = ("",), until_s: float | None = None,
                 until_target: bool = False, **kwargs) -> None:
        """`robots`: the robots' names ("" for the one robot of a world without robots:).
        The run is what happened up to `until_s` of sim time (and, with `until_target`, up
        to the frame each robot reached its target): frames the simulator sends while the
        launcher is stopping it are left out, so that identical lockstep runs give
        identical trajectories."""
        super().__init__("epuck_run_monitor", **kwargs)
        self.world, self.seed, self.robots = world, seed, tuple(robots)
        self.until_ns = None if until_s is None else round(until_s * 1e9)
        self.until_target = until_target
        self.outcomes = {name: Outcome(world=world, seed=seed) for name in self.robots}
        self._last = {name: None for name in self.robots}        # newest stamp per robot
        self._recorded = {name: None for name in self.robots}    # newest stamp in the trajectory
        self._t0 = time.monotonic()
        # Readers of the simulator's own reliable topics: no mismatch possible, so no event
        # handlers to wait on (see epuck_common.qos).
        quiet = qos.no_event_handlers_sub
        for name in self.robots:
            prefix = f"{name}/" if name else ""
            self.create_subscription(Odometry, prefix + topics.SIM_GROUND_TRUTH,
                                     lambda m, n=name: self._on_truth(n, m), TRAJECTORY_QOS, event_callbacks=quiet())
            self.create_subscription(UInt32, prefix + topics.SIM_COLLISIONS,
                                     lambda m, n=name: self._on_collisions(n, m),
                                     TRAJECTORY_QOS, event_callbacks=quiet())
            self.create_subscription(Bool, prefix + topics.SIM_TARGET_REACHED,
                                     lambda m, n=name: self._on_reached(n, m), TRAJECTORY_QOS, event_callbacks=quiet())

    @property
    def outcome(self) -> Outcome:
        """The first robot's (the only one's, in a one-robot world)."""
        return self.outcomes[self.robots[0]]

    @property
    def last_ns(self) -> int | None:
        """The newest frame every robot has been seen in (None before the first)."""
        stamps = list(self._last.values())
        return None if any(s is None for s in stamps) else min(stamps)

    @property
    def sim_time(self) -> float:
        return 0.0 if self.last_ns is None else self.last_ns * 1e-9

    @property
    def all_reached(self) -> bool:
        return all(o.reached_target for o in self.outcomes.values())

    def _on_truth(self, name: str, msg: Odometry) -> None:
        t = stamp_ns(msg.header.stamp)
        last = self._last[name]
        if last is not None and t < last:
            # The simulator was restarted: its run begins again at t = 0, and its wall time
            # with it (a summary's real-time factor is sim over wall time of the same span).
            self.get_logger().warn("the simulator restarted: the run starts over")
            self._t0 = time.monotonic()
            self.outcomes = {n: Outcome(world=self.world, seed=self.seed) for n in self.robots}
            self._last = {n: None for n in self.robots}
            self._recorded = {n: None for n in self.robots}
        if last is not None and t == last:
            return                                   # a lockstep frame sent again
        self._last[name] = t
        out = self.outcomes[name]
        if self._over(name):
            return                                   # after the end of the run
        self._recorded[name] = t
        out.record(t * 1e-9, *planar_pose(msg.pose.pose))
        out.sim_time_s = t * 1e-9

    def _over(self, name: str) -> bool:
        """The run of this robot has ended: its last recorded frame was at the duration, or
        (until_target) the one it reached its target in."""
        end = self._recorded[name]
        return end is not None and ((self.until_ns is not None and end >= self.until_ns)
                                    or (self.until_target and self.outcomes[name].reached_target))

    def _on_collisions(self, name: str, msg: UInt32) -> None:
        if self._last[name] == self._recorded[name]:          # this frame is part of the run
            self.outcomes[name].count_collisions(int(msg.data))

    def _on_reached(self, name: str, msg: Bool) -> None:
        out = self.outcomes[name]
        if self._last[name] != self._recorded[name]:
            return                                             # a frame after the end
        if msg.data and not out.reached_target:
            out.reached_target = True
            out.time_to_target_s = out.sim_time_s

    def restart_wall_clock(self) -> None:
        """The run's wall time counts from now (the simulator was waiting for the nodes)."""
        self._t0 = time.monotonic()

    def finish(self) -> Outcome:
        wall = time.monotonic() - self._t0
        for out in self.outcomes.values():
            out.wall_time_s = wall
        return self.outcome
