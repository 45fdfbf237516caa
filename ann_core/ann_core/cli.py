"""`python -m ann_core {train,test,check,show}`: the framework's command line.

Exit codes: 0 success, 1 a testing task failed, 2 bad input (one line on stderr).
"""
from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import threading
from pathlib import Path
from typing import Sequence

import numpy as np
import yaml

from ann_core import backends, fitness, serialize
from ann_core.case import Case, load_case, parse_row
from ann_core.evolution import EvolutionState, evolve
from ann_core.network import Ann, generate
from ann_core.report import activations_text, testing_table, training_line, weights_text
from ann_core.script import parse_script
from ann_core.training import TaskResult, run_case
from safeio import atomic
from safeio.errors import InputError, check_each
from safeio.yamlfile import Source, read_yaml

DEFAULT_RESTARTS = 5


def _progress_bar():
    from tqdm import tqdm
    bars: dict[int, tqdm] = {}

    def progress(task, epoch: int, error: float) -> None:
        bar = bars.get(task.index)
        if bar is None:
            bar = bars[task.index] = tqdm(total=task.epochs, desc=f"task {task.index + 1} {task.mode}",
                                          unit="epoch", leave=False, file=sys.stderr,
                                          mininterval=0.2)
        bar.update(epoch - bar.n)
        if error == error:  # not NaN
            bar.set_postfix_str(f"error {error:.5g}", refresh=False)

    def close() -> None:
        for bar in bars.values():
            bar.close()
    return progress, close


def _report(results: list[TaskResult]) -> int:
    ok = True
    for r in results:
        if r.task.mode == "testing":
            print(testing_table(r))
            ok &= r.passed
        else:
            print(training_line(r))
    return 0 if ok else 1


def _run(net: Ann, case: Case, testing_only: bool, quiet: bool, evolution=None) -> list[TaskResult]:
    if quiet:
        return run_case(net, case, None, testing_only, evolution)
    progress, close = _progress_bar()
    try:
        return run_case(net, case, progress, testing_only, evolution)
    finally:
        close()


class Interrupt:
    """Ctrl-C during an evolution, made sure to stop it.  Python raises KeyboardInterrupt
    wherever the main thread is when the signal comes, and one raised inside a finalizer
    (a progress bar's or a pool's `__del__`) is printed and dropped: the run went on past
    the signal.  So the signal is also remembered, and `check()`, called after every
    episode and generation, raises it again until it is handled.  Inside `deferred()` (a
    progress bar being built or closed: one interrupted half-way prints a traceback from its
    finalizer) the signal is only remembered, and raised on the way out."""

    def __init__(self) -> None:
        self.requested = False
        self._deferring = 0

    def check(self) -> None:
        if self.requested:
            raise KeyboardInterrupt

    @contextlib.contextmanager
    def deferred(self):
        self._deferring += 1
        try:
            yield
        finally:
            self._deferring -= 1
        self.check()

    @contextlib.contextmanager
    def installed(self):
        if threading.current_thread() is not threading.main_thread():
            yield self                              # only the main thread may set handlers
            return

        def on_sigint(signum, frame):
            self.requested = True
            if not self._deferring:
                raise KeyboardInterrupt
        before = signal.signal(signal.SIGINT, on_sigint)
        try:
            yield self
        finally:
            signal.signal(signal.SIGINT, before)


