"""`EpuckSeek-v0`: drive the e-puck to its target block, a Gymnasium environment over the
ROS-free simulator (the same `Simulation` the simulator node runs).

Observation (`observation="sensors"`, default), the robot's own sensors:
    {"ir": (8,) float32, ps0..ps7 ranges in m, "nothing seen" as the sensor's 0.07 m limit,
     "camera": (39, 52, 3) uint8 RGB}
`observation="report"`: (11,) float32 of 0/1, the report's preprocessed inputs: the six
front IR sensors thresholded (ps5 ps6 ps7 ps0 ps1 ps2, as the avoidance layer sees them)
and the camera's five V bins of the target colour (as the seek layer sees them).
`observation="learned"`: (14,) float32 in 0..1, the learned controller's inputs
(epuck_control/learned.py): the six front IR sensors' nearness and the target colour's
share of 8 column bins.

Action: (2,) float32, the left and right wheel speeds in rad/s within the e-puck's
+-6.28; one step is one control period (64 ms).

Reward per step (`Reward`): progress toward the target along the shortest collision-free
path (10 per metre, negative when moving away; the distance field of shortest_path.py, so
walls in the way count), +10 on reaching it, -1 per new collision, -0.01 per step.
An episode ends (terminated) when the target is reached, and is truncated at `budget_s`.
info: distance_m (that path's length from here), collisions, reached, world, steps.

Worlds: generated families (`families`, default every training family, from `world_seed`)
or `worlds` (files, folders, globs); `reset` picks one with the environment's generator, or
`options={"world": k}` picks world k.  `reset(seed=...)` is deterministic: the world and the
sensor noise follow from the seed.  `engine`: the simulator's sensors, "compiled" (numba,
the default) or "reference" (pymunk's and numpy's rays), the same episodes either way.
Batched: `gymnasium.make_vec("EpuckSeek-v0", num_envs=N)` steps N worlds in one call
(vector_env.py); `vectorization_mode="async"` runs N copies in processes instead.
"""
from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from epuck_common import epuck
from epuck_control import learned
from epuck_control.avoid import FRONT
from epuck_control.color import DEFAULT_COLOR, color_weights, parse_color, target_value
from epuck_control.color import binary_inputs as v_inputs
from epuck_control.ir import binary_inputs as ir_inputs
from epuck_eval.shortest_path import DistanceField
from epuck_eval.targets import target_color
from epuck_gym.worlds import TRAINING_SEED, check, world_set
from epuck_sim_node import topdown
from epuck_sim_node.simulation import Simulation
from epuck_sim_node.world import SimSettings, engine_problem

OBSERVATIONS = ("sensors", "report", "learned")


