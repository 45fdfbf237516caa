"""`python -m epuck_bringup.evaluate`: a controller over N randomly generated worlds.

Each episode's world is the default arena with 4 blocks, the green target and the robot's
start placed by the world generator from seed S * 10000 + i; the controller drives for a
budget of sim time (default 120 s) or until it reaches the target.  The fast path runs the
nodes' own logic in one loop without DDS; `--ros` runs every episode through the real
nodes in-process (lockstep), and both give the same results for the same seed.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from safeio import atomic
from epuck_common.ros_env import keep_dds_local, private_domain

from .controllers import make
from .episode import DEFAULT_BUDGET, Outcome, run_fast, run_fast_robots

WORLD_TEMPLATE = """\
# generated for episode {i} of an evaluation with seed {seed}
arena: {{width: 1.0, height: 1.0, wall_thickness: 0.02, wall_height: 0.1}}
target: green
random: {{blocks: {blocks}, seed: {layout}}}
"""
ROBOTS_TEMPLATE = """\
# generated for episode {i} of an evaluation with seed {seed}: {robots} robots, a target each
arena: {{width: {side}, height: {side}, wall_thickness: 0.02, wall_height: 0.1}}
random: {{blocks: {blocks}, robots: {robots}, seed: {layout}}}
"""


def episode_seed(seed: int, i: int) -> int:
    return seed * 10_000 + i


def write_worlds(folder: Path, seed: int, episodes: int, blocks: int = 4, robots: int = 1) -> list[Path]:
    files = []
    for i in range(episodes):
        s = episode_seed(seed, i)
        path = folder / f"episode_{i:03d}.yml"
        if robots == 1:
            path.write_text(WORLD_TEMPLATE.format(i=i, seed=seed, blocks=blocks, layout=s))
        else:
            path.write_text(ROBOTS_TEMPLATE.format(i=i, seed=seed, blocks=blocks, layout=s, robots=robots,
                                                   side=1.0 if robots <= 2 else 1.5))
        files.append(path)
    return files


def summarize(outcomes: list[Outcome], controller: str, robots: list[str] | None = None) -> dict:
    """`robots`: the robot of each outcome, in a multi-robot evaluation (one outcome per
    robot and episode; the rates are over them)."""
    reached = [o for o in outcomes if o.reached_target]
    episodes = [o.metrics() for o in outcomes]
    if robots:
        episodes = [{"robot": r, **e} for r, e in zip(robots, episodes)]
    return {
        "controller": controller,
        "episodes": episodes,
        "success_rate": len(reached) / len(outcomes) if outcomes else 0.0,
        "mean_time_to_target_s": (sum(o.time_to_target_s for o in reached) / len(reached)) if reached else None,
        "collisions_total": sum(o.collisions for o in outcomes),
    }


def table(summary: dict) -> str:
    several = any("robot" in e for e in summary["episodes"])
    lines = [f"{'episode':>7} {'seed':>8}{' robot  ' if several else ''} {'reached':>8} {'time to target':>15} "
             f"{'collisions':>10} {'path m':>7}"]
    per_episode = len({e["robot"] for e in summary["episodes"]}) if several else 1
    for i, e in enumerate(summary["episodes"]):
        t = f"{e['time_to_target_s']:.2f} s" if e["time_to_target_s"] is not None else "-"
        who = f" {e['robot']:<7}" if several else ""
        lines.append(f"{i // per_episode:>7} {e['seed']:>8}{who} {'yes' if e['reached_target'] else 'no':>8} {t:>15} "
                     f"{e['collisions']:>10} {e['path_length_m']:>7.2f}")
    n = len(summary["episodes"])
    mean = summary["mean_time_to_target_s"]
    lines.append(f"{summary['controller']}: success {summary['success_rate']:.0%} ({round(summary['success_rate'] * n)}/{n}), "
                 f"mean time to target {f'{mean:.2f} s' if mean is not None else '-'}, "
                 f"collisions {summary['collisions_total']} in total, "
                 f"{summary['collisions_total'] / n if n else 0:.2f} per episode")
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m epuck_bringup.evaluate", description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--controller", choices=["ann", "braitenberg"], default="ann")
    p.add_argument("--budget", type=float, default=DEFAULT_BUDGET, help="sim seconds per episode (default 120)")
    p.add_argument("--json", help="write the results to this file")
    p.add_argument("--ros", action="store_true", help="run each episode through the real nodes in-process")
    p.add_argument("--robots", type=int, default=1, metavar="N",
                   help="N robots per episode in one arena, each seeking its own colour (default 1)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.episodes < 1 or args.budget <= 0:
        print("error: --episodes must be at least 1 and --budget positive", file=sys.stderr)
        return 2
    from epuck_sim_node.world_config import ROBOT_TARGETS
    if not 1 <= args.robots <= len(ROBOT_TARGETS):
        print(f"error: --robots must be in 1..{len(ROBOT_TARGETS)}, got {args.robots}", file=sys.stderr)
        return 2
    if args.ros and args.robots > 1:
        print("error: --ros runs one robot's nodes; several robots run on the fast path", file=sys.stderr)
        return 2
    if args.ros and args.controller != "ann":
        print("error: --ros runs the ROS nodes, which are the ann controller", file=sys.stderr)
        return 2
    if args.ros:
        keep_dds_local(private_domain())
    from tqdm import tqdm
    outcomes, names = [], []
    with tempfile.TemporaryDirectory() as tmp:
        worlds = write_worlds(Path(tmp), args.seed, args.episodes, robots=args.robots)
        bar = tqdm(worlds, desc=f"{args.controller}{' (ros)' if args.ros else ''}", unit="episode", file=sys.stderr)
        for i, world in enumerate(bar):
            seed = episode_seed(args.seed, i)
            if args.robots > 1:
                outs = run_fast_robots(world, seed, lambda color: make(args.controller, color), args.budget)
                names += [f"epuck{k + 1}" for k in range(len(outs))]
            elif args.ros:
                from .inprocess import run_ros
                outs = [run_ros(world, seed, args.budget)]
            else:
                outs = [run_fast(world, seed, make(args.controller), args.budget)]
            for out in outs:
                out.world = f"generated, layout seed {seed}"
            outcomes += outs
            bar.set_postfix_str(f"reached {sum(o.reached_target for o in outcomes)}/{len(outcomes)}")
    summary = summarize(outcomes, args.controller, names or None)
    print(table(summary))
    if args.json:
        print(f"wrote {atomic.write_text(args.json, json.dumps(summary, indent=2) + chr(10))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
