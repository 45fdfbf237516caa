"""The simulator's frame loop without ROS: one World, the commands it takes, when it steps.

The node and the evaluation's fast path both run this loop:

    frame = sim.frame()          # read the sensors (one draw of the noise): what goes out
    sim.command(v, omega)        # the controller's answer, as a Twist would bring it
    sim.step()                   # the command watchdog, then one control period

so the fast path is the node's loop with the controller called directly.  With several
robots, frame(i) and command(..., robot=i) are per robot, and step() moves them all.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from epuck_common import epuck
from epuck_sim_node.stepper import StepperConfig, Steppers
from epuck_sim_node.world import IrReading, SimSettings, World
from epuck_sim_node.world_config import WorldConfig


@dataclass(frozen=True)
class Frame:
    """One sensor frame, as the node publishes it."""
    time_ns: int
    ir: IrReading              # .range (8,) float32 m, ps0..ps7
    image: np.ndarray          # (39, 52, 3) uint8 RGB
    target_distance: float     # m, body edge to target block
    target_reached: bool
    odom: tuple[float, float, float]   # wheel odometry x, y, yaw, as the `odom` topic carries it


class Simulation:
    def __init__(self, config: WorldConfig, seed: int = 0, settings: SimSettings = SimSettings(),
                 stepper: StepperConfig = StepperConfig()) -> None:
        self.config, self.settings = config, settings
        self.stepper_config = stepper
        self.stepper: Steppers | None = None
        self._batch = None
        self.reset(seed)

    def reset(self, seed: int, config: WorldConfig | None = None) -> None:
        """Back to the start of the world (or of `config`, which replaces it), with new
        noise from `seed`."""
        if config is not None:
            self.config = config
        self.seed = seed
        self.world = World(self.config, seed=seed, settings=self.settings)
        if self.stepper is None or len(self.stepper.each) != len(self.world.robots):
            self.stepper = Steppers(self.stepper_config, len(self.world.robots))   # a generated world's robots
        self.stepper.restart()

    def frame(self, robot: int = 0) -> Frame:
        w = self.world
        return self.frame_of(w.read_ir(robot), w.camera_image(robot), robot)

    def frame_of(self, ir: IrReading, image: np.ndarray, robot: int = 0) -> Frame:
        """The frame of sensors read elsewhere (a batch of worlds, batch.py)."""
        w = self.world
        distance = w.target_distance(robot)
        return Frame(w.time_ns, ir, image, distance, distance <= w.config.reach_distance,
                     w.robots[robot].odometry_pose())

    def frames(self) -> list[Frame]:
        """Every robot's frame, in robot order (the noise drawn in that order); on the compiled
        engine every robot's sensors in one batch (batch.py), the same frames."""
        w, n = self.world, len(self.world.robots)
        if n == 1 or not w.compiled:
            return [self.frame(i) for i in range(n)]
        if self._batch is None:
            from epuck_sim_node.batch import Batch     # heavy: numba
            self._batch = Batch()
        readings, images = self._batch.sense([w] * n, range(n))
        return [self.frame_of(readings[i], images[i], i) for i in range(n)]

    def command(self, v: float, omega: float, stamp_ns: int | None = None, robot: int = 0) -> bool:
        """Take a robot's velocity command (m/s, rad/s); True when it completes the frame
        lockstep waits for (every robot has answered).  ValueError for a non-finite one
        (the wheels keep their speeds)."""
        if not (math.isfinite(v) and math.isfinite(omega)):
            raise ValueError(f"non-finite command (linear.x {v}, angular.z {omega})")
        self.world.set_wheel_speeds(*epuck.wheels_from_twist(v, omega), robot=robot)
        return self.stepper.command(self.world.time_ns, stamp_ns, robot)

    def step(self) -> bool:
        """The command watchdog, then one control period.  True when the watchdog stopped
        wheels that a command had set going (the controllers fell behind, or are gone)."""
        stalled = False
        for i, robot in enumerate(self.world.robots):
            if self.stepper.wheels_stop(self.world.time_ns, i):
                stalled |= self.stepper.each[i].commanded and bool(np.any(robot.wheels != 0.0))
                robot.set_wheel_speeds(0.0, 0.0)
        self.world.step()
        return stalled
