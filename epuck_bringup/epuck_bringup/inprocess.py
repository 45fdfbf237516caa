"""The system in one process, on one executor, in lockstep: the `--ros` evaluation path
and the end-to-end tests.  Built from the same table as the launcher (`system.SYSTEM`).
Needs ROS_AUTOMATIC_DISCOVERY_RANGE / ROS_DOMAIN_ID set before rclpy is first initialised
(the launcher, the evaluation and the tests all do that).

`Runner` keeps the nodes from one run to the next, as a user keeps a running system and
calls `sim/reset`: each run after the first sets the world, the seed and the target colour
as parameters (`ros2 param set` would do the same) and resets the simulator.  Building the
five nodes costs more than a short episode (some 100-150 ms: their parameter services,
publishers, subscriptions and executor); `run_ros` is one run on a system of its own.

The nodes on sim time share one /clock subscription (`share_clock`): each would otherwise
take every tick through a subscription of its own, four deliveries a frame of the same
eight bytes (in one process about 4 % of the frame rate: 55.5 against 53.3x real time,
medians of eight interleaved 200 s runs each on 2026-12-17).
"""
from __future__ import annotations

import contextlib
import time
from pathlib import Path

from epuck_bringup.system import SYSTEM, RunOptions, system_for
from epuck_common.node_main import make_executor
from epuck_common.topics import CLOCK
from epuck_control.color import DEFAULT_COLOR
from epuck_control.settings import REFLEX, SEEK_WEIGHT
from epuck_eval.episode import DEFAULT_BUDGET, Outcome
from epuck_eval.targets import target_color
from epuck_sim_node.world import World
from epuck_sim_node.world_config import load_world

# After a run, with the simulator paused, the executor spins until the last frame's
# command is in (at most DRAIN_S wall s), then DRAIN_TAIL_S more: every message of the run
# arrives in it, none in the next
DRAIN_S = 0.1
DRAIN_TAIL_S = 0.002
COLOR_NODES = ("seek_node", "wander_node")      # the nodes with a target_color parameter


def share_clock(nodes: list):
    """One /clock subscription for the nodes of one process that run on sim time: each
    node's own (its TimeSource's) is destroyed, and one TimeSource on the first of them
    sets every node's clock.  The nodes keep `use_sim_time` true and their clocks read sim
    time as before; each tick is delivered once instead of once per node.  Returns that
    TimeSource (None when fewer than two nodes are on sim time); `detach_node()` it before
    the nodes are destroyed."""
    from rclpy.time_source import TimeSource

    timed = [n for n in nodes if n.get_parameter("use_sim_time").value]
    if len(timed) < 2:
        return None
    for node in timed:
        for sub in list(node.subscriptions):
            if sub.topic_name == CLOCK:
                node.destroy_subscription(sub)
    shared = TimeSource(node=timed[0])                 # subscribes /clock: use_sim_time is true
    for node in timed:
        shared.attach_clock(node.get_clock())
    return shared


def world_target_color(world_file: str | Path | None, seed: int) -> str | None:
    """The colour of the world's target block, as the launcher gives it to seek_node."""

    config = World(load_world(world_file), seed=seed).config
    return target_color(config, config.robots[0])