class EvolutionRun:
    """How `train` runs a case's training-evolution/-reinforce tasks: on the chosen backend, with a
    progress bar per generation, the best network saved (and the curve drawn) after every
    generation, and the run resumable from what was saved."""

    def __init__(self, args: argparse.Namespace, case: Case, out: Path, meta: dict,
                 resume=None) -> None:
        self.args, self.case, self.out, self.meta, self.resume = args, case, out, meta, resume
        self.backend = None

    def __call__(self, net: Ann, task) -> TaskResult:
        from ann_core.draw import fitness_curve    # heavy: loads matplotlib
        evo = task.evolution
        if self.backend is None:
            try:
                self.backend = backends.make(self.args.backend, self.args.workers, self.args.address)
            except ValueError as err:
                raise InputError(str(err), file="command line", path="--address") from None
            if not self.args.quiet:
                print(f"{'learning' if evo.method == 'reinforce' else 'evolving'} on {self.backend.describe()}")
        step = "update" if evo.method == "reinforce" else "generation"
        bar = None

        interrupt = Interrupt()

        def start(g: int):
            nonlocal bar
            if self.args.quiet:
                return interrupt.check
            from tqdm import tqdm
            # reinforce: the rollouts, then the new weights without noise on the training episodes
            extra = evo.episodes if g and evo.method == "reinforce" else 0
            with interrupt.deferred():
                bar = tqdm(total=(evo.population if g else 1) * evo.episodes + extra + evo.validation,
                           desc=f"{step} {g}/{evo.generations}" if g else "the starting network",
                           unit="episode", leave=False, file=sys.stderr, mininterval=0.2)

            def tick() -> None:
                interrupt.check()
                bar.update(1)
            return tick

        def saved(net: Ann, state) -> None:
            nonlocal bar
            with interrupt.deferred():       # the generation saved whole, then a Ctrl-C raised
                if bar is not None:
                    bar.close()
                    bar = None
                serialize.save(net, self.out, meta={**self.meta, "evolution": state.to_meta(task)})
                if self.args.plot:
                    fitness_curve(state, task, self.case, self.args.plot)
                if not self.args.quiet:
                    report_generation(state.generations[-1], step, evo)

        resume, self.resume = self.resume, None
        try:
            with interrupt.installed():
                state = evolve(net, task, self.backend, resume=resume, on_generation=saved, start_generation=start)
        finally:
            if bar is not None:
                bar.close()
        return TaskResult(task=task, error=float("nan"), epochs=len(state.fitness), passed=True, evolution=state)

    def close(self) -> None:
        if self.backend is not None:
            self.backend.close()


def report_generation(g, step: str, evo) -> None:
    validated = (f"  validated {g.validation:.4f} (kept: {g.validation_kept:.4f})"
                 if g.validation is not None else "")
    best = "fitness" if evo.method == "reinforce" else "best"    # reinforce: the new weights, no noise
    print(f"{step} {g.index}/{evo.generations}: {best} {g.best:.4f}  mean {g.mean:.4f}  "
          f"best so far {g.best_so_far:.4f}{validated}", flush=True)


def _resume_state(case: Case, out: Path):
    """The saved network and evolution state to go on from (--resume)."""
    training = [t for t in case.tasks if t.training]
    if len(training) != 1 or training[0].evolution is None:
        raise InputError("--resume continues an evolution: the case must have one training task, of mode "
                         "training-evolution or training-reinforce", file=case.file, path="tasks")
    if not out.is_file():
        return None, None
    net = serialize.load(out)
    saved = net.meta.get("evolution")
    if not isinstance(saved, dict):
        raise InputError("not the output of an evolution run (no evolution record)", file=str(out),
                         path="meta.evolution")
    try:
        state = EvolutionState.from_meta(saved, training[0])
    except (ValueError, KeyError, TypeError, IndexError) as err:
        raise InputError(f"cannot resume from it: {err}", file=str(out), path="meta.evolution") from None
    return net, state


def _train_with_restarts(case: Case, seed: int, restarts: int, quiet: bool,
                         evolution=None) -> tuple[Ann, list[TaskResult]]:
    """Train a fresh network from `seed`; while a training task ends above its threshold
    (backprop's local minima: XOR has them), start again from the next seed, at most
    `restarts` times, and say so."""
    for attempt in range(restarts + 1):
        net = generate(case.script, seed=seed + attempt)
        results = _run(net, case, testing_only=False, quiet=quiet, evolution=evolution)
        stuck = [r for r in results if r.task.training and not r.passed]
        if not stuck or attempt == restarts:
            return net, results
        print(f"seed {seed + attempt}: task {stuck[0].task.index + 1} ended above its threshold "
              f"(total error {stuck[0].error:.4g}); restarting from seed {seed + attempt + 1} "
              f"({restarts - attempt} restart{'s' if restarts - attempt != 1 else ''} left)")
    raise AssertionError("unreachable")


def _check_count(value: int, option: str) -> None:
    if value < 0:
        raise InputError(f"must be 0 or more, got {value}", file="command line", path=option)


def portable(path: str | Path) -> str:
    """A file's name for a network's meta: a file of this package as `ann_core/...` (the
    same on every machine it is installed on), any other as it was given."""
    package = Path(__file__).resolve().parent
    try:
        return str(Path("ann_core") / Path(path).resolve().relative_to(package))
    except ValueError:
        return str(path)