def learned_observation(ranges: np.ndarray, rgb: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """(14,) float32: the learned controller's avoid and seek inputs of one frame."""
    shares = learned.column_shares(target_value(rgb, weights))
    return np.concatenate([learned.nearness(np.asarray(ranges)[FRONT]), shares]).astype(np.float32)


@dataclass(frozen=True)
class Reward:
    progress: float = 10.0      # per metre of shortest-path distance gained
    reach: float = 10.0         # once, on reaching the target
    collision: float = 1.0      # per new collision (subtracted)
    step: float = 0.01          # per step (subtracted)


class EpuckSeekEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": round(1 / epuck.CONTROL_PERIOD)}

    def __init__(self, families: list[str] | tuple[str, ...] | None = None, worlds: list[str] | None = None,
                 world_seed: int = TRAINING_SEED, world_count: int = 50, budget_s: float = 60.0,
                 observation: str = "sensors", target_color: str | None = None, reward: Reward = Reward(),
                 render_mode: str | None = None, engine: str = SimSettings.engine) -> None:
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation must be one of {', '.join(OBSERVATIONS)}, not {observation!r}")
        problem = check(tuple(families), ()) if families and not worlds else None
        if problem:
            raise ValueError(problem)
        if budget_s <= 0 or world_count < 1:
            raise ValueError("budget_s and world_count must be positive")
        problem = engine_problem(engine)
        if problem:
            raise ValueError(f"engine {problem}")
        self.settings = SimSettings(engine=engine)
        self.worlds = world_set(families, world_seed, worlds)
        self.world_count = len(self.worlds) or world_count
        self.budget_steps = max(1, round(budget_s / epuck.CONTROL_PERIOD))
        self.observation, self.target_color, self.reward_config = observation, target_color, reward
        self.render_mode = render_mode
        self.action_space = spaces.Box(-epuck.MAX_WHEEL_SPEED, epuck.MAX_WHEEL_SPEED, (2,), np.float32)
        if observation == "report":
            self.observation_space = spaces.Box(0.0, 1.0, (11,), np.float32)
        elif observation == "learned":
            self.observation_space = spaces.Box(0.0, 1.0, (len(FRONT) + learned.BINS,), np.float32)
        else:
            self.observation_space = spaces.Dict({
                "ir": spaces.Box(0.0, epuck.IR_MAX_RANGE, (8,), np.float32),
                "camera": spaces.Box(0, 255, (epuck.CAMERA_HEIGHT, epuck.CAMERA_WIDTH, 3), np.uint8)})
        self.sim: Simulation | None = None

    # ---- gymnasium API ---------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self.start(seed=seed, options=options)
        return self.started(self.sim.frame())

    def step(self, action):
        self.act(action)
        self.sim.step()
        return self.stepped(self.sim.frame())

    # ---- the two halves of reset and step, around the sensors (vector_env.py reads them
    # for many worlds at once) --------------------------------------------------------------
    def start(self, *, seed: int | None = None, options: dict | None = None) -> None:
        """reset's first half: the world chosen and built (no sensor read yet)."""
        super().reset(seed=seed)
        k = int((options or {}).get("world", self.np_random.integers(self.world_count)))
        cfg = self.worlds.config(k)
        self.sim = Simulation(cfg, seed=int(self.np_random.integers(2**31 - 1)), settings=self.settings)
        world = self.sim.world
        if cfg.random is not None and cfg.random.seed is None:      # the layout follows the noise seed
            self.distance = DistanceField(world)
        else:
            self.distance = self.worlds.distance(k)
        color = self.target_color or target_color(world.config, world.config.robots[0]) or DEFAULT_COLOR
        self._weights = color_weights(parse_color(color))
        self.world_label = self.worlds.label(k)
        self.steps, self.collisions = 0, 0
        self._d = self._distance_now()

    def started(self, frame):
        """reset's second half: the first frame's observation and info."""
        self._frame = frame
        return self.observe(), self._info()

    def act(self, action) -> None:
        """step's first half: the wheels commanded (the world steps next)."""
        a = np.clip(np.asarray(action, dtype=float).reshape(2), -epuck.MAX_WHEEL_SPEED, epuck.MAX_WHEEL_SPEED)
        self.act_clipped(float(a[0]), float(a[1]))

    def act_clipped(self, left: float, right: float) -> None:
        """act, the wheel speeds already within the action space."""
        self.sim.command(*epuck.twist_from_wheels(left, right))

    def stepped(self, frame, observe: bool = True):
        """step's second half: the reward, the episode's end and (with `observe`) the
        observation of the new frame."""
        self.steps += 1
        self._frame = frame
        r = self.reward_config
        d = self._distance_now(frame.target_reached)
        reward = -r.step
        if np.isfinite(d) and np.isfinite(self._d):
            reward += r.progress * (self._d - d)
        self._d = d
        collisions = self.sim.world.robots[0].collisions
        reward -= r.collision * (collisions - self.collisions)
        self.collisions = collisions
        terminated = bool(frame.target_reached)
        if terminated:
            reward += r.reach
        truncated = not terminated and self.steps >= self.budget_steps
        return self.observe() if observe else None, float(reward), terminated, truncated, self._info()

    def render(self):
        if self.render_mode == "rgb_array" and self.sim is not None:
            return topdown.render(self.sim.world, px_per_m=200)
        return None

    # ---- helpers ---------------------------------------------------------------------
    def _distance_now(self, reached: bool | None = None) -> float:
        if reached if reached is not None else self.sim.world.target_reached(0):
            return 0.0
        x, y, _ = self.sim.world.robots[0].pose
        return self.distance(x, y)

    def observe(self):
        f = self._frame
        ranges = np.asarray(f.ir.range, dtype=np.float32)
        if self.observation == "report":
            return np.concatenate([ir_inputs(ranges[FRONT]), v_inputs(f.image, self._weights)]).astype(np.float32)
        if self.observation == "learned":
            return learned_observation(ranges, f.image, self._weights)
        ir = np.where(np.isfinite(ranges), np.clip(ranges, 0.0, epuck.IR_MAX_RANGE), epuck.IR_MAX_RANGE)
        return {"ir": ir.astype(np.float32), "camera": np.ascontiguousarray(f.image, dtype=np.uint8)}

    def _info(self) -> dict:
        return {"distance_m": float(self._d), "collisions": self.collisions, "reached": bool(self._frame.target_reached),
                "world": self.world_label, "steps": self.steps}
