"""Case files: which script to use and the tasks to run on it (the report's appendix A).

    class: text | webot | ...     free label, kept as metadata
    script: learn_xor             resolved as described in `resolve_script`
    tasks:
      - mode: training-backpropagation | training-hebbian | testing
        epochs: 3000              training only
        error_threshold: 0.01     a testing task without one uses the last training task's
        input:  ['0 0', '0 1']    rows of numbers as strings, '#' starts a comment
        output: ['0', '1']        needed for backpropagation and testing
      - mode: training-evolution  learning from reward (ann_core/evolution.py)
        fitness: rows             a fitness provider's name (ann_core/fitness.py)
        options: {...}            the provider's options
        generations: 20
        population: 10
        episodes: 1               per candidate
        validation: 0             episodes that choose the network kept (0: the training fitness does)
        resample: false           true: each generation's episodes are new ones (needs validation)
        sigma: 0.3
        seed: 0
      - mode: training-reinforce  the same from the policy gradient (ann_core/policy_gradient.py)
        fitness, options, generations, episodes, validation, resample, seed: as above
        population: 4             rollouts of each episode per update (their mean: the baseline)
        sigma: 0.05               the policy's noise on each output
        learning_rate: 0.02       how far each update moves the weights
        noise: always             or nonzero-input: no noise on steps whose input is all zero

The error of a task (printed, and compared with its threshold) is the *total squared
error* over the task's rows: E = sum_rows sum_outputs (target - actual)^2.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ann_core import fitness as registry
from ann_core.defaults import defaults
from ann_core.script import ScriptSpec, parse_script, run_cost, with_input_size
from safeio import fields as F
from safeio.errors import InputError
from safeio.yamlfile import Source, read_yaml

MODES = ("training-backpropagation", "training-hebbian", "training-evolution", "training-reinforce", "testing")
# the modes that learn from a fitness provider's reward, and their keys
FROM_REWARD = {"training-evolution": "cma-es", "training-reinforce": "reinforce"}
EVOLUTION_KEYS = ("fitness", "options", "generations", "population", "episodes", "validation", "resample", "sigma",
                  "seed")
REINFORCE_KEYS = ("learning_rate", "noise")
NOISE = ("always", "nonzero-input")     # training-reinforce: on which steps the policy explores
# Bounds of one evolution task: candidates' episodes in all, and each count
MAX_EPISODES = 10_000_000
MAX_GENERATIONS, MAX_POPULATION, MAX_EPISODES_PER_CANDIDATE = 100_000, 10_000, 10_000


@dataclass(frozen=True)
class Evolution:
    """A task that learns from reward: CMA-ES over the plastic weights (training-evolution,
    ann_core/evolution.py) or REINFORCE on them (training-reinforce, policy_gradient.py)."""
    fitness: str                        # the provider's name
    options: dict                       # its options, defaults filled in
    generations: int                    # CMA-ES generations, or policy-gradient updates
    population: int                     # candidates per generation, or rollouts of each episode per update
    episodes: int                       # per candidate, or per update
    sigma: float                        # CMA-ES's initial step, or the policy's output noise
    seed: int
    validation: int = 0                 # episodes each generation's best is validated on (0: none)
    resample: bool = False              # each generation trains on new episodes (episodes.training_episodes)
    method: str = "cma-es"              # "cma-es" or "reinforce"
    learning_rate: float = 0.0          # reinforce: the length of each update, in weight units
    noise: str = "always"               # reinforce: explore on every step, or only where the input is not all zero


@dataclass(frozen=True)
class Task:
    index: int
    mode: str
    epochs: int
    error_threshold: float
    inputs: np.ndarray                 # (rows, input width)
    outputs: np.ndarray | None         # (rows, output width) or None
    labels: tuple[str, ...]            # each row's '#' comment, '' if none
    evolution: Evolution | None = None # training-evolution only

    @property
    def training(self) -> bool:
        return self.mode.startswith("training")


@dataclass(frozen=True)
class Case:
    file: str
    cls: str
    script_name: str
    script: ScriptSpec
    tasks: tuple[Task, ...]
    names: dict[str, tuple[str, ...]] = field(default_factory=dict)   # "input"/"output" -> node names

    @property
    def name(self) -> str:
        return Path(self.file).name.split(".")[0]


# Bounds: one task's training may not run past epochs x rows; inputs and targets are kept
# within a range the networks can represent.
MAX_EPOCH_ROWS = 10_000_000
MAX_TRAINING_COST = 20_000_000_000     # multiply-adds of one task: epochs x rows x the run's cost
MAX_ROWS = 100_000
MAX_VALUE = 1e6
# A script reference is a file name, never a path (it resolves only to the documented places).
SCRIPT_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")


def parse_row(src: Source, path: str, raw: Any) -> tuple[np.ndarray, str]:
    """'1 -.3  # comment' (or a bare number, or a list) -> (array([1., -0.3]), 'comment')."""
    label = ""
    if isinstance(raw, str):
        body, _, label = raw.partition("#")
        tokens = body.replace(",", " ").split()
        if not tokens:
            raise src.error(path, f"empty row '{raw}'")
        values = []
        for tok in tokens:
            try:
                v = float(tok)
            except ValueError:
                raise src.error(path, f"'{tok}' is not a number (row '{raw.strip()}')") from None
            if not math.isfinite(v) or abs(v) > MAX_VALUE:
                raise src.error(path, f"'{tok}' is not a finite number within +-{MAX_VALUE:g} "
                                      f"(row '{raw.strip()}')")
            values.append(v)
    elif isinstance(raw, list):
        if not raw:
            raise src.error(path, "empty row")
        values = [F.number(src, f"{path}.{i}", v, MAX_VALUE) for i, v in enumerate(raw)]
    else:
        values = [F.number(src, path, raw, MAX_VALUE)]
    return np.array(values), label.strip()


def _rows(src: Source, path: str, raw: Any, width: int | None, what: str) -> tuple[np.ndarray, tuple[str, ...]]:
    if not isinstance(raw, list) or not raw:
        raise src.error(path, f"expected a non-empty list of {what} rows")
    if len(raw) > MAX_ROWS:
        raise src.error(path, f"at most {MAX_ROWS:,} rows, got {len(raw):,}")
    rows, labels = [], []
    for i, item in enumerate(raw):
        row, label = parse_row(src, f"{path}.{i}", item)
        if width is not None and len(row) != width:
            raise src.error(f"{path}.{i}", f"row has {len(row)} values, expected {width} ({what})")
        width = len(row)
        rows.append(row)
        labels.append(label)
    return np.vstack(rows), tuple(labels)


def resolve_script(name: str, case_file: str) -> Path | None:
    """Find script `name`: next to the case file, then in a `scripts/` folder beside the
    case's folder, then among the scripts packaged with ann_core."""
    case_path = Path(case_file).resolve()
    case_dir = case_path.parent
    candidates = [name, f"{name}.yml", f"{name}.yaml"]
    for folder in (case_dir, case_dir.parent / "scripts"):
        for c in candidates:
            p = folder / c
            # A case and its script often share a name (cases/seek.yml, scripts/seek.yml).
            if p.is_file() and p.resolve() != case_path:
                return p
    packaged = resources.files("ann_core").joinpath("scripts")
    for c in candidates:
        p = packaged.joinpath(c)
        if p.is_file():
            return Path(str(p))
    return None


