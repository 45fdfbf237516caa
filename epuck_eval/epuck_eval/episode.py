"""One run of a controller in a world, and what it achieved (no ROS on the fast path)."""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from epuck_eval.targets import target_color
from epuck_sim_node.simulation import Simulation
from epuck_sim_node.world import SimSettings, World
from epuck_sim_node.world_config import WorldConfig, load_world

DEFAULT_BUDGET = 120.0          # s of sim time


@dataclass
class Outcome:
    """What a run achieved; `metrics()` gives the documented metrics.json keys."""
    world: str
    seed: int
    reached_target: bool = False
    time_to_target_s: float | None = None
    collisions: int = 0
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    path_length_m: float = 0.0
    # (t s, x, y, yaw) per frame, ground truth
    trajectory: list[tuple[float, float, float, float]] = field(default_factory=list, repr=False)
    # (t s, x, y) of the robot in the frame each collision was counted
    collision_points: list[tuple[float, float, float]] = field(default_factory=list, repr=False)

    def metrics(self) -> dict:
        """The documented metrics.json keys, rounded to what they can tell: times to the
        millisecond, the path to a tenth of a millimetre."""
        d = asdict(self)
        d.pop("trajectory")
        d.pop("collision_points")
        digits = {"time_to_target_s": 3, "sim_time_s": 3, "wall_time_s": 3, "path_length_m": 4}
        for key, n in digits.items():
            if d[key] is not None:
                d[key] = round(d[key], n)
        return {k: d[k] for k in ("reached_target", "time_to_target_s", "collisions", "sim_time_s",
                                  "wall_time_s", "path_length_m", "seed", "world")}

    def record(self, t: float, x: float, y: float, yaw: float) -> None:
        if self.trajectory:
            _, px, py, _ = self.trajectory[-1]
            self.path_length_m += math.hypot(x - px, y - py)
        self.trajectory.append((t, x, y, yaw))

    def count_collisions(self, total: int) -> None:
        """The collision count so far; each new one is placed where the robot is now."""
        if total > self.collisions and self.trajectory:
            t, x, y, _ = self.trajectory[-1]
            self.collision_points += [(t, x, y)] * (total - self.collisions)
        self.collisions = max(self.collisions, total)

    def observe(self, world: World, steps: int, until_target: bool, robot: int = 0) -> bool:
        """Record the frame the world has just sent out (for one of its robots); True when
        the run is over."""
        r = world.robots[robot]
        self.record(world.time, *r.pose)
        self.count_collisions(r.collisions)
        if world.target_reached(robot) and self.time_to_target_s is None:
            self.reached_target, self.time_to_target_s = True, world.time
            if until_target:
                return True
        return world.steps >= steps

    def finish(self, world: World, started: float, robot: int = 0) -> "Outcome":
        self.collisions, self.sim_time_s = world.robots[robot].collisions, self.trajectory[-1][0]
        self.wall_time_s = time.perf_counter() - started
        return self


def command_of(controller, frame) -> tuple[float, float]:
    """A controller's answer to a frame: (time, ranges, image), and the odometry pose for a
    controller that uses it (`uses_odometry`)."""
    if getattr(controller, "uses_odometry", False):
        return controller.command(frame.time_ns, frame.ir.range, frame.image, frame.odom)
    return controller.command(frame.time_ns, frame.ir.range, frame.image)


def run_fast(world_file: str | Path | WorldConfig | None, seed: int, controller, budget_s: float = DEFAULT_BUDGET,
             until_target: bool = True, settings: SimSettings = SimSettings()) -> Outcome:
    """The simulator node's frame loop (`Simulation`) with the controller called directly
    (the world: a file, None for the default one, or a parsed WorldConfig)."""
    t0 = time.perf_counter()
    cfg = world_file if isinstance(world_file, WorldConfig) else load_world(world_file)
    sim = Simulation(cfg, seed, settings)
    out = Outcome(world=str(cfg.file if isinstance(world_file, WorldConfig) else world_file or cfg.file), seed=seed)
    steps = round(budget_s / sim.settings.control_period)
    while not out.observe(sim.world, steps, until_target):
        frame = sim.frame()
        sim.command(*command_of(controller, frame))
        sim.step()
    return out.finish(sim.world, t0)


def run_fast_robots(world_file: str | Path | None, seed: int, make_controller, budget_s: float = DEFAULT_BUDGET,
                    until_target: bool = True, settings: SimSettings = SimSettings()) -> list[Outcome]:
    """A world with several robots: `make_controller(target_colour)` gives each robot its
    own controller.  With until_target, a robot that has reached its target stands still
    (its episode is over) while the others drive on; the run ends when all are over."""
    t0 = time.perf_counter()
    cfg = load_world(world_file)
    sim = Simulation(cfg, seed, settings)
    robots = sim.world.robots
    controllers = [make_controller(target_color(sim.world.config, r.spec)) for r in robots]
    outs = [Outcome(world=str(world_file or cfg.file), seed=seed) for _ in robots]
    steps = round(budget_s / sim.settings.control_period)
    over = [False] * len(robots)
    while True:
        for i, out in enumerate(outs):
            if not over[i]:
                over[i] = out.observe(sim.world, steps, until_target, robot=i)
        if all(over):
            break
        for i, (controller, frame) in enumerate(zip(controllers, sim.frames())):
            v, w = (0.0, 0.0) if over[i] else command_of(controller, frame)
            sim.command(v, w, robot=i)
        sim.step()
    return [out.finish(sim.world, t0, robot=i) for i, out in enumerate(outs)]
