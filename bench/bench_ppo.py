"""The peer of the evolved networks: Stable-Baselines3's PPO (its default MLP policy)
trained on EpuckSeek-v0 for as many environment steps as the evolution of the shipped
networks took, then both measured on the same held-out worlds.

    pip install torch==2.13.0 stable-baselines3     # the CPU wheel (make bench does this)
    python bench/bench_ppo.py [--steps N] [--episodes 5] [--seeds 2]

PPO sees what the evolved networks see (observation="report": the six thresholded IR
sensors and the five V bins) and drives the wheels directly (actions rescaled to [-1, 1]);
it trains on the evolution's training families (seed 1000 onwards) with the environment's
documented reward.  Both are then run on every family's held-out worlds (seed 0, as
`evaluate --family all`): the evolved networks inside the full controller, PPO's policy
alone.  Prints success, SPL and collisions of each, and the SPL ratio evolved / PPO;
out/bench/ppo.json.  Not a test: it takes about as long as `make evolve`.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from importlib import resources
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

from results import write  # noqa: E402

EVOLVED = resources.files("ann_core").joinpath("networks", "evolved")


def evolution_steps() -> int:
    from ann_core import serialize
    return sum(int(serialize.load(str(EVOLVED.joinpath(f"{n}.net.yml"))).meta["evolution"]["env_steps"])
               for n in ("avoidance", "seek"))


class PolicyController:
    """PPO's policy as a controller of one sensor frame: the report's inputs in, wheel
    speeds out, as the environment gives and takes them."""

    def __init__(self, model, target_color: str) -> None:
        from epuck_control.avoid import FRONT
        from epuck_control.color import color_weights, parse_color
        self.model, self.front = model, FRONT
        self.weights = color_weights(parse_color(target_color))

    def command(self, t: int, ranges: np.ndarray, rgb: np.ndarray) -> tuple[float, float]:
        from epuck_control.ir import binary_inputs as ir_inputs
        from epuck_common import epuck
        from epuck_control.color import binary_inputs as v_inputs
        obs = np.concatenate([ir_inputs(np.asarray(ranges)[self.front]), v_inputs(rgb, self.weights)]).astype(np.float32)
        action, _ = self.model.predict(obs, deterministic=True)
        left, right = np.clip(action, -1.0, 1.0) * epuck.MAX_WHEEL_SPEED
        return epuck.twist_from_wheels(float(left), float(right))


def progress_lines(total: int, t0: float):
    """A line at every tenth of the training (SB3's own bar needs the rich package)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Progress(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.next = total // 10

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next:
                print(f"  PPO {self.num_timesteps:,}/{total:,} steps, {time.perf_counter() - t0:.0f} s", flush=True)
                self.next += total // 10
            return True
    return Progress()


def make_env():
    import gymnasium as gym
    from gymnasium.wrappers import RescaleAction

    import epuck_gym  # noqa: F401
    one = np.ones(2, dtype=np.float32)
    return RescaleAction(gym.make("EpuckSeek-v0", observation="report"), -one, one)


def measure(make_controller, worlds: list[tuple[str, int]], budget: float) -> dict:
    from epuck_eval.episode import run_fast
    from epuck_eval.evaluate import shortest_for, spl
    rows = []
    for world, seed in worlds:
        L, color = shortest_for(world, seed)
        out = run_fast(world, seed, make_controller(color or "green"), budget)
        rows.append((out.reached_target, spl(out.reached_target, L, out.path_length_m), out.collisions))
    n = len(rows)
    return {"episodes": n, "success_rate": sum(r[0] for r in rows) / n, "spl": sum(r[1] for r in rows) / n,
            "collisions_per_episode": sum(r[2] for r in rows) / n}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, help="PPO's environment steps (default: what the evolution took)")
    p.add_argument("--episodes", type=int, default=5, help="held-out worlds per family (5)")
    p.add_argument("--seeds", type=int, default=2, help="noise seeds per world (2)")
    p.add_argument("--budget", type=float, default=120.0, help="sim s per held-out episode (120, as evaluate)")
    p.add_argument("--envs", type=int, default=os.cpu_count() or 1, help="environment processes for PPO")
    args = p.parse_args()
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    from epuck_eval.controllers import AnnController
    from epuck_eval.families import BASIC, write_family

    torch.set_num_threads(1)
    steps = args.steps or evolution_steps()
    print(f"PPO: {steps:,} environment steps (the evolution's), {args.envs} environments, torch {torch.__version__}")
    envs = make_vec_env(make_env, n_envs=args.envs, seed=0, vec_env_cls=SubprocVecEnv if args.envs > 1 else None)
    model = PPO("MlpPolicy", envs, seed=0, verbose=0, device="cpu")
    t0 = time.perf_counter()
    model.learn(total_timesteps=steps, callback=progress_lines(steps, t0))
    train_s = time.perf_counter() - t0
    envs.close()
    with tempfile.TemporaryDirectory() as tmp:
        worlds = [(str(w), s) for fam in BASIC for w in write_family(Path(tmp), fam, 0, args.episodes)
                  for s in range(args.seeds)]
        t0 = time.perf_counter()
        evolved = measure(lambda color: AnnController(str(EVOLVED.joinpath("avoidance.net.yml")),
                                                      str(EVOLVED.joinpath("seek.net.yml")), color), worlds, args.budget)
        ppo = measure(lambda color: PolicyController(model, color), worlds, args.budget)
        eval_s = time.perf_counter() - t0
    ratio = evolved["spl"] / ppo["spl"] if ppo["spl"] > 0 else math.inf
    print(f"{'':<9} {'success':>8} {'SPL':>6} {'coll/ep':>8}   ({len(worlds)} held-out episodes)")
    for name, r in (("evolved", evolved), ("PPO", ppo)):
        print(f"{name:<9} {r['success_rate']:>8.1%} {r['spl']:>6.3f} {r['collisions_per_episode']:>8.3f}")
    print(f"SPL evolved / PPO: {ratio:.2f} (PPO trained {train_s / 60:.1f} min)")
    write("ppo", {"env_steps": steps, "ppo_train_s": round(train_s, 1), "eval_s": round(eval_s, 1),
                  "evolved": evolved, "ppo": ppo, "spl_ratio_evolved_over_ppo": round(ratio, 3)})
    return 0


if __name__ == "__main__":
    sys.exit(main())
