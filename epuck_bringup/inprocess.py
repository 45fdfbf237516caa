"""The four nodes in one process, on one executor, in lockstep: the `--ros` evaluation path
and the end-to-end tests.  Needs ROS_AUTOMATIC_DISCOVERY_RANGE / ROS_DOMAIN_ID set before
rclpy is first initialised (the launcher, the evaluation and the tests all do that)."""
from __future__ import annotations

import time
from pathlib import Path

from .episode import DEFAULT_BUDGET, Outcome


def run_ros(world_file: str | Path | None, seed: int, budget_s: float = DEFAULT_BUDGET,
            until_target: bool = True, context=None, executor=None, wall_limit_s: float = 600.0) -> Outcome:
    """Run the real nodes until the budget of sim time is spent (or the target is reached)."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    from arbiter_node.arbiter_node import ArbiterNode
    from avoid_node.avoid_node import AvoidNode
    from epuck_sim_node.sim_node import EpuckSimNode
    from seek_node.seek_node import SeekNode

    own = context is None
    if own:
        context = Context()
        rclpy.init(context=context)
    ex = executor or SingleThreadedExecutor(context=context)
    t0 = time.perf_counter()
    sim_time = [Parameter("use_sim_time", value=True)]
    sim = EpuckSimNode(context=context, parameter_overrides=[
        Parameter("world", value=str(world_file or "")), Parameter("seed", value=seed),
        Parameter("real_time_factor", value=0.0), Parameter("lockstep", value=True)])
    nodes = [sim] + [cls(context=context, parameter_overrides=sim_time) for cls in (AvoidNode, SeekNode, ArbiterNode)]
    for node in nodes:
        ex.add_node(node)
    w = sim.world
    out = Outcome(world=str(world_file or sim.config.file), seed=seed)
    steps = round(budget_s / w.settings.control_period)
    try:
        recorded = -1
        while time.perf_counter() - t0 < wall_limit_s:
            if w.steps != recorded:                  # a new frame went out
                recorded = w.steps
                if out.observe(w, steps, until_target):
                    break
            ex.spin_once(timeout_sec=0.05)
        out.finish(w, t0)
    finally:
        for node in reversed(nodes):
            ex.remove_node(node)
            node.destroy_node()
        if own:
            ex.shutdown()
            rclpy.try_shutdown(context=context)
    return out