def _options(pairs: list[str] | None) -> dict:
    """--option KEY=VALUE ..., each VALUE read as YAML (a number, a text, a list)."""
    out = {}
    for pair in pairs or []:
        key, eq, value = pair.partition("=")
        if not eq or not key.strip():
            raise InputError(f"expected KEY=VALUE, got '{pair}'", file="command line", path="--option")
        try:
            out[key.strip()] = yaml.safe_load(value) if value.strip() else ""
        except yaml.YAMLError:
            raise InputError(f"'{value}' is not a value", file="command line", path=f"--option {key}") from None
    return out


def cmd_train(args: argparse.Namespace) -> int:
    from ann_core.draw import error_curve, fitness_curve    # heavy: loads matplotlib
    _check_count(args.seed, "--seed")
    _check_count(args.restarts, "--restarts")
    if args.output is not None:
        atomic.check_target(args.output, "-o")
    if args.plot is not None:
        atomic.check_target(args.plot, "--plot", suffix=".png")
    if args.workers is not None and args.workers < 1:
        raise InputError(f"must be 1 or more, got {args.workers}", file="command line", path="--workers")
    start = serialize.load(args.net) if args.net else None
    case = load_case(args.case, script=start.spec if start else None, options=_options(args.option))
    out = Path(args.output) if args.output else Path("networks") / f"{case.name}.net.yml"
    atomic.check_target(out, "-o")
    resumed, state = _resume_state(case, out) if args.resume else (None, None)
    if resumed is not None:
        start = resumed
        print(f"resuming from {out}: {len(state.fitness)} generation(s) done, best fitness {state.best:.6g}")
    meta = {"case": portable(args.case), "script": case.script_name,
            "seed": start.meta.get("seed", 0) if start else args.seed}
    if start is not None and resumed is None:
        meta["started_from"] = portable(args.net)
    elif resumed is not None and "started_from" in resumed.meta:
        meta["started_from"] = resumed.meta["started_from"]
    meta.update({f"{end}_names": list(names) for end, names in case.names.items()})
    evolution = EvolutionRun(args, case, out, meta, state)
    try:
        if start is not None:
            net = start
            results = _run(net, case, testing_only=False, quiet=args.quiet, evolution=evolution)
        else:
            net, results = _train_with_restarts(case, args.seed, args.restarts, args.quiet, evolution)
    except KeyboardInterrupt:
        if out.is_file() and any(t.evolution is not None for t in case.tasks):
            print(f"interrupted; the best network so far is in {out} (go on with --resume)", file=sys.stderr)
            return 130
        raise
    finally:
        evolution.close()
    epochs = sum(r.epochs for r in results if r.evolution is None) + int(net.meta.get("trained_epochs", 0))
    meta["trained_epochs"] = epochs
    for r in results:
        if r.evolution is not None:
            meta["evolution"] = r.evolution.to_meta(r.task)
    curves = {f"task {r.task.index + 1}": [[e, float(f"{err:.6g}")] for e, err in r.history]
              for r in results if r.history}
    if curves:
        meta["error_history"] = curves             # [epoch, total squared error] per training task
    serialize.save(net, out, meta=meta)
    code = _report(results)
    print(f"saved {out}")
    if args.plot:
        evolved = [r for r in results if r.evolution is not None]
        if evolved:
            print(f"learning curve: {fitness_curve(evolved[-1].evolution, evolved[-1].task, case, args.plot)}")
        else:
            print(f"error curve: {error_curve(results, case, args.plot)}")
    return code


def cmd_test(args: argparse.Namespace) -> int:
    net = serialize.load(args.net)
    case = load_case(args.case, script=net.spec)
    if not any(t.mode == "testing" for t in case.tasks):
        raise InputError("the case has no testing task", file=str(args.case), path="tasks")
    return _report(_run(net, case, testing_only=True, quiet=True))


def describe(path: str) -> str:
    """Validate one script, case or network file; a line saying what it holds."""
    src = read_yaml(path)
    data = src.data
    if isinstance(data, dict) and data.get("format") == serialize.FORMAT:
        net = serialize.load(path)
        return f"network: {_shape(net)}"
    if isinstance(data, dict) and ("tasks" in data or "script" in data):
        case = load_case(path)
        modes = ", ".join(t.mode for t in case.tasks)
        return f"case: script {case.script_name}, {len(case.tasks)} tasks ({modes})"
    if isinstance(data, dict) and not ({"layers", "links", "order"} & set(data)):
        found = ", ".join(map(str, list(data)[:6])) or "nothing"
        world = " (it looks like a world file: check it with `python -m epuck_sim_node.check FILE`)" \
            if {"arena", "blocks", "robot"} & set(data) else ""
        raise src.error("", f"not a script, case or network file: a script has layers, links and order, "
                            f"a case script and tasks, a network format: {serialize.FORMAT}; found {found}{world}")
    spec = parse_script(src)
    sizes = "-".join(str(spec.layers[n].size or "?") for n in spec.order)
    return f"script: {sizes} ({len(spec.links)} links)"


