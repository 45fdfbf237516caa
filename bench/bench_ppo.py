"""The peer of the learned networks: Stable-Baselines3's PPO (its default MLP policy)
trained on EpuckSeek-v0 for as many environment steps as the networks it is set against
took, then both measured on the same held-out worlds.

    pip install torch==2.13.0 stable-baselines3     # the CPU wheel (make bench does this)
    python bench/bench_ppo.py [--against evolved|learned] [--steps N] [--episodes 5] [--seeds 2]

`--against evolved` (default): PPO sees what the evolved networks see (observation="report":
the six thresholded IR sensors and the five V bins), for the evolution's step count, and
the evolved networks run inside the full controller.  `--against learned`: PPO sees what
the learned controller sees (observation="learned": the six IR sensors' nearness and the 8
column shares), for as many steps as the shipped learned networks' `make learn` took
(ann_core/networks/learned/learn.json: its training and validation episodes, and the
REINFORCE updates of its fusion network), and the
learned controller and the full one are measured beside it.  Either way PPO drives the
wheels directly (actions rescaled to [-1, 1]) and trains on the training families (seed
1000 onwards, make learn's and the evolution's) with the environment's documented reward.
Every controller is then run on every family's held-out worlds (seed 0, as `evaluate
--family all`).  Prints success, SPL and collisions of each, and the SPL ratio;
out/bench/ppo.json (ppo_learned.json with --against learned).  Not a test.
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


def learned_steps() -> int:
    """The environment steps of the shipped learned networks' make learn."""
    import json
    doc = json.loads(resources.files("ann_core").joinpath("networks", "learned", "learn.json").read_text())
    return int(doc["env_steps"]) + int(doc.get("reinforce", {}).get("env_steps", 0))


class PolicyController:
    """PPO's policy as a controller of one sensor frame: the environment's observation
    (`observation`: report or learned) in, wheel speeds out, as the environment gives and
    takes them."""

    def __init__(self, model, target_color: str, observation: str = "report") -> None:
        from epuck_control.avoid import FRONT
        from epuck_control.color import color_weights, parse_color
        self.model, self.front, self.observation = model, FRONT, observation
        self.weights = color_weights(parse_color(target_color))

    def command(self, t: int, ranges: np.ndarray, rgb: np.ndarray) -> tuple[float, float]:
        from epuck_control.ir import binary_inputs as ir_inputs
        from epuck_common import epuck
        from epuck_control.color import binary_inputs as v_inputs
        from epuck_gym.env import learned_observation
        if self.observation == "learned":
            obs = learned_observation(ranges, rgb, self.weights)
        else:
            obs = np.concatenate([ir_inputs(np.asarray(ranges)[self.front]), v_inputs(rgb, self.weights)]
                                 ).astype(np.float32)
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


def make_env(observation: str = "report"):
    import gymnasium as gym
    from gymnasium.wrappers import RescaleAction

    import epuck_gym  # noqa: F401
    one = np.ones(2, dtype=np.float32)
    return RescaleAction(gym.make("EpuckSeek-v0", observation=observation), -one, one)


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
    p.add_argument("--against", choices=("evolved", "learned"), default="evolved",
                   help="the networks PPO is set against: their inputs and their step count (default evolved)")
    p.add_argument("--steps", type=int, help="PPO's environment steps (default: what those networks took)")
    p.add_argument("--episodes", type=int, default=5, help="held-out worlds per family (5)")
    p.add_argument("--seeds", type=int, default=2, help="noise seeds per world (2)")
    p.add_argument("--budget", type=float, default=120.0, help="sim s per held-out episode (120, as evaluate)")
    p.add_argument("--envs", type=int, default=os.cpu_count() or 1, help="environment processes for PPO")
    args = p.parse_args()
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    from epuck_eval.controllers import AnnController, LearnedController
    from epuck_eval.families import BASIC, write_family

    torch.set_num_threads(1)
    learned = args.against == "learned"
    observation = "learned" if learned else "report"
    steps = args.steps or (learned_steps() if learned else evolution_steps())
    print(f"PPO: {steps:,} environment steps (the {args.against} networks'), {args.envs} environments, "
          f"observation {observation}, torch {torch.__version__}")
    envs = make_vec_env(lambda: make_env(observation), n_envs=args.envs, seed=0,
                        vec_env_cls=SubprocVecEnv if args.envs > 1 else None)
    model = PPO("MlpPolicy", envs, seed=0, verbose=0, device="cpu")
    t0 = time.perf_counter()
    model.learn(total_timesteps=steps, callback=progress_lines(steps, t0))
    train_s = time.perf_counter() - t0
    envs.close()
    with tempfile.TemporaryDirectory() as tmp:
        worlds = [(str(w), s) for fam in BASIC for w in write_family(Path(tmp), fam, 0, args.episodes)
                  for s in range(args.seeds)]
        t0 = time.perf_counter()
        if learned:
            mine = {"learned": measure(lambda color: LearnedController(color), worlds, args.budget),
                    "full": measure(lambda color: AnnController(target_color=color), worlds, args.budget)}
        else:
            mine = {"evolved": measure(lambda color: AnnController(str(EVOLVED.joinpath("avoidance.net.yml")),
                                                                   str(EVOLVED.joinpath("seek.net.yml")), color),
                                       worlds, args.budget)}
        ppo = measure(lambda color: PolicyController(model, color, observation), worlds, args.budget)
        eval_s = time.perf_counter() - t0
    ratio = mine[args.against]["spl"] / ppo["spl"] if ppo["spl"] > 0 else math.inf
    print(f"{'':<9} {'success':>8} {'SPL':>6} {'coll/ep':>8}   ({len(worlds)} held-out episodes)")
    for name, r in (*mine.items(), ("PPO", ppo)):
        print(f"{name:<9} {r['success_rate']:>8.1%} {r['spl']:>6.3f} {r['collisions_per_episode']:>8.3f}")
    print(f"SPL {args.against} / PPO: {ratio:.2f} (PPO trained {train_s / 60:.1f} min)")
    write("ppo_learned" if learned else "ppo", {"env_steps": steps, "observation": observation,
                                                "ppo_train_s": round(train_s, 1), "eval_s": round(eval_s, 1), **mine,
                                                "ppo": ppo, f"spl_ratio_{args.against}_over_ppo": round(ratio, 3)})
    return 0


if __name__ == "__main__":
    sys.exit(main())
