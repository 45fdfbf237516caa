"""`python -m epuck_eval.evaluate`: controllers over many worlds, measured as navigation is.

    python -m epuck_eval.evaluate                                  # 20 generated 1 m arenas
    python -m epuck_eval.evaluate --families                       # the world families
    python -m epuck_eval.evaluate --family all --episodes 10 --seeds 5 --controller ann braitenberg \\
        --json out/eval.json --plot out/eval.png
    python -m epuck_eval.evaluate --worlds my_worlds/ 'more/*.yml' --target-color red

Worlds: `--family NAME` (repeatable, or `all`) generates `--episodes` worlds of each family
from `--seed` (see families.py); `--worlds` takes world files, folders and globs; without
either, `--episodes` 1 m arenas with four blocks from the world generator (seed S * 10000 + i,
as before).  Each world runs `--seeds` times with noise seeds 0..K-1 (the generated arenas:
their own seed).  The seek layer seeks the colour of the world's target block
(`--target-color` overrides it).  An episode lasts `--budget` s of sim time or until the
target is reached.

Metrics: success; time to target; SPL = S * L / max(P, L) (Anderson et al. 2018), with P the
path driven and L the shortest collision-free path to the reach distance (shortest_path.py:
a 1 cm occupancy grid of the world inflated by the robot's radius, movable blocks counted as
obstacles); collisions; path length; time stuck (moved less than 1 cm and turned less than
0.3 rad in the 2 s before).  The mean time to target is over the successes and, as
`mean_time_with_failures_s`, over every episode with a failure counted at the budget.
The fast path runs the nodes' own classes in one loop without DDS, over `--workers`
processes (the results do not depend on their number); `--ros` runs each episode through
the real nodes in-process.
"""
from __future__ import annotations

import argparse
import contextlib
import glob
import io
import json
import math
import multiprocessing as mp
import os
import sys
import tempfile
from importlib import metadata
from pathlib import Path

import numpy as np

from epuck_common.ros_env import keep_dds_local, private_domain
from epuck_control import learned
from epuck_control.avoid import AvoidanceLayer
from epuck_control.color import DEFAULT_COLOR, color_problem
from epuck_control.fusion import Fusion
from epuck_control.seek import SeekLayer
from epuck_control.settings import REFLEX, SEEK_WEIGHT, seek_weight_problem
from epuck_control.wander import WanderLayer
from epuck_eval.controllers import CONTROLLER_NAMES, make
from epuck_eval.episode import DEFAULT_BUDGET, Outcome, run_fast, run_fast_robots
from epuck_eval.families import BASIC, FAMILIES, HARD, robots_world, write_family
from epuck_eval.shortest_path import shortest_path_length
from epuck_eval.targets import check_targets, target_color
from epuck_sim_node.world import ENGINES, SimSettings, World
from epuck_sim_node.world_config import ROBOT_TARGETS, load_world
from safeio import atomic
from safeio.errors import InputError, did_you_mean

WORLD_TEMPLATE = """\
# generated for episode {i} of an evaluation with seed {seed}
arena: {{width: 1.0, height: 1.0, wall_thickness: 0.02, wall_height: 0.1}}
target: green
random: {{blocks: {blocks}, seed: {layout}}}
"""
STUCK_WINDOW = 2.0          # s
STUCK_MOVE = 0.01           # m
STUCK_TURN = 0.3            # rad

DEFAULT_ENGINE = SimSettings.engine     # the fast path's sensors (epuck_sim_node/compiled.py); the rows are the same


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
            path.write_text(robots_world(robots, s, blocks, f"generated for episode {i} of an evaluation with "
                                                          f"seed {seed}: {robots} robots, a target each"))
        files.append(path)
    return files


def world_paths(specs: list[str]) -> list[Path]:
    """World files from files, folders (their *.yml, sorted) and globs; InputError when a
    spec names nothing."""
    out: list[Path] = []
    for spec in specs:
        p = Path(spec)
        if p.is_dir():
            found = sorted(p.glob("*.yml")) + sorted(p.glob("*.yaml"))
        elif p.is_file():
            found = [p]
        else:
            found = sorted(Path(f) for f in glob.glob(spec) if Path(f).is_file())
        if not found:
            raise InputError("no world files there (a file, a folder of *.yml, or a glob)", file=spec)
        out += found
    return out


