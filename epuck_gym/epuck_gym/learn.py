"""`python -m epuck_gym.learn OUT` (`make learn`): the learned controller, by imitation of
a privileged expert with DAgger, ann_core the learning engine.

Each iteration i:
1. drives `episodes` training episodes (new generated worlds of the training families,
   from world seed 1000 on, which `evaluate` never uses), each frame by the expert with
   probability beta_i = 0.5^i (iteration 0: the expert alone, behaviour cloning), else by
   the learner, every frame labelled with the expert's wheels (dagger.py);
2. adds the rows to the data set (at most `max_rows`, a seeded sample) and writes it as
   three ordinary ann_core case files, one per network (OUT/latest/avoid.yml, seek.yml,
   fusion.yml: `python -m ann_core check` reads them);
3. trains each network from them by backpropagation (ann_core's train_backprop, from the
   seed): avoid and seek on the expert's wheels from their own sensors, then fusion on the
   expert's wheels from the two trained networks' suggestions;
4. drives `validation` episodes of every family (world seed 1500) with the learner alone,
   and keeps the networks and case files of the best iteration so far (success, then SPL)
   in OUT/best/.

OUT/learn.json has every iteration's figures (rows, environment steps, training errors,
validation success, SPL, collisions) and OUT/learning.png the learning curve.  `--resume`
goes on from OUT/latest after the last iteration done; Ctrl-C stops after saving what is
done, the best so far in OUT/best.  `--evolve G` / `--reinforce U` then improve the best
fusion network by CMA-ES / REINFORCE (OUT/evolved, OUT/reinforced); `--ship` copies the
last result to ann_core/networks/learned/ (the networks the `learned` controller loads).
The same seed gives the same networks.
"""
from __future__ import annotations

import argparse
import json
import re
import shutil
import sys
import time
from dataclasses import asdict, dataclass, fields, replace
from importlib import resources
from pathlib import Path

import numpy as np

from ann_core import serialize
from ann_core.case import Task, load_case
from ann_core.cli import main as ann_core_main
from ann_core.network import generate
from ann_core.script import parse_script
from ann_core.training import train_backprop
from epuck_control import learned
from epuck_eval.controllers import LearnedController
from epuck_eval.evaluate import family_names, spl
from epuck_eval.families import BASIC
from epuck_gym.dagger import Data, rollout
from epuck_gym.worlds import TRAINING_FAMILIES, TRAINING_SEED, world_set
from epuck_gym.worlds import check as worlds_problem
from safeio import atomic
from safeio.errors import InputError
from safeio.yamlfile import parse_yaml

VALIDATION_SEED = TRAINING_SEED + 500
NAMES = {"avoid": learned.AVOID_INPUTS, "seek": learned.SEEK_INPUTS, "fusion": learned.FUSION_INPUTS}


@dataclass(frozen=True)
class LearnConfig:
    iterations: int = 10
    episodes: int = 24            # training episodes an iteration
    validation: int = 36          # validation episodes an iteration (every family in turn)
    budget_s: float = 40.0        # s of sim time an episode
    epochs: int = 300             # backprop epochs a network an iteration (at most 10 M row steps)
    learning_rate: float = 0.01
    max_rows: int = 30_000
    hidden: int = 24              # hidden units of each network
    memory: str = "none"          # what the seek network remembers (learned.SEEK_MEMORIES: 8, 9 or 17 inputs)
    families: tuple[str, ...] = TRAINING_FAMILIES    # of the training worlds (world k: families[k mod F])
    seed: int = 0


# ---- the networks' files ---------------------------------------------------------------