def load_case(path: str | Path, script: ScriptSpec | None = None, options: dict | None = None) -> Case:
    """Read and validate a case file and its script.

    `script` replaces the case's own script (used when the network comes from a saved file);
    the case's rows are then checked against it.  `options` override the fitness options
    of its training-evolution tasks (train's --option KEY=VALUE).
    """
    return parse_case(read_yaml(path), script, options)


# Long on purpose: the case format's top-level fields checked one after another, in the order
# docs/ann_core.md gives them; each check is a line or two and reads best where it is used.
def parse_case(src: Source, script: ScriptSpec | None = None, options: dict | None = None) -> Case:
    if src.data is None:
        raise src.error("", "the file is empty")
    top = F.mapping(src, "", src.data)
    F.check_keys(src, "", top, ["class", "script", "tasks", "names"])
    cls = str(top.get("class", "text"))
    if "script" not in top:
        raise src.error("script", "missing 'script' (the name of the script file to use)")
    script_name = F.text(src, "script", top["script"])
    if not SCRIPT_NAME.fullmatch(script_name):
        raise src.error("script", f"'{script_name}' is not a script name: give the name of a script "
                                  f"next to the case, in ../scripts or among the packaged ones, not a path")
    if script is None:
        found = resolve_script(script_name, src.file)
        if found is None:
            raise src.error("script", f"script '{script_name}' not found next to the case, in "
                                      f"../scripts, or among the packaged scripts")
        script = parse_script(read_yaml(found))

    if "tasks" not in top:
        raise src.error("tasks", "missing 'tasks'")
    raw_tasks = top["tasks"]
    if not isinstance(raw_tasks, list) or not raw_tasks:
        raise src.error("tasks", "the task list is empty")
    d = defaults()["task"]
    out_width = script.layers[script.output_layer].size
    tasks = []
    last_threshold = None
    for i, raw in enumerate(raw_tasks):
        path = f"tasks.{i}"
        body = F.mapping(src, path, raw)
        F.check_keys(src, path, body, d)
        if "mode" not in body:
            raise src.error(f"{path}.mode", f"missing 'mode' (one of {', '.join(MODES)})")
        mode = F.choice(src, f"{path}.mode", body["mode"], MODES, "mode")
        if mode not in FROM_REWARD:
            for key in EVOLUTION_KEYS + REINFORCE_KEYS:
                if key in body:
                    raise src.error(f"{path}.{key}", f"'{key}' belongs to modes {' and '.join(FROM_REWARD)} only")
        else:
            for key in REINFORCE_KEYS:
                if mode != "training-reinforce" and key in body:
                    raise src.error(f"{path}.{key}", f"'{key}' belongs to mode training-reinforce only "
                                                     "(CMA-ES's step is sigma)")
            task, script = _evolution_task(src, path, body, i, script, d, options or {}, mode)
            tasks.append(task)
            continue
        epochs = F.positive_int(src, f"{path}.epochs", body.get("epochs", d["epochs"]))
        if "error_threshold" in body:
            threshold = F.number(src, f"{path}.error_threshold", body["error_threshold"])
        elif mode == "testing" and last_threshold is not None:
            threshold = last_threshold
        else:
            threshold = float(d["error_threshold"])
        if threshold < 0:
            raise src.error(f"{path}.error_threshold", "must not be negative")
        if mode != "testing":
            last_threshold = threshold
        if "input" not in body:
            raise src.error(f"{path}.input", "missing 'input' rows")
        inputs, labels = _rows(src, f"{path}.input", body["input"], None, "input")
        if mode != "testing" and epochs * len(inputs) > MAX_EPOCH_ROWS:
            raise src.error(f"{path}.epochs", f"{epochs:,} epochs x {len(inputs)} rows is more than "
                                              f"{MAX_EPOCH_ROWS:,} training steps")
        cost = (epochs if mode != "testing" else 1) * len(inputs) * (run_cost(script) or 0)
        if cost > MAX_TRAINING_COST:
            raise src.error(f"{path}.epochs", f"the task would take {cost:,} multiply-adds "
                                              f"(epochs x rows x the network's cost), more than {MAX_TRAINING_COST:,}")
        script = with_input_size(script, src, inputs.shape[1], f"{path}.input.0")
        outputs = None
        if body.get("output") is not None:
            outputs, _ = _rows(src, f"{path}.output", body["output"], out_width, "output")
            if len(outputs) != len(inputs):
                raise src.error(f"{path}.output", f"{len(outputs)} output rows for "
                                                  f"{len(inputs)} input rows")
        elif mode != "training-hebbian":
            raise src.error(f"{path}.output", f"mode {mode} needs 'output' rows")
        tasks.append(Task(index=i, mode=mode, epochs=epochs, error_threshold=threshold,
                          inputs=inputs, outputs=outputs, labels=labels))
    return Case(file=src.file, cls=cls, script_name=script_name, script=script,
                tasks=tuple(tasks), names=_names(src, top.get("names"), script))