def time_stuck(trajectory: list[tuple[float, float, float, float]]) -> float:
    """Seconds in which the robot had moved < 1 cm and turned < 0.3 rad over the last 2 s."""
    if len(trajectory) < 2:
        return 0.0
    stuck, j = 0.0, 0
    for i in range(1, len(trajectory)):
        t, x, y, yaw = trajectory[i]
        while trajectory[j][0] < t - STUCK_WINDOW:
            j += 1
        if t - trajectory[0][0] < STUCK_WINDOW:
            continue
        _, x0, y0, yaw0 = trajectory[j]
        turned = abs(math.atan2(math.sin(yaw - yaw0), math.cos(yaw - yaw0)))
        if math.hypot(x - x0, y - y0) < STUCK_MOVE and turned < STUCK_TURN:
            stuck += t - trajectory[i - 1][0]
    return stuck


def spl(reached: bool, shortest: float, driven: float) -> float:
    if not reached or not math.isfinite(shortest):
        return 0.0
    return shortest / max(driven, shortest) if max(driven, shortest) > 0 else 1.0


# ---- one episode (in a worker process) -------------------------------------------------

_SHORTEST: dict[tuple[str, int], tuple[float, str | None]] = {}


def shortest_for(world_file: str, seed: int) -> tuple[float, str | None]:
    """L of a world and the colour of its target, cached per process and layout: the world
    is built and searched once, whatever the number of noise seeds."""

    cfg = load_world(world_file)
    key = (world_file, seed if (cfg.random is not None and cfg.random.seed is None) else 0)
    if key not in _SHORTEST:
        world = World(cfg, seed=seed)
        _SHORTEST[key] = (shortest_path_length(world), target_color(world.config, world.config.robots[0]))
    return _SHORTEST[key]


def run_episode(task: dict, runners=None) -> dict:
    """One episode: the task's world, noise seed and controller; its result row
    (`runners`: for --ros tasks, the registered ROS runners (`ros_runners()`), whose nodes
    go on from one episode to the next; without it the episode gets a system of its own)."""
    if task.get("ros") and runners is None:
        with ros_runners()() as own:
            return run_episode(task, own)
    L, color = shortest_for(task["world"], task["seed"])
    color = task.get("target_color") or color or DEFAULT_COLOR
    arbiter = {"reflex": task["reflex"], "seek_weight": task["seek_weight"]}
    if task.get("ros"):
        system = "learned" if task["controller"] == "learned" else "full"
        out = runners.get(**arbiter, controller=system).run(task["world"], task["seed"], task["budget"],
                                                            target_color=color)
    else:
        controller = make(task["controller"], color, task.get("avoid_network"), task.get("seek_network"),
                          task.get("wander_network"), **arbiter, learned_networks=task.get("learned_networks"))
        out = run_fast(task["world"], task["seed"], controller, task["budget"],
                       settings=SimSettings(engine=task.get("engine", DEFAULT_ENGINE)))
    return result_row(task, out, L, color)


RUNNERS_GROUP = "epuck_eval.runners"


def ros_runners():
    """The class that runs --ros episodes, registered under the entry point `ros` of the
    group `epuck_eval.runners` (epuck_bringup's in-process runner): the evaluation knows
    no ROS, the package that does declares it.  `with ros_runners()() as runners:`
    `runners.get(reflex=..., seek_weight=...).run(world, seed, budget, target_color=...)`."""
    for ep in metadata.entry_points(group=RUNNERS_GROUP):
        if ep.name == "ros":
            return ep.load()
    raise InputError("no ROS episode runner is installed (epuck_bringup declares it)", file="--ros")


def result_row(task: dict, out: Outcome, L: float, color: str) -> dict:
    P = out.path_length_m
    return {"world": task["label"], "family": task["family"], "seed": task["seed"], "target_color": color,
            "reached_target": out.reached_target,
            "time_to_target_s": None if out.time_to_target_s is None else round(out.time_to_target_s, 3),
            "collisions": out.collisions, "path_length_m": round(P, 4),
            "shortest_path_m": round(L, 4) if math.isfinite(L) else None,
            "spl": round(spl(out.reached_target, L, P), 4), "time_stuck_s": round(time_stuck(out.trajectory), 3)}


# ---- summaries -------------------------------------------------------------------------

def summarize(rows: list[dict], controller: str, budget: float) -> dict:
    n = len(rows)
    reached = [r for r in rows if r["reached_target"]]
    times = [r["time_to_target_s"] for r in reached]
    return {
        "controller": controller,
        "episodes": n,
        "success_rate": round(len(reached) / n, 4) if n else 0.0,
        "spl": round(sum(r["spl"] for r in rows) / n, 4) if n else 0.0,
        "collisions_per_episode": round(sum(r["collisions"] for r in rows) / n, 4) if n else 0.0,
        "collisions_total": sum(r["collisions"] for r in rows),
        "mean_time_to_target_s": round(sum(times) / len(times), 3) if times else None,
        "mean_time_with_failures_s": round(sum(r["time_to_target_s"] if r["reached_target"] else budget
                                               for r in rows) / n, 3) if n else None,
        "time_stuck_s_per_episode": round(sum(r["time_stuck_s"] for r in rows) / n, 3) if n else 0.0,
        "results": rows,
    }