def script_text(name: str, config: LearnConfig) -> str:
    """The topology of network `name`: inputs -> logistic hidden -> 2 linear outputs."""
    n, h = seek_width(config) if name == "seek" else learned.SIZES[name], config.hidden
    link = ("    connection_type: full\n    learning_rate: {lr}\n    weights: [-0.5, 0.5]\n")
    return (f"# the learned controller's {name} network (epuck_gym/learn.py)\n"
            f"layers:\n  input: {{size: {n}, activation_function: linear, bias_node: true}}\n"
            f"  hidden: {{size: {h}, activation_function: logistic, bias_node: true}}\n"
            f"  output: {{size: 2, activation_function: linear}}\n"
            "links:\n  input_hidden:\n    pre: input\n    post: hidden\n" + link.format(lr=config.learning_rate)
            + "  hidden_output:\n    pre: hidden\n    post: output\n" + link.format(lr=config.learning_rate)
            + "order: [input, hidden, output]\n")


def seek_width(config: LearnConfig) -> int:
    return learned.SEEK_MEMORIES[config.memory]


def case_text(name: str, inputs: np.ndarray, labels: np.ndarray, epochs: int) -> str:
    """An ann_core case file: one backpropagation task over the rows (inputs (n, k), labels (n, 2))."""
    rows_in = "\n".join(f"      - '{' '.join(f'{v:.4f}' for v in row)}'" for row in inputs)
    rows_out = "\n".join(f"      - '{row[0]:.4f} {row[1]:.4f}'" for row in labels)
    names = ", ".join(f"'{n}'" for n in NAMES[name][:inputs.shape[1]])
    return (f"# the learned {name} network's examples: the expert's wheels in the states the learner reached\n"
            f"class: webot\nscript: {name}-net\n"
            f"names: {{input: [{names}], output: ['left wheel', 'right wheel']}}\n"
            f"tasks:\n  - mode: training-backpropagation\n    epochs: {epochs}\n    error_threshold: 0.0\n"
            f"    input:\n{rows_in}\n    output:\n{rows_out}\n")


