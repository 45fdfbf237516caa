"""`python -m epuck_gym.evolve OUT` (`make evolve`): evolve the controller's avoidance and
seek networks in the simulator, then measure them against the report's networks.

1. layer 1: ann_core/networks/evolved/evolve_avoidance.yml, from the report's trained
   avoidance network, inside the full controller (fitness epuck-avoid);
2. layer 2: evolve_seek.yml, from the report's seek network, with the network of step 1
   as layer 1 (fitness epuck-seek);
3. `evaluate` on eight held-out sets of family worlds (`--family all`, seeds
   HELD_OUT_SEEDS or `--held-out-seeds`, pooled: the training worlds come from seed 1000)
   of the full controller, with and without the reflex, with the report's networks and
   with the evolved ones: OUT/comparison.json and a table, pooled and episode by episode
   (epuck_eval.compare: which differences are more than chance).

Each step is `python -m ann_core train ...` as a user would type it (printed first), so
`--backend ray [--address ...]`, `--workers` and `--resume` go straight to it.  OUT gets the
networks, their learning curves (PNG) and evolve.json (wall time, environment steps,
fitness at the start and at the end).
"""
from __future__ import annotations

import argparse
import json
import re
import sys
import time
from importlib import resources
from pathlib import Path
from typing import Sequence

from ann_core import serialize
from ann_core.cli import main as ann_core_main
from epuck_eval.compare import compare as paired
from epuck_eval.compare import format_table, to_json
from epuck_eval.evaluate import main as evaluate_main


def _packaged(*parts: str) -> str:
    return str(resources.files("ann_core").joinpath(*parts))


def train(case: str, start: str, out: Path, name: str, extra: list[str]) -> list[str]:
    return ["train", case, "--net", start, "-o", str(out / f"{name}.net.yml"), "--plot", str(out / f"{name}.png"),
            *extra]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m epuck_gym.evolve", description=__doc__.splitlines()[0])
    p.add_argument("out", nargs="?", default="out/evolve", help="folder for the results (default out/evolve)")
    p.add_argument("--backend", choices=("local", "ray"), default="local")
    p.add_argument("--address", help="a running Ray cluster (host:port)")
    p.add_argument("--workers", type=int, help="worker processes (default: the cores)")
    p.add_argument("--resume", action="store_true", help="go on from the networks in OUT")
    p.add_argument("--generations", type=int, help="another generation count than the cases' (a quick look)")
    p.add_argument("--population", type=int, help="another population than the cases'")
    p.add_argument("--candidate-episodes", type=int, help="another count of episodes per candidate than the cases'")
    p.add_argument("--validation", type=int, help="another count of validation episodes than the cases'")
    p.add_argument("--no-compare", action="store_true", help="skip the evaluation against the report's networks")
    p.add_argument("--compare-only", action="store_true",
                   help="only compare the networks already in OUT with the report's (for example after a change "
                        "to the controller)")
    p.add_argument("--episodes", type=int, default=10, help="held-out worlds per family in the comparison (10)")
    p.add_argument("--seeds", type=int, default=3, help="noise seeds per held-out world (3)")
    p.add_argument("--held-out-seeds", type=int, nargs="+", default=list(HELD_OUT_SEEDS), metavar="S",
                   help="world seeds of the held-out sets compared on, pooled (default: "
                        f"{' '.join(map(str, HELD_OUT_SEEDS))}; one set of 270 episodes cannot tell the networks' "
                        "success and collisions apart)")
    args = p.parse_args(argv)

    out = Path(args.out)
    if args.compare_only:
        missing = [f for f in ("avoidance.net.yml", "seek.net.yml") if not (out / f).is_file()]
        if missing:
            print(f"error: {out}: no {' and no '.join(missing)} to compare (evolve them first)", file=sys.stderr)
            return 2
        return compare_with_reports(out, args.episodes, args.seeds, args.workers, args.held_out_seeds)
    out.mkdir(parents=True, exist_ok=True)
    extra = ["--backend", args.backend] + (["--address", args.address] if args.address else [])
    extra += (["--workers", str(args.workers)] if args.workers else []) + (["--resume"] if args.resume else [])
    cases = {"avoidance": _packaged("networks", "evolved", "evolve_avoidance.yml"),
             "seek": _packaged("networks", "evolved", "evolve_seek.yml")}
    changes = {k: v for k, v in (("generations", args.generations), ("population", args.population),
                                 ("episodes", args.candidate_episodes), ("validation", args.validation))
               if v is not None}
    if changes:
        cases = {name: _changed(path, changes, out) for name, path in cases.items()}
    steps = [
        train(cases["avoidance"], _packaged("networks", "avoidance.net.yml"), out, "avoidance", extra),
        train(cases["seek"], _packaged("networks", "seek.net.yml"), out, "seek",
              extra + ["--option", f"avoid_network={out / 'avoidance.net.yml'}"]),
    ]
    t0 = time.perf_counter()
    for step in steps:
        print("$ python -m ann_core " + " ".join(step), flush=True)
        code = ann_core_main(step)
        if code not in (0, 1):
            return code
    wall = time.perf_counter() - t0
    summary = summarize(out, wall, args.backend)
    (out / "evolve.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"evolved both networks in {wall / 60:.1f} min ({summary['env_steps']:,} environment steps); "
          f"{out / 'evolve.json'}")
    if args.no_compare:
        return 0
    return compare_with_reports(out, args.episodes, args.seeds, args.workers, args.held_out_seeds)