def by_family(rows: list[dict]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for r in rows:
        out.setdefault(r["family"], []).append(r)
    return out


def family_table(summaries: list[dict], budget: float) -> str:
    """Per family and controller: success, SPL, collisions per episode, mean times."""
    head = (f"{'family':<12} {'controller':<12} {'episodes':>8} {'success':>8} {'SPL':>6} {'coll/ep':>8} "
            f"{'time (succ.)':>12} {'time (all)':>10} {'stuck/ep':>9}")
    lines = [head, "-" * len(head)]
    families = list(by_family(summaries[0]["results"]))
    for fam in families + ["all"]:
        for s in summaries:
            rows = s["results"] if fam == "all" else by_family(s["results"])[fam]
            f = summarize(rows, s["controller"], budget)
            t = f"{f['mean_time_to_target_s']:.1f} s" if f["mean_time_to_target_s"] is not None else "-"
            lines.append(f"{fam:<12} {s['controller']:<12} {f['episodes']:>8} {f['success_rate']:>8.0%} "
                         f"{f['spl']:>6.2f} {f['collisions_per_episode']:>8.2f} {t:>12} "
                         f"{f['mean_time_with_failures_s']:>8.1f} s {f['time_stuck_s_per_episode']:>7.1f} s")
    return "\n".join(lines)


def draw(summaries: list[dict], budget: float, file: Path) -> Path:
    """Success and SPL per family, a bar per controller."""

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    families = list(by_family(summaries[0]["results"])) + ["all"]
    fig, axes = plt.subplots(2, 1, figsize=(max(7.0, 1.1 * len(families) + 2), 6.2), sharex=True)
    width = 0.8 / len(summaries)
    x = np.arange(len(families))
    for k, s in enumerate(summaries):
        per = [summarize(s["results"] if f == "all" else by_family(s["results"])[f], s["controller"], budget)
               for f in families]
        for ax, key in zip(axes, ("success_rate", "spl")):
            ax.bar(x + (k - (len(summaries) - 1) / 2) * width, [p[key] for p in per], width,
                   label=f"{s['controller']} ({s[key]:.2f} overall)")
    for ax, label in zip(axes, ("success rate", "SPL")):
        ax.set_ylim(0, 1.05)
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
    axes[1].set_xticks(x, families, rotation=20)
    n = summaries[0]["episodes"]
    fig.suptitle(f"{n} episodes per controller, {budget:g} s budget: success and SPL by world family", fontsize=11)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return atomic.write_bytes(file, buf.getvalue())


# ---- the command line ------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m epuck_eval.evaluate", description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=20, help="worlds per family, or generated arenas (default 20)")
    p.add_argument("--seed", type=int, default=0, help="seed of the generated worlds (default 0)")
    p.add_argument("--family", action="append", metavar="NAME",
                   help="a world family (repeatable; 'all': the nine basic ones; 'hard': the harder ones, cul-de-sacs, "
                        "rooms, 3 m and dense arenas, narrow corridors)")
    p.add_argument("--families", action="store_true", help="list the world families and exit")
    p.add_argument("--worlds", nargs="+", metavar="PATH", help="world files, folders of *.yml, or globs")
    p.add_argument("--seeds", type=int, default=1, metavar="K", help="noise seeds 0..K-1 per world (default 1)")
    p.add_argument("--controller", nargs="+", choices=CONTROLLER_NAMES, default=["ann"],
                   help="one or more: ann (default: all three layers), learned (networks learned from the "
                        "world, epuck_gym.learn), braitenberg, no-seek (camera image blank), no-wander (the "
                        "report's two layers), avoid-only")
    p.add_argument("--learned-networks", metavar="DIR",
                   help="the learned controller's networks: a folder with avoid, seek and fusion .net.yml "
                        "(default: the shipped ones, ann_core/networks/learned)")
    p.add_argument("--avoid-network", help="avoidance network file for the ann controllers")
    p.add_argument("--seek-network", help="seek network file for the ann controllers")
    p.add_argument("--wander-network", help="wander network file for the ann controllers")
    p.add_argument("--target-color", help="seek this colour in every world (default: each world's target's)")
    p.add_argument("--budget", type=float, default=DEFAULT_BUDGET, help="sim seconds per episode (default 120)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="parallel episodes (default: the cores)")
    p.add_argument("--json", help="write the results to this file (a list of them for several controllers)")
    p.add_argument("--plot", metavar="PNG", help="draw success and SPL per family and controller")
    p.add_argument("--ros", action="store_true", help="run each episode through the real nodes in-process")
    p.add_argument("--reflex", action=argparse.BooleanOptionalAction, default=REFLEX,
                   help="the ann controllers with the arbiter's safety reflex (default: on; not in the report)")
    p.add_argument("--seek-weight", type=float, default=SEEK_WEIGHT,
                   help=f"the ann controllers' weight of the seek layer (the arbiter's seek_weight; "
                        f"default {SEEK_WEIGHT:g}, the report's {Fusion().seek_weight:g})")
    p.add_argument("--engine", choices=ENGINES, default=DEFAULT_ENGINE,
                   help="the fast path's sensors: compiled (numba, the default) or reference (pymunk's and "
                        "numpy's rays); the same episodes either way")
    p.add_argument("--robots", type=int, default=1, metavar="N",
                   help="N robots per episode in one arena, each seeking its own colour (default 1)")
    return p


def check(args) -> None:
    """Every argument checked before any episode runs (InputError otherwise)."""

    if args.episodes < 1:
        raise InputError(f"must be at least 1, got {args.episodes}", file="--episodes")
    if not (math.isfinite(args.budget) and args.budget > 0):
        raise InputError(f"must be a positive number of sim seconds, got {args.budget}", file="--budget")
    if args.seeds < 1:
        raise InputError(f"must be at least 1, got {args.seeds}", file="--seeds")
    if args.workers < 1:
        raise InputError(f"must be at least 1, got {args.workers}", file="--workers")
    problem = seek_weight_problem(args.seek_weight)
    if problem:
        raise InputError(problem, file="--seek-weight")
    if not 1 <= args.robots <= len(ROBOT_TARGETS):
        raise InputError(f"must be in 1..{len(ROBOT_TARGETS)}, got {args.robots}", file="--robots")
    if args.robots > 1 and (args.ros or args.family or args.worlds):
        raise InputError("several robots run in generated arenas, on the fast path (no --ros, --family, --worlds)",
                         file="--robots")
    if args.ros and not set(args.controller) <= {"ann", "learned"}:
        raise InputError("--ros runs the ROS nodes, which are the ann and the learned controllers", file="--ros")
    if args.ros and args.learned_networks:
        raise InputError("--ros runs the nodes with the shipped learned networks (give the nodes' network "
                         "parameters to the launcher instead)", file="--learned-networks")
    for name in args.family or []:
        if name not in ("all", "hard") and name not in FAMILIES:
            raise InputError(f"unknown family '{name}'{did_you_mean(name, FAMILIES)}; --families lists them",
                             file="--family")
    if args.target_color:
        if color_problem(args.target_color):
            raise InputError(color_problem(args.target_color), file="--target-color")
    if args.avoid_network:
        AvoidanceLayer.from_file(args.avoid_network)
    if args.seek_network:
        SeekLayer.from_file(args.seek_network)
    if args.wander_network:
        WanderLayer.from_file(args.wander_network)
    if args.learned_networks or "learned" in args.controller:
        for name in learned.SIZES:
            learned.load(name, str(Path(args.learned_networks) / f"{name}.net.yml") if args.learned_networks else None)
    for path in world_paths(args.worlds) if args.worlds else []:
        config = load_world(path)
        if not args.target_color:
            check_targets(path, config)
    if args.json:
        atomic.check_target(args.json, "--json")
    if args.plot:
        atomic.check_target(args.plot, "--plot", ".png")


def family_names(asked: list[str]) -> list[str]:
    """The families of --family: each name, `all` the nine basic ones, `hard` the harder
    ones (families.py), each once, in the order asked."""
    out: list[str] = []
    for name in asked:
        for f in BASIC if name == "all" else HARD if name == "hard" else (name,):
            if f not in out:
                out.append(f)
    return out


def tasks_for(args, folder: Path) -> list[dict]:
    worlds: list[tuple[str, str, list[int]]] = []          # (file, family, noise seeds)
    seeds = list(range(args.seeds))
    for name in family_names(args.family or []):
        worlds += [(str(p), name, seeds) for p in write_family(folder, name, args.seed, args.episodes)]
    for p in world_paths(args.worlds) if args.worlds else []:
        worlds.append((str(p), "worlds", seeds))
    if not worlds:
        for i, p in enumerate(write_worlds(folder, args.seed, args.episodes)):
            s = episode_seed(args.seed, i)
            worlds.append((str(p), "generated", [s + k for k in range(args.seeds)]))
    tasks = []
    for controller in args.controller:
        for file, family, world_seeds in worlds:
            label = Path(file).name if family != "worlds" else file
            for s in world_seeds:
                tasks.append({"world": file, "label": label, "family": family, "seed": s, "controller": controller,
                              "budget": args.budget, "ros": args.ros, "target_color": args.target_color,
                              "avoid_network": args.avoid_network, "seek_network": args.seek_network,
                              "wander_network": args.wander_network, "reflex": args.reflex,
                              "seek_weight": args.seek_weight, "engine": args.engine,
                              "learned_networks": args.learned_networks})
    return tasks


def run_tasks(tasks: list[dict], workers: int, desc: str) -> list[dict]:
    """Every task's row, in task order, over `workers` processes."""
    from tqdm import tqdm
    bar = tqdm(total=len(tasks), desc=desc, unit="episode", file=sys.stderr, disable=None)
    rows: list[dict] = []
    try:
        if workers <= 1 or len(tasks) <= 1:
            with ros_runners()() if any(t.get("ros") for t in tasks) else contextlib.nullcontext() as runners:
                for t in tasks:
                    rows.append(run_episode(t, runners))
                    bar.update()
        else:
            with mp.get_context("fork").Pool(workers) as pool:
                for row in pool.imap(run_episode, tasks, chunksize=1):
                    rows.append(row)
                    bar.update()
                    bar.set_postfix_str(f"reached {sum(r['reached_target'] for r in rows)}/{len(rows)}")
    finally:
        bar.close()
    return rows


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.families:
        for name, (text, _) in FAMILIES.items():
            print(f"{name:<12} {text}")
        return 0
    try:
        check(args)
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if args.ros:
        keep_dds_local(private_domain())
        args.workers = 1                   # one ROS context at a time in this process
    if args.robots > 1:
        return main_robots(args)
    with tempfile.TemporaryDirectory() as tmp:
        tasks = tasks_for(args, Path(tmp))
        rows = run_tasks(tasks, args.workers, "evaluate")
    summaries = []
    for controller in args.controller:
        mine = [r for r, t in zip(rows, tasks) if t["controller"] == controller]
        summaries.append({**summarize(mine, controller, args.budget), "reflex": args.reflex,
                          "seek_weight": args.seek_weight})
    print(family_table(summaries, args.budget))
    if args.json:
        doc = summaries[0] if len(summaries) == 1 else summaries
        print(f"wrote {atomic.write_text(args.json, json.dumps(doc, indent=2) + chr(10))}")
    if args.plot:
        print(f"wrote {draw(summaries, args.budget, Path(args.plot))}")
    return 0


def main_robots(args) -> int:
    """Several robots per episode: generated arenas, a row per robot and episode."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for controller in args.controller:
            for i, world in enumerate(write_worlds(Path(tmp), args.seed, args.episodes, robots=args.robots)):
                seed = episode_seed(args.seed, i)
                colors: list[str] = []
                outs = run_fast_robots(world, seed, lambda color, c=controller: colors.append(color) or make(
                                           c, color, reflex=args.reflex, seek_weight=args.seek_weight),
                                       args.budget, settings=SimSettings(engine=args.engine))
                for k, out in enumerate(outs):
                    row = result_row({"label": world.name, "family": "generated", "seed": seed}, out, math.inf,
                                     colors[k])
                    rows.append({"robot": f"epuck{k + 1}", "controller": controller, **row})
    summaries = [{**summarize([r for r in rows if r["controller"] == c], c, args.budget), "reflex": args.reflex,
                  "seek_weight": args.seek_weight} for c in args.controller]
    for s in summaries:
        print(f"{s['controller']}: {s['episodes']} robot-episodes, success {s['success_rate']:.0%}, "
              f"collisions {s['collisions_per_episode']:.2f} per robot and episode")
        for r in s["results"]:
            t = f"{r['time_to_target_s']:.2f} s" if r["time_to_target_s"] is not None else "-"
            print(f"  seed {r['seed']:>6} {r['robot']:<7} reached {'yes' if r['reached_target'] else 'no ':<3} "
                  f"{t:>9}  collisions {r['collisions']}")
    if args.json:
        doc = summaries[0] if len(summaries) == 1 else summaries
        print(f"wrote {atomic.write_text(args.json, json.dumps(doc, indent=2) + chr(10))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