class Runner:
    """The nodes of one system, built at the first run and kept for the next ones (see the
    module's notes); `close()` destroys them."""

    def __init__(self, context, reflex: bool = REFLEX, seek_weight: float = SEEK_WEIGHT, executor=None,
                 controller: str = "full") -> None:
        """`executor`: spin on this one (left running by `close()`); default: one of the
        runner's own for each set of nodes.  `controller`: system.CONTROLLERS."""
        self.context, self.reflex, self.seek_weight = context, reflex, seek_weight
        self.controller = controller
        self.nodes: list = []            # SYSTEM in reverse: the simulator last
        self._clock = None               # the nodes' one /clock subscription (share_clock)
        self._given = executor
        self.executor = executor

    @property
    def sim(self):
        return self.nodes[-1]

    def run(self, world_file: str | Path | None, seed: int, budget_s: float = DEFAULT_BUDGET,
            until_target: bool = True, wall_limit_s: float = 600.0, target_color: str | None = None) -> Outcome:
        """One run until the budget of sim time is spent (or the target is reached); the
        seek node seeks `target_color`, by default the world's target block's colour."""
        from rclpy.task import Future
        t0 = time.perf_counter()
        if target_color is None:
            target_color = world_target_color(world_file, seed)
        # The nodes are kept when the last run ended after its first frame: then the next
        # run's first frame goes back in time for every layer, and each starts afresh by itself
        reuse = bool(self.nodes) and self.sim.world.steps > 0 and self._set(world_file, seed, target_color)
        if not reuse:
            self.close()
            self._build(world_file, seed, target_color)
        sim = self.sim
        out = Outcome(world=str(world_file or sim.config.file), seed=seed)
        steps = round(budget_s / sim.world.settings.control_period)
        # Each frame is recorded as it goes out, and the executor spins until the run is
        # over: one spin call for the run, not a Python round trip per message.
        over = Future()

        def observe() -> None:
            if not over.done() and out.observe(sim.world, steps, until_target):
                over.set_result(True)
        sim.frame_observer = observe
        if reuse:
            sim.paused = False
            sim.reset()                              # the run's first frame goes out
        else:
            observe()                                # it went out as the simulator was built
        try:
            self.executor.spin_until_future_complete(over, timeout_sec=max(0.0, wall_limit_s - (time.perf_counter() - t0)))
            out.finish(sim.world, t0)
            sim.frame_observer = None
            sim.paused = True
            deadline = time.perf_counter() + DRAIN_S
            while sim.sim.stepper.awaiting and time.perf_counter() < deadline:
                self.executor.spin_once(timeout_sec=DRAIN_TAIL_S)
            self.executor.spin_until_future_complete(Future(), timeout_sec=DRAIN_TAIL_S)
        except BaseException:
            self.close()
            raise
        return out

    def _set(self, world_file, seed: int, target_color: str | None) -> bool:
        """The next run's world, seed and colour, set as parameters; False when a node
        refuses one (a world with other robots than these nodes were built for)."""
        from rclpy.parameter import Parameter

        results = self.sim.set_parameters([Parameter("world", value=str(world_file or "")),
                                           Parameter("seed", value=int(seed))])
        for node in self.nodes:                     # no colour: the nodes' default, as built
            if node.get_name() in COLOR_NODES:
                results += node.set_parameters([Parameter("target_color", value=target_color or DEFAULT_COLOR)])
        return all(r.successful for r in results)

    def _build(self, world_file, seed: int, target_color: str | None) -> None:
        from rclpy.parameter import Parameter

        # A fresh executor for fresh nodes unless one is given: the events executor can
        # still hold events of nodes destroyed before (a context is fine to share: `session`).
        self.executor = self._given or make_executor(self.context)
        run = RunOptions(world=str(world_file) if world_file else None, seed=seed, rtf=0.0, lockstep=True,
                         reflex=self.reflex, seek_weight=self.seek_weight, controller=self.controller)
        # The controllers first, the simulator last: its first frame goes out as it is built
        # and then reaches every layer at once (built first, it would wait for its resend,
        # 0.2 s of wall time per episode).
        for spec in reversed(system_for(run)):
            if spec is SYSTEM[0]:
                self._clock = share_clock(self.nodes)     # before the simulator's first tick
            params = {**spec.parameters(run), **(spec.robot_params(target_color) if spec.per_robot else {})}
            overrides = [Parameter(k, value=v) for k, v in params.items()]
            self.nodes.append(spec.load()(context=self.context, parameter_overrides=overrides))
            self.executor.add_node(self.nodes[-1])

    def close(self) -> None:
        if self._clock is not None:
            self._clock.detach_node()
            self._clock = None
        for node in reversed(self.nodes):
            self.executor.remove_node(node)
            node.destroy_node()
        self.nodes = []
        if self.executor is not None and self.executor is not self._given:
            self.executor.shutdown()
        self.executor = self._given


def run_ros(world_file: str | Path | None, seed: int, budget_s: float = DEFAULT_BUDGET,
            until_target: bool = True, context=None, executor=None, wall_limit_s: float = 600.0,
            target_color: str | None = None, reflex: bool = REFLEX, seek_weight: float = SEEK_WEIGHT,
            controller: str = "full") -> Outcome:
    """One run on nodes of its own (see `Runner.run`); `reflex`: the arbiter's safety
    reflex; `seek_weight`: the arbiter's (defaults: the full controller's); `controller`:
    system.CONTROLLERS."""
    if context is None:
        with session() as context:
            return run_ros(world_file, seed, budget_s, until_target, context, executor, wall_limit_s, target_color,
                           reflex, seek_weight, controller)
    runner = Runner(context, reflex, seek_weight, executor, controller)
    try:
        return runner.run(world_file, seed, budget_s, until_target, wall_limit_s, target_color)
    finally:
        runner.close()


class Runners:
    """`with Runners() as runners:` one rclpy context (`session`) and the Runner of the
    arbiter configuration asked for last (`runners.get(reflex=..., seek_weight=...)`), closed
    at the end.  One system at a time: two in one context would share every topic."""

    def __enter__(self) -> "Runners":
        self._session = session()
        self.context = self._session.__enter__()
        self._key: tuple[bool, float] | None = None
        self._runner: Runner | None = None
        return self

    def get(self, reflex: bool = REFLEX, seek_weight: float = SEEK_WEIGHT, controller: str = "full") -> Runner:
        key = (bool(reflex), float(seek_weight), controller)
        if key != self._key:
            if self._runner is not None:
                self._runner.close()
            self._key, self._runner = key, Runner(self.context, key[0], key[1], controller=controller)
        return self._runner

    def __exit__(self, *exc) -> None:
        try:
            if self._runner is not None:
                self._runner.close()
        finally:
            self._session.__exit__(*exc)


@contextlib.contextmanager
def session():
    """One rclpy context for many runs (`run_ros(..., context=ctx)`, `Runner(ctx)`): the
    context's start and shutdown (some 25 ms) are paid once, not per episode."""
    import rclpy
    from rclpy.context import Context
    context = Context()
    rclpy.init(context=context)
    try:
        yield context
    finally:
        rclpy.try_shutdown(context=context)