def summarize(out: Path, wall: float, backend: str) -> dict:
    """evolve.json: the run's wall time and steps, and each network's fitness at the start
    and at the end, on its training and its validation episodes."""
    summary = {"wall_time_s": round(wall, 1), "backend": backend, "networks": {}}
    for name in ("avoidance", "seek"):
        evo = serialize.load(out / f"{name}.net.yml").meta["evolution"]
        summary["networks"][name] = {"file": str(out / f"{name}.net.yml"), "generations": evo["generations_done"],
                                     "env_steps": evo["env_steps"], "start_fitness": evo["start_fitness"],
                                     "kept_fitness": evo["best_fitness"],
                                     "start_validation": evo.get("start_validation"),
                                     "kept_validation": evo.get("best_validation")}
    summary["env_steps"] = sum(n["env_steps"] for n in summary["networks"].values())
    return summary


def _changed(case: str, changes: dict, out: Path) -> str:
    """A copy of a case with other counts (beside the networks it makes; the copy's first
    line says so)."""
    text = Path(case).read_text()
    for key, value in changes.items():
        text = re.sub(rf"^(\s+{key}: )\d+", rf"\g<1>{value}", text, flags=re.M)
    copy = out / Path(case).name
    copy.write_text(f"# {Path(case).name} with {', '.join(f'{k} {v}' for k, v in changes.items())}\n" + text)
    return str(copy)


# the held-out world sets of the comparison (their worlds from these seeds; the training
# worlds come from seed 1000, the validation worlds from 1001)
HELD_OUT_SEEDS = (0, 7, 21, 33, 41, 55, 63, 77)

# where the networks are compared: the launcher's controller, and the same without the
# arbiter's reflex (there the collisions are the networks' own doing)
COMPARED = {"full": [], "no-reflex": ["--no-reflex"]}


def compare_with_reports(out: Path, episodes: int, seeds: int, workers: int | None,
            world_seeds: Sequence[int] = HELD_OUT_SEEDS) -> int:
    """The full controller, with and without the reflex, with the report's networks and with
    the evolved ones, on the same held-out worlds: each set of `world_seeds`, pooled (each
    row weighted by its episodes; the sets' own rows under `per_set`)."""
    common = ["--family", "all", "--episodes", str(episodes), "--seeds", str(seeds), "--controller", "ann"] + (
        ["--workers", str(workers)] if workers else [])
    keys = ("success_rate", "spl", "collisions_per_episode", "mean_time_with_failures_s")
    table: dict[str, dict] = {}
    comparisons = {}                                        # controller -> epuck_eval.compare.Comparison
    for controller, switch in COMPARED.items():
        rows_of: dict[str, list[dict]] = {}                 # label -> every episode's row, all sets
        for label, nets in (("report", []), ("evolved", ["--avoid-network", str(out / "avoidance.net.yml"),
                                                         "--seek-network", str(out / "seek.net.yml")])):
            per_set = {}
            for world_seed in world_seeds:
                path = out / f"evaluate_{label}_{controller}_seed{world_seed}.json"
                args = common + ["--seed", str(world_seed)] + switch + nets
                print(f"$ python -m epuck_eval.evaluate {' '.join(args)} --json {path}", flush=True)
                code = evaluate_main(args + ["--json", str(path)])
                if code != 0:
                    return code
                r = json.loads(path.read_text())
                rows_of.setdefault(label, []).extend(r["results"])
                per_set[str(world_seed)] = {k: r[k] for k in keys} | {"episodes": r["episodes"]}
            n = sum(r["episodes"] for r in per_set.values())
            pooled = {k: round(sum(r[k] * r["episodes"] for r in per_set.values()) / n, 4) for k in keys}
            table.setdefault(controller, {})[label] = pooled | {"episodes": n, "per_set": per_set}
        # episode by episode (the same worlds and noise seeds): which differences are more than chance
        comparisons[controller] = paired(rows_of["report"], rows_of["evolved"])
        table[controller]["paired"] = to_json(comparisons[controller])
    (out / "comparison.json").write_text(json.dumps(table, indent=2) + "\n")
    print(f"\n{'controller':<10} {'networks':<10} {'episodes':>8} {'success':>8} {'SPL':>6} {'coll/ep':>8} "
          f"{'time (fail=budget)':>19}")
    for controller, rows in table.items():
        for label in ("report", "evolved"):
            r = rows[label]
            print(f"{controller:<10} {label:<10} {r['episodes']:>8} {r['success_rate']:>8.1%} {r['spl']:>6.3f} "
                  f"{r['collisions_per_episode']:>8.3f} {r['mean_time_with_failures_s']:>17.1f} s")
    for controller, comparison in comparisons.items():
        print(f"\n{controller}, episode by episode (epuck_eval.compare):")
        print(format_table(comparison, ("report", "evolved")))
    print(f"{out / 'comparison.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
