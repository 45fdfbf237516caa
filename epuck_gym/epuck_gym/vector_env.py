"""`EpuckSeek-v0` batched: N worlds stepped by one call, the Gymnasium `VectorEnv` that
`gymnasium.make_vec("EpuckSeek-v0", num_envs=N)` gives.

Each sub-environment is an `EpuckSeekEnv` (its worlds, its generator, its episode's
bookkeeping), but a step reads every world's sensors at once (epuck_sim_node.batch: the
IR rays, the cameras and their images in compiled loops over all worlds), steps the
physics through Chipmunk's C calls, and builds the observations as arrays (N, ...).  The
episodes are those of N single environments seeded seed, seed + 1, ...: the same
observations, rewards and ends, step by step (tests/unit/epuck_gym/test_vector_env.py
checks it against Gymnasium's SyncVectorEnv over the single env).

Spaces: the single env's, batched (`single_observation_space`, `single_action_space`).
Autoreset: next step (Gymnasium's default): the step after an episode ends resets that
world and returns its first observation, reward 0, neither terminated nor truncated.
Keyword arguments are the single env's (families, worlds, world_seed, budget_s,
observation, target_color, reward, engine); the engine must be "compiled".
"""
from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from epuck_common import epuck
from epuck_gym.env import EpuckSeekEnv
from epuck_sim_node.batch import Batch


class EpuckSeekVectorEnv(VectorEnv):
    metadata = {"render_modes": ["rgb_array"], "render_fps": EpuckSeekEnv.metadata["render_fps"],
                "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 1, render_mode: str | None = None, **kwargs: Any) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        kwargs.pop("max_episode_steps", None)        # the env ends its episodes itself (budget_s)
        if kwargs.get("engine", "compiled") != "compiled":
            raise ValueError("the batched env reads its sensors with the compiled engine: engine must be 'compiled'")
        self.envs = [EpuckSeekEnv(render_mode=render_mode, **kwargs) for _ in range(num_envs)]
        self.num_envs = num_envs
        self.render_mode = render_mode
        self.single_observation_space = self.envs[0].observation_space
        self.single_action_space = self.envs[0].action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._batch = Batch()
        self._autoreset = np.zeros(num_envs, dtype=bool)

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        seeds = _seeds(seed, self.num_envs)
        for env, s in zip(self.envs, seeds):
            env.start(seed=s, options=options)
        self._autoreset[:] = False
        frames = self._frames()
        infos: dict = {}
        for k, (env, frame) in enumerate(zip(self.envs, frames)):
            infos = self._add_info(infos, env.started(frame)[1], k)
        return self._observations(frames), infos

    def step(self, actions):
        m = epuck.MAX_WHEEL_SPEED
        wheels = np.clip(np.asarray(actions, dtype=float).reshape(self.num_envs, 2), -m, m).tolist()
        resetting = self._autoreset.copy()
        for k, env in enumerate(self.envs):
            if resetting[k]:
                env.start()
            else:
                env.act_clipped(*wheels[k])
                env.sim.step()
        frames = self._frames()
        rewards = np.zeros(self.num_envs)
        terminated = np.zeros(self.num_envs, dtype=bool)
        truncated = np.zeros(self.num_envs, dtype=bool)
        infos: dict = {}
        for k, (env, frame) in enumerate(zip(self.envs, frames)):
            if resetting[k]:
                info = env.started(frame)[1]
            else:
                _, rewards[k], terminated[k], truncated[k], info = env.stepped(frame, observe=False)
            infos = self._add_info(infos, info, k)
        self._autoreset = terminated | truncated
        return self._observations(frames), rewards, terminated, truncated, infos

    def render(self):
        if self.render_mode == "rgb_array":
            return tuple(env.render() for env in self.envs)
        return None

    # ---- helpers ---------------------------------------------------------------------
    def _frames(self):
        """Every world's frame, the sensors read in one batch."""
        sims = [env.sim for env in self.envs]
        readings, images = self._batch.sense([sim.world for sim in sims])
        self._images = images
        return [sim.frame_of(ir, images[k]) for k, (sim, ir) in enumerate(zip(sims, readings))]

    def _observations(self, frames):
        """The single env's observations (EpuckSeekEnv._observe) as (N, ...) arrays."""
        if self.envs[0].observation != "sensors":
            return np.stack([env.observe() for env in self.envs])
        ranges = np.stack([f.ir.range for f in frames])                     # (N, 8) float32
        ir = np.where(np.isfinite(ranges), np.clip(ranges, 0.0, epuck.IR_MAX_RANGE), epuck.IR_MAX_RANGE)
        return {"ir": ir.astype(np.float32), "camera": self._images}


def _seeds(seed, n: int) -> list[int | None]:
    """Gymnasium's convention: None for all, an int for seed, seed + 1, ..., or a list."""
    if seed is None:
        return [None] * n
    if isinstance(seed, (int, np.integer)):
        return [int(seed) + k for k in range(n)]
    if len(seed) != n:
        raise ValueError(f"{len(seed)} seeds for {n} environments")
    return list(seed)