def epochs_for(config: LearnConfig, rows: int) -> int:
    return max(1, min(config.epochs, 10_000_000 // max(rows, 1)))


def write_scripts(folder: Path, config: LearnConfig) -> None:
    """The three networks' topologies (the case files name them)."""
    folder.mkdir(parents=True, exist_ok=True)
    for name in learned.SIZES:
        atomic.write_text(folder / f"{name}-net.yml", script_text(name, config))


def write_layer_cases(folder: Path, data: Data, config: LearnConfig) -> None:
    """The avoid and seek networks' case files of `data`."""
    epochs = epochs_for(config, len(data))
    atomic.write_text(folder / "avoid.yml", case_text("avoid", data.ir, data.label, epochs))
    atomic.write_text(folder / "seek.yml", case_text("seek", data.cam[:, :seek_width(config)], data.label, epochs))


def write_fusion_case(folder: Path, data: Data, nets: dict, config: LearnConfig) -> np.ndarray:
    """The fusion network's case file: its inputs (n, 4, returned) the trained `nets`'
    suggestions for `data`."""
    epochs = epochs_for(config, len(data))
    inputs = fusion_inputs(nets, data)
    atomic.write_text(folder / "fusion.yml", case_text("fusion", inputs, data.label, epochs))
    return inputs


def fusion_inputs(nets: dict, data: Data) -> np.ndarray:
    """(n, 4): the avoid and seek networks' suggestions for each row."""
    a = np.array([nets["avoid"].run(x) for x in data.ir]).reshape(-1, 2)
    width = nets["seek"].input.size
    s = np.array([nets["seek"].run(x[:width]) for x in data.cam]).reshape(-1, 2)
    return np.hstack([a, s])


def train(folder: Path, name: str, seed: int, progress=None, start=None, epochs: int | None = None,
          rows: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[object, float]:
    """Network `name` trained from its case file in `folder` (ann_core's loader and
    backprop), from fresh weights drawn from `seed` or on from the network `start`, for the
    case's epochs or `epochs`; saved there as NAME.net.yml.  The network and its last total
    error per row.  `rows`: the case file's (inputs, outputs) as read back (`as_written`),
    when they are in hand (teach mode has just written them): the file is not read again,
    and `start` and `epochs` are needed."""
    if rows is None:
        case = load_case(folder / f"{name}.yml")
        net = start if start is not None else generate(case.script, seed)
        task = case.tasks[0] if epochs is None else replace(case.tasks[0], epochs=epochs)
    else:
        if start is None or epochs is None:
            raise ValueError("training from rows in hand goes on from a network, for given epochs")
        net = start
        task = Task(0, "training-backpropagation", epochs, 0.0, rows[0], rows[1], ("",) * len(rows[0]))
    result = train_backprop(net, task, progress)
    serialize.save(net, folder / f"{name}.net.yml", {"case": f"{name}.yml", "script": f"{name}-net", "seed": seed,
                                                     "trained_epochs": result.epochs, "input_names": list(NAMES[name]),
                                                     "output_names": ["left wheel", "right wheel"]})
    return net, result.error / max(len(task.inputs), 1)


def read_data(folder: Path) -> Data:
    """The data set back from the case files in `folder` (resume)."""
    cases = {name: load_case(folder / f"{name}.yml").tasks[0] for name in learned.SIZES}
    cam = cases["seek"].inputs                 # the memory it does not read: its columns are not kept
    cam = np.hstack([cam, np.zeros((len(cam), learned.SIZES["seek"] - cam.shape[1]))])
    return Data(ir=cases["avoid"].inputs, cam=cam, label=cases["avoid"].outputs)


# ---- one iteration ---------------------------------------------------------------------

def gather(controller: LearnedController, config: LearnConfig, iteration: int, beta: float, bar=None) -> Data:
    """The rows of one iteration's training episodes (new worlds every iteration)."""
    worlds = world_set(config.families, TRAINING_SEED)
    rng = np.random.default_rng([config.seed, iteration])
    data = Data.empty()
    for e in range(config.episodes):
        k = iteration * config.episodes + e
        rows, _ = rollout(worlds.config(k), k, controller, config.budget_s, beta, rng)
        data = data + rows
        if bar is not None:
            bar.update()
    return data


def validate(controller: LearnedController, config: LearnConfig, bar=None) -> dict:
    """The learner alone on `validation` episodes of every family: success, SPL, collisions."""
    worlds = world_set(BASIC, VALIDATION_SEED)
    rng = np.random.default_rng(0)
    reached, spls, collisions, steps = [], [], 0, 0
    for k in range(config.validation):
        cfg = worlds.config(k)
        data, ep = rollout(cfg, k, controller, config.budget_s, 0.0, rng)
        L = worlds.distance(k)(*cfg.robots[0].pose[:2])
        reached.append(ep.reached)
        spls.append(spl(ep.reached, L, ep.path_m))
        collisions += ep.collisions
        steps += ep.steps
        if bar is not None:
            bar.update()
    n = max(config.validation, 1)
    return {"success": sum(reached) / n, "spl": float(np.mean(spls)) if spls else 0.0,
            "collisions_per_episode": collisions / n, "env_steps": steps}


def iterate(out: Path, data: Data, config: LearnConfig, iteration: int, controller: LearnedController, bar):
    """One DAgger iteration; the new data set and this iteration's figures."""
    beta = 0.5 ** iteration
    new = gather(controller, config, iteration, beta, bar)
    data = (data + new.rounded()).capped(config.max_rows, np.random.default_rng([config.seed, iteration, 1]))
    latest = out / "latest"
    write_scripts(latest, config)
    write_layer_cases(latest, data, config)
    seed = config.seed * 1000 + iteration
    nets, errors = {}, {}
    for name in ("avoid", "seek"):
        nets[name], errors[name] = train(latest, name, seed)
    write_fusion_case(latest, data, nets, config)
    nets["fusion"], errors["fusion"] = train(latest, "fusion", seed)
    learner = LearnedController(networks=nets)
    figures = validate(learner, config, bar)
    return data, learner, {"iteration": iteration, "beta": beta, "rows": len(data), "new_rows": len(new),
                           "train_error_per_row": errors, **{f"validation_{k}": v for k, v in figures.items()}}


# ---- the run ------------------------------------------------------------------------------

def untrained(config: LearnConfig, folder: Path) -> LearnedController:
    """A learner of freshly drawn networks (iteration 0 drives by the expert alone)."""
    nets = {name: generate(parse_script(parse_yaml(script_text(name, config), str(folder / f"{name}-net.yml"))),
                           config.seed) for name in learned.SIZES}
    return LearnedController(networks=nets)


def keep_best(out: Path, record: dict, best: dict | None) -> dict:
    """Copy OUT/latest to OUT/best when this iteration validated better (success, then SPL)."""
    key = (record["validation_success"], record["validation_spl"])
    if best is not None and key <= (best["validation_success"], best["validation_spl"]):
        return best
    target = out / "best"
    shutil.rmtree(target, ignore_errors=True)
    shutil.copytree(out / "latest", target)
    return record


def draw(records: list[dict], path: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    steps = np.cumsum([r["new_rows"] for r in records])
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=120)
    ax.plot(steps, [r["validation_success"] for r in records], "o-", label="validation success")
    ax.plot(steps, [r["validation_spl"] for r in records], "s-", label="validation SPL")
    ax.set_xlabel("training environment steps (frames labelled by the expert)")
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax2 = ax.twinx()
    ax2.plot(steps, [r["validation_collisions_per_episode"] for r in records], "^--", color="tab:red",
             label="collisions / episode")
    ax2.set_ylabel("collisions / episode", color="tab:red")
    ax.set_title("The learned controller, DAgger iterations")
    lines = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
    ax.legend(lines, [line.get_label() for line in lines], loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def ship(out: Path, folder: str = "best") -> Path:
    """OUT/<folder>'s networks, case files and scripts (and OUT/learn.json) into
    ann_core/networks/learned/; an improvement case's `networks` option (the folder it was
    run beside) is left out, so that it names the networks shipped beside it."""
    target = Path(str(resources.files("ann_core"))) / "networks" / "learned"
    target.mkdir(parents=True, exist_ok=True)
    for f in sorted((out / folder).glob("*.yml")):
        text = re.sub(r"networks: '[^']*', ", "", f.read_text())
        atomic.write_text(target / f.name, text)
    if (out / "learn.json").is_file():
        shutil.copyfile(out / "learn.json", target / "learn.json")
    return target


# ---- CMA-ES or REINFORCE from the imitation's result --------------------------------------

# the post-imitation step's ann_core mode and its task keys beyond the generations
METHODS = {"evolved": ("training-evolution", "population: 8\n    episodes: 12\n    validation: 18\n    sigma: 0.05"),
           "reinforced": ("training-reinforce", "population: 4\n    episodes: 12\n    validation: 18\n"
                                                "    sigma: 0.1\n    learning_rate: 0.03")}


def improvement_case(best: Path, method: str, generations: int, budget_s: float) -> str:
    """The case that improves the fusion network inside the learned controller by CMA-ES
    ("evolved") or REINFORCE ("reinforced"), fitness epuck-learned-fusion
    (epuck_gym/fitness.py), the avoid and seek networks of `best`."""
    mode, keys = METHODS[method]
    return (f"# {mode} on the learned fusion network, from the imitation's (epuck_gym/learn.py)\n"
            f"class: webot\nscript: fusion-net\n"
            f"names: {{input: [{', '.join(repr(n) for n in learned.FUSION_INPUTS)}], output: ['left wheel', "
            f"'right wheel']}}\n"
            f"tasks:\n  - mode: {mode}\n    fitness: epuck-learned-fusion\n"
            f"    options: {{networks: '{best.resolve()}', budget_s: {budget_s}}}\n"
            f"    generations: {generations}\n    {keys}\n    seed: 0\n")


def improve_fusion(out: Path, method: str, generations: int, config: LearnConfig, workers: int | None = None) -> Path:
    """OUT/<method>: the best iteration's avoid and seek networks and its fusion network
    improved by ann_core's training-evolution or training-reinforce (`python -m ann_core
    train`, printed first)."""
    folder = out / method
    folder.mkdir(parents=True, exist_ok=True)
    for f in (out / "best").glob("*.yml"):
        shutil.copyfile(f, folder / f.name)
    case = folder / f"{method}_fusion.yml"
    atomic.write_text(case, improvement_case(out / "best", method, generations, config.budget_s))
    argv = ["train", str(case), "--net", str(out / "best" / "fusion.net.yml"),
            "-o", str(folder / "fusion.net.yml"), "--plot", str(folder / f"{method}.png")]
    argv += ["--workers", str(workers)] if workers else []
    print("python -m ann_core " + " ".join(argv))
    code = ann_core_main(argv)
    if code != 0:
        raise RuntimeError(f"the {METHODS[method][0]} of the fusion network ended with exit code {code}")
    return folder


def build_parser() -> argparse.ArgumentParser:
    d = LearnConfig()
    p = argparse.ArgumentParser(prog="python -m epuck_gym.learn", description=__doc__.splitlines()[0])
    p.add_argument("out", nargs="?", default="out/learn", help="folder for the results (default out/learn)")
    for key in ("iterations", "episodes", "validation", "epochs", "max_rows", "hidden", "seed"):
        p.add_argument(f"--{key.replace('_', '-')}", type=int, default=getattr(d, key), metavar="N",
                       help=f"(default {getattr(d, key)})")
    p.add_argument("--budget", type=float, default=d.budget_s, metavar="S", help=f"s an episode ({d.budget_s:g})")
    p.add_argument("--learning-rate", type=float, default=d.learning_rate, metavar="R",
                   help=f"backprop's step per example ({d.learning_rate:g})")
    p.add_argument("--family", action="append", metavar="NAME",
                   help="a family of the training worlds (repeatable; 'hard': the harder ones; default: the "
                        f"training families, {', '.join(TRAINING_FAMILIES)})")
    p.add_argument("--memory", choices=tuple(learned.SEEK_MEMORIES), default=d.memory,
                   help="what the seek network remembers: none (8 inputs), lost (9: how long the target has "
                        f"been out of view), trace (17: that and what the camera saw lately) (default {d.memory})")
    p.add_argument("--resume", action="store_true", help="go on after the last iteration done in OUT")
    p.add_argument("--ship", action="store_true", help="copy the result into ann_core/networks/learned/ at the end "
                                                       "(OUT/best, or the last of --evolve and --reinforce run)")
    p.add_argument("--evolve", type=int, default=0, metavar="G",
                   help="then G generations of CMA-ES on the best fusion network, inside the learned controller "
                        "(OUT/evolved; 0: none, the default)")
    p.add_argument("--reinforce", type=int, default=0, metavar="U",
                   help="then U updates of REINFORCE on it, from the best again (OUT/reinforced; 0: none)")
    p.add_argument("--workers", type=int, metavar="N", help="the evolution's worker processes (default: the cores)")
    return p


def check(args) -> LearnConfig:
    for key in ("iterations", "episodes", "validation", "epochs", "max_rows", "hidden"):
        if getattr(args, key) < 1:
            raise InputError(f"must be at least 1, got {getattr(args, key)}", file=f"--{key.replace('_', '-')}")
    if not 0 < args.budget <= 600:
        raise InputError(f"must be in (0, 600] s, got {args.budget:g}", file="--budget")
    if args.workers is not None and args.workers < 1:
        raise InputError(f"must be at least 1, got {args.workers}", file="--workers")
    for key in ("evolve", "reinforce"):
        if not 0 <= getattr(args, key) <= 1000:
            raise InputError(f"must be in 0..1000, got {getattr(args, key)}", file=f"--{key}")
    if not 0 < args.learning_rate <= 1:
        raise InputError(f"must be in (0, 1], got {args.learning_rate:g}", file="--learning-rate")
    families = tuple(family_names(args.family)) if args.family else TRAINING_FAMILIES
    problem = worlds_problem(families, ())
    if problem:
        raise InputError(problem, file="--family")
    if args.resume and not (Path(args.out) / "learn.json").is_file():
        raise InputError("nothing to resume: no learn.json", file=args.out)
    if args.resume:                        # refused now, before any work, if it cannot go on
        resumed_config(Path(args.out) / "learn.json")
    return LearnConfig(iterations=args.iterations, episodes=args.episodes, validation=args.validation,
                       budget_s=args.budget, epochs=args.epochs, max_rows=args.max_rows, hidden=args.hidden,
                       learning_rate=args.learning_rate, memory=args.memory, families=families, seed=args.seed)


def resumed_config(file: Path) -> LearnConfig:
    """The configuration the learn.json `file` was written with; InputError for a file this
    version cannot go on from (not JSON, or written by another version)."""
    try:
        doc = json.loads(file.read_text())["config"]
        unknown = sorted(set(doc) - {f.name for f in fields(LearnConfig)})
    except (ValueError, KeyError, TypeError) as err:
        raise InputError(f"not a learn.json of make learn ({err})", file=str(file), path="config") from None
    if unknown:
        raise InputError(f"written by another version of make learn (it has {', '.join(unknown)}); "
                         "learn afresh in another folder", file=str(file), path="config")
    return LearnConfig(**{**doc, "families": tuple(doc["families"])})


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        config = check(args)
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    records, best, data = [], None, Data.empty()
    controller = untrained(config, out)
    if args.resume:
        doc = json.loads((out / "learn.json").read_text())
        config = replace(resumed_config(out / "learn.json"), iterations=config.iterations)
        records, data = doc["iterations"], read_data(out / "latest")
        best = max(records, key=lambda r: (r["validation_success"], r["validation_spl"]))
        controller = LearnedController(networks=str(out / "latest"))
        print(f"resuming after iteration {records[-1]['iteration']} ({len(data)} rows)")
    code = run(out, config, records, best, data, controller)
    last = "best"
    for method, count in (("evolved", args.evolve), ("reinforced", args.reinforce)):
        if code == 0 and count:
            print(f"{method}: {improve_fusion(out, method, count, config, args.workers)}")
            last = method
    if code == 0 and args.ship:
        print(f"shipped {out / last} to {ship(out, last)}")
    return code


def run(out: Path, config: LearnConfig, records: list, best, data: Data, controller) -> int:
    from tqdm import tqdm
    t0 = time.perf_counter()
    first = len(records)
    try:
        for iteration in range(first, config.iterations):
            with tqdm(total=config.episodes + config.validation, desc=f"iteration {iteration}", unit="episode",
                      file=sys.stderr, disable=None) as bar:
                data, controller, record = iterate(out, data, config, iteration, controller, bar)
            records.append(record)
            best = keep_best(out, record, best)
            save(out, config, records, best, time.perf_counter() - t0)
            print(f"iteration {iteration}: {record['rows']} rows, validation success "
                  f"{record['validation_success']:.0%}, SPL {record['validation_spl']:.3f}, collisions "
                  f"{record['validation_collisions_per_episode']:.2f}/episode (best: iteration {best['iteration']})")
    except KeyboardInterrupt:
        print(f"\ninterrupted: {len(records) - first} iteration(s) done this run; the best so far is in {out / 'best'}"
              + (f" (iteration {best['iteration']})" if best else ""), file=sys.stderr)
        return 130
    return 0


def save(out: Path, config: LearnConfig, records: list, best: dict, wall_s: float) -> None:
    doc = {"config": asdict(config), "iterations": records, "best_iteration": best["iteration"],
           "env_steps": int(sum(r["new_rows"] + r["validation_env_steps"] for r in records)),
           "training_env_steps": int(sum(r["new_rows"] for r in records)), "wall_s_this_run": round(wall_s, 1)}
    atomic.write_text(out / "learn.json", json.dumps(doc, indent=2) + "\n")
    draw(records, out / "learning.png")


if __name__ == "__main__":
    sys.exit(main())