def _shape(net: Ann) -> str:
    return "-".join(str(net.layers[n].size) for n in net.spec.order) + f" ({len(net.links)} links)"


def cmd_check(args: argparse.Namespace) -> int:
    return check_each(args.files, describe)


def cmd_show(args: argparse.Namespace) -> int:
    from ann_core.draw import draw    # heavy: loads matplotlib
    if args.png is not None:
        atomic.check_target(args.png, "--png", suffix=".png")
    net = serialize.load(args.net)
    x = None
    if args.input is not None:
        x, _ = parse_row(Source(file="--input", data=None), "", args.input)
        if len(x) != net.input.size:
            raise InputError(f"input has {len(x)} values, the network takes {net.input.size}",
                             file="--input")
    print(f"{args.net}: {_shape(net)}")
    print(weights_text(net))
    if x is not None:
        net.run(x)
    print(f"\nactivations{' for input ' + args.input if args.input else ' (all zero input)'}:")
    if args.input is None:
        net.run(np.zeros(net.input.size))
    print(activations_text(net))
    if args.png:
        print(f"picture: {draw(net, args.png, title=Path(args.net).name, activations=args.input is not None)}")
    return 0


def cmd_fitnesses(args: argparse.Namespace) -> int:
    for name in fitness.names():
        provider = fitness.resolve(name)
        summary = getattr(provider, "summary", None) or (type(provider).__doc__ or "").strip().split("\n\n")[0]
        print(f"{name}: {' '.join(summary.split())}")
        for key, value in provider.options.items():
            print(f"    {key}: {value!r}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m ann_core",
                                description="Generic ANN framework: networks from script files, "
                                            "training and testing from case files.")
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("train", help="generate a network from CASE's script, run every task, save it")
    t.add_argument("case")
    t.add_argument("-o", "--output", help="network file to write (default networks/<case>.net.yml)")
    t.add_argument("--seed", type=int, default=0, help="seed for the initial weights (default 0)")
    t.add_argument("--restarts", type=int, default=DEFAULT_RESTARTS,
                   help="when a training task ends above its threshold, start again from the next "
                        f"seed, at most this many times (default {DEFAULT_RESTARTS}; 0: never)")
    t.add_argument("--net", help="start from this saved network instead of a fresh one")
    t.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    t.add_argument("--plot", help="draw the training error curve (learning from reward: its learning curve, "
                                  "after every generation or update) to this PNG file")
    e = t.add_argument_group("training-evolution and training-reinforce tasks")
    e.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="where the episodes run: local worker processes (default) or Ray")
    e.add_argument("--workers", type=int, help="local worker processes, or a local Ray's CPUs "
                                               "(default: the cores; 1: in this process)")
    e.add_argument("--address", help="a running Ray cluster (host:port) instead of a local Ray on 127.0.0.1")
    e.add_argument("--option", action="append", metavar="KEY=VALUE",
                   help="set one of the fitness provider's options (repeatable; `fitnesses` lists them)")
    e.add_argument("--resume", action="store_true", help="go on from the network file -o names, "
                                                          "where an interrupted run left it")
    t.set_defaults(func=cmd_train)
    f = sub.add_parser("fitnesses", help="list the registered fitness providers and their options")
    f.set_defaults(func=cmd_fitnesses)
    s = sub.add_parser("test", help="run CASE's testing tasks on a saved network")
    s.add_argument("case")
    s.add_argument("--net", required=True)
    s.set_defaults(func=cmd_test)
    c = sub.add_parser("check", help="validate script, case and network files")
    c.add_argument("files", nargs="+")
    c.set_defaults(func=cmd_check)
    w = sub.add_parser("show", help="print a saved network's weights and activations, draw it")
    w.add_argument("net")
    w.add_argument("--input", help="a row of inputs, e.g. '1 0 0 0 0 0', to show activations for")
    w.add_argument("--png", help="draw the network to this PNG file")
    w.set_defaults(func=cmd_show)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except InputError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:         # output piped into `head` and the like
        return 1
    except OSError as err:
        where = f"{err.filename}: " if err.filename else ""
        print(f"error: {where}{err.strerror or err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted; nothing saved", file=sys.stderr)
        return 130
