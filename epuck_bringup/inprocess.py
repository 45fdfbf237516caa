"""The system in one process, on one executor, in lockstep: the `--ros` evaluation path
and the end-to-end tests.  Built from the same table as the launcher (`system.SYSTEM`).
Needs ROS_AUTOMATIC_DISCOVERY_RANGE / ROS_DOMAIN_ID set before rclpy is first initialised
(the launcher, the evaluation and the tests all do that)."""
from __future__ import annotations

import contextlib
import time
from pathlib import Path

from .episode import DEFAULT_BUDGET, Outcome
from .system import REFLEX, SEEK_WEIGHT, SYSTEM, RunOptions


def run_ros(world_file: str | Path | None, seed: int, budget_s: float = DEFAULT_BUDGET,
            until_target: bool = True, context=None, executor=None, wall_limit_s: float = 600.0,
            target_color: str | None = None, reflex: bool = REFLEX, seek_weight: float = SEEK_WEIGHT) -> Outcome:
    """Run the real nodes until the budget of sim time is spent (or the target is reached);
    the seek node seeks `target_color`, by default the world's target block's colour;
    `reflex`: the arbiter's safety reflex; `seek_weight`: the arbiter's (defaults: the full controller's)."""
    if context is None:
        with session() as context:
            return run_ros(world_file, seed, budget_s, until_target, context, executor, wall_limit_s, target_color,
                           reflex, seek_weight)
    from rclpy.parameter import Parameter
    from rclpy.task import Future

    from epuck_common.node_main import make_executor

    # A fresh executor per run unless one is given: the events executor can still hold
    # events of the nodes of the run before (a context is fine to share: `session`).
    own_executor = executor is None
    ex = executor or make_executor(context)
    t0 = time.perf_counter()
    run = RunOptions(world=str(world_file) if world_file else None, seed=seed, rtf=0.0, lockstep=True, reflex=reflex,
                     seek_weight=seek_weight)
    if target_color is None:
        from epuck_sim_node.world import World
        from epuck_sim_node.world_config import load_world

        from .system import target_color as color_of
        config = World(load_world(world_file), seed=seed).config
        target_color = color_of(config, config.robots[0])
    nodes = []
    try:
        # The controllers first, the simulator last: its first frame goes out as it is built
        # and then reaches every layer at once (built first, it would wait for its resend,
        # 0.2 s of wall time per episode).
        for spec in reversed(SYSTEM):
            params = {**spec.parameters(run), **(spec.robot_params(target_color) if spec.per_robot else {})}
            overrides = [Parameter(k, value=v) for k, v in params.items()]
            nodes.append(spec.load()(context=context, parameter_overrides=overrides))
            ex.add_node(nodes[-1])
        sim = nodes[-1]
        out = Outcome(world=str(world_file or sim.config.file), seed=seed)
        steps = round(budget_s / sim.world.settings.control_period)
        # Each frame is recorded as it goes out, and the executor spins until the run is
        # over: one spin call for the run, not a Python round trip per message.
        over = Future()

        def observe() -> None:
            if not over.done() and out.observe(sim.world, steps, until_target):
                over.set_result(True)
        observe()                                   # the first frame went out as the simulator was built
        sim.frame_observer = observe
        ex.spin_until_future_complete(over, timeout_sec=max(0.0, wall_limit_s - (time.perf_counter() - t0)))
        sim.frame_observer = None
        out.finish(sim.world, t0)
    finally:
        for node in reversed(nodes):
            ex.remove_node(node)
            node.destroy_node()
        if own_executor:
            ex.shutdown()
    return out


@contextlib.contextmanager
def session():
    """One rclpy context for many runs (`run_ros(..., context=ctx)`): each run still builds
    its own nodes and executor, but the context's start and shutdown (some 25 ms) are paid
    once, not per episode."""
    import rclpy
    from rclpy.context import Context
    context = Context()
    rclpy.init(context=context)
    try:
        yield context
    finally:
        rclpy.try_shutdown(context=context)