# Long on purpose: every key of an evolution task checked in turn (the list a reader looks
# for when a case is refused); split, the keys' order and their shared defaults would scatter.
def _evolution_task(src: Source, path: str, body: Any, index: int, script: ScriptSpec,
                    d: dict, overrides: dict, mode: str = "training-evolution") -> tuple[Task, ScriptSpec]:
    for key in ("epochs", "error_threshold"):
        if key in body:
            raise src.error(f"{path}.{key}", f"mode {mode} has no '{key}' (generations, "
                                             f"population and episodes say how long it runs)")
    if body.get("fitness") is None:
        raise src.error(f"{path}.fitness", f"missing 'fitness' (one of {', '.join(registry.names())})")
    name = F.text(src, f"{path}.fitness", body["fitness"])
    try:
        provider = registry.resolve(name)
    except KeyError:
        raise src.error(f"{path}.fitness", f"no fitness provider '{name}' (registered: "
                                           f"{', '.join(registry.names())})") from None
    counts = {}
    for key, top in (("generations", MAX_GENERATIONS), ("population", MAX_POPULATION),
                     ("episodes", MAX_EPISODES_PER_CANDIDATE)):
        counts[key] = F.positive_int(src, f"{path}.{key}", body.get(key, d[key]), maximum=top)
    if counts["population"] < 2:
        raise src.error(f"{path}.population", "CMA-ES needs at least 2 candidates per generation"
                        if mode == "training-evolution" else
                        "REINFORCE's baseline needs at least 2 rollouts of each episode per update")
    total = counts["generations"] * counts["population"] * counts["episodes"]
    if total > MAX_EPISODES:
        raise src.error(f"{path}.generations", f"generations x population x episodes is {total:,} episodes, "
                                               f"more than {MAX_EPISODES:,}")
    validation = F.positive_int(src, f"{path}.validation", body.get("validation", d["validation"]), minimum=0,
                                maximum=MAX_EPISODES_PER_CANDIDATE)
    resample = F.boolean(src, f"{path}.resample", body.get("resample", d["resample"]))
    if resample and not validation:
        raise src.error(f"{path}.resample", "needs validation episodes: with new training episodes in every "
                                            "generation, the generations' fitnesses cannot choose the network kept")
    sigma = F.number(src, f"{path}.sigma", body.get("sigma", d["sigma"]), 1e3)
    if sigma <= 0:
        raise src.error(f"{path}.sigma", "must be positive")
    learning_rate, noise = 0.0, "always"
    if mode == "training-reinforce":
        noise = F.choice(src, f"{path}.noise", body.get("noise", d["noise"]), NOISE, "noise")
        learning_rate = F.number(src, f"{path}.learning_rate", body.get("learning_rate", d["learning_rate"]), 1e3)
        if learning_rate <= 0:
            raise src.error(f"{path}.learning_rate", "must be positive")
    seed = F.positive_int(src, f"{path}.seed", body.get("seed", d["seed"]), minimum=0, maximum=2**31 - 1)
    for key in overrides:
        if key not in provider.options:
            raise InputError(f"fitness '{name}' has no option '{key}' (it has {', '.join(provider.options)})",
                             file="command line", path=f"--option {key}")
    given = body.get("options")
    if overrides:
        given = {**(F.mapping(src, f"{path}.options", given) if given is not None else {}), **overrides}
    options = _provider_options(src, f"{path}.options", given, provider)
    width = script.layers[script.input_layer].size
    inputs = np.zeros((0, width or 0))
    outputs = None
    if "input" in body:
        inputs, _ = _rows(src, f"{path}.input", body["input"], None, "input")
        script = with_input_size(script, src, inputs.shape[1], f"{path}.input.0")
    if body.get("output") is not None:
        outputs, _ = _rows(src, f"{path}.output", body["output"], script.layers[script.output_layer].size, "output")
        if len(outputs) != len(inputs):
            raise src.error(f"{path}.output", f"{len(outputs)} output rows for {len(inputs)} input rows")
    if name == "rows":
        if outputs is None:
            raise src.error(f"{path}.output", "fitness 'rows' scores the task's input and output rows: give both")
        options = {"input": inputs.tolist(), "output": outputs.tolist()}
    evo = Evolution(fitness=name, options=options, sigma=sigma, seed=seed, validation=validation, resample=resample,
                    method=FROM_REWARD[mode], learning_rate=learning_rate, noise=noise, **counts)
    return Task(index=index, mode=mode, epochs=counts["generations"], error_threshold=0.0,
                inputs=inputs, outputs=outputs, labels=("",) * len(inputs), evolution=evo), script


def _provider_options(src: Source, path: str, raw: Any, provider) -> dict:
    """The case's options for a provider, checked against the provider's defaults: the
    same keys, and values of the default's kind (a number, a text, a flag, a list of texts)."""
    defaults = provider.options
    given = {} if raw is None else F.mapping(src, path, raw)
    F.check_keys(src, path, given, defaults)
    out = dict(defaults)
    for key, value in given.items():
        default, where = defaults[key], f"{path}.{key}"
        if isinstance(default, bool):
            out[key] = F.boolean(src, where, value)
        elif isinstance(default, int) and not isinstance(default, bool):
            out[key] = F.positive_int(src, where, value, minimum=0, maximum=10**9)
        elif isinstance(default, float):
            out[key] = F.number(src, where, value, 1e9)
        elif isinstance(default, str):
            out[key] = F.text(src, where, value)
        elif isinstance(default, (list, tuple)):
            if isinstance(value, str):
                value = [value]
            if not isinstance(value, list) or not value or len(value) > 1000:
                raise src.error(where, "expected a non-empty list of names (at most 1000)")
            out[key] = [F.text(src, f"{where}.{j}", v) for j, v in enumerate(value)]
        else:
            out[key] = value
    problem = getattr(provider, "check", lambda options: None)(out)
    if problem:
        key, _, text = problem.partition(": ")
        raise src.error(f"{path}.{key}", text)
    return out


def _names(src: Source, raw: Any, script: ScriptSpec) -> dict[str, tuple[str, ...]]:
    """`names: {input: [ps5, ...], output: [left wheel, right wheel]}`: what the input and
    output nodes stand for (used in pictures and printouts), one name per node."""
    if raw is None:
        return {}
    body = F.mapping(src, "names", raw)
    F.check_keys(src, "names", body, ["input", "output"])
    out = {}
    for end, layer in (("input", script.input_layer), ("output", script.output_layer)):
        if end in body:
            names = body[end]
            size = script.layers[layer].size
            if not isinstance(names, list) or len(names) != size:
                raise src.error(f"names.{end}", f"expected a list of {size} names, one per '{layer}' node")
            out[end] = tuple(F.text(src, f"names.{end}.{i}", str(n) if isinstance(n, (int, float)) else n)
                             for i, n in enumerate(names))
    return out


__all__ = ["Case", "Task", "MODES", "load_case", "parse_case",
           "resolve_script", "InputError"]
