"""ann_core's training-evolution mode: CMA-ES over the plastic weights, on every backend,
saved after every generation and resumable (no simulator: the `rows` fitness)."""
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from ann_core import serialize
from ann_core.backends import LocalBackend, RayBackend
from ann_core.case import load_case
from ann_core.episodes import genome, set_genome
from ann_core.evolution import evolve
from ann_core.network import generate

from helpers import on_every_backend, script

ROWS = """
    input: ['0 0', '0 1', '1 0', '1 1']
    output: ['0', '1', '1', '0']
"""


def xor_case(folder: Path, generations: int = 12, population: int = 8, extra: str = "") -> Path:
    path = folder / f"xor_evolve_{generations}.yml"
    path.write_text(textwrap.dedent(f"""
        script: learn_xor
        tasks:
          - mode: training-evolution
            fitness: rows
            generations: {generations}
            population: {population}
            sigma: 1.0
            seed: 3
        """) + textwrap.indent(textwrap.dedent(ROWS), "    ") + extra)
    return path


def train(*args, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ann_core", "train", *map(str, args)], capture_output=True,
                          text=True, **kw)


def test_the_genome_is_every_plastic_arc_and_only_those():
    spec = script("""
        layers:
          a: {size: 3, bias_node: true}
          b: {size: 2}
          c: {size: 2}
        links:
          ab: {pre: a, post: b, connection_type: triangular, weights: 0.5}
          bc: {pre: b, post: c, weights: 0.25, plastic: false}
        order: [a, b, c]
    """)
    net = generate(spec)
    arcs = int(net.links["ab"].arcs.sum())
    x = genome(net)
    assert len(x) == arcs < net.links["ab"].W.size and np.all(x == 0.5)
    set_genome(net, np.arange(arcs, dtype=float))
    assert sorted(net.links["ab"].W[net.links["ab"].arcs]) == list(range(arcs))
    assert np.all(net.links["ab"].W[~net.links["ab"].arcs] == 0.0)       # no arc appears
    assert np.all(net.links["bc"].W == 0.25)                               # not plastic: untouched
    with pytest.raises(ValueError):
        set_genome(net, np.zeros(arcs + 1))


def run(case_path: Path, backend, generations=None):
    case = load_case(case_path)
    net = generate(case.script, seed=0)
    state = evolve(net, case.tasks[0], backend)
    return net, state


def test_a_few_generations_on_a_fixed_seed_improve_the_fitness(tmp_path):
    net, state = run(xor_case(tmp_path), LocalBackend(1))
    first, last = state.generations[0], state.generations[-1]
    assert len(state.generations) == 12 and state.env_steps == (12 * 8 + 1) * 4   # 4 rows per episode, the start
    assert last.best_so_far > first.best and last.mean > first.mean      # fitness is -error: up is better
    # the network kept is the best candidate: its error is minus the best fitness
    err = sum((t - net.run(x)[0]) ** 2 for x, t in [((0, 0), 0), ((0, 1), 1), ((1, 0), 1), ((1, 1), 0)])
    assert -err == pytest.approx(state.best, abs=1e-12)
    assert all(b.best_so_far >= a.best_so_far for a, b in zip(state.generations, state.generations[1:]))


def test_worker_processes_and_ray_give_the_networks_of_one_process(tmp_path):
    case = xor_case(tmp_path, generations=4)
    (one_net, one), *others = on_every_backend(lambda backend: run(case, backend))
    for other_net, other in others:
        assert other.fitness == one.fitness
        assert all(np.array_equal(other_net.links[k].W, one_net.links[k].W) for k in one_net.links)


def test_a_local_ray_listens_on_loopback_only():
    from netcheck import listening_addresses, pids_matching
    ray = RayBackend(workers=2)
    try:
        pids = pids_matching("raylet", "gcs_server", "/ray/", "ray::") | {os.getpid()}
        listening = listening_addresses(pids)
    finally:
        ray.close()
    assert len(listening) >= 3, f"found too few Ray listeners to check: {listening}"   # gcs, raylet, driver...
    assert set().union(*listening.values()) == {"127.0.0.1"}, listening


def test_the_command_line_saves_every_generation_and_a_resumed_run_is_the_uninterrupted_one(tmp_path):
    straight = tmp_path / "straight.net.yml"
    assert train(xor_case(tmp_path, generations=10), "-o", straight, "-q", "--workers", "1").returncode == 0
    resumed = tmp_path / "resumed.net.yml"
    first = train(xor_case(tmp_path, generations=4), "-o", resumed, "-q", "--workers", "1",
                  "--plot", tmp_path / "curve.png")
    assert first.returncode == 0, first.stderr
    assert serialize.load(resumed).meta["evolution"]["generations_done"] == 4
    assert (tmp_path / "curve.png").read_bytes()[:4] == b"\x89PNG"
    again = train(xor_case(tmp_path, generations=10), "-o", resumed, "--workers", "1", "--resume")
    assert again.returncode == 0, again.stderr
    assert "resuming from" in again.stdout and "4 generation(s) done" in again.stdout
    assert "generation 5/10" in again.stdout and "generation 4/10" not in again.stdout
    a, b = serialize.load(straight), serialize.load(resumed)
    assert a.meta["evolution"]["fitness"] == b.meta["evolution"]["fitness"]
    assert all(np.array_equal(a.links[k].W, b.links[k].W) for k in a.links)


def test_an_interrupted_run_keeps_its_best_network(tmp_path):
    out = tmp_path / "net.yml"
    p = subprocess.Popen([sys.executable, "-m", "ann_core", "train", str(xor_case(tmp_path, 100000, 40)),
                          "-o", str(out), "--workers", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    for line in p.stdout:
        if line.startswith("generation 3/"):
            break
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130
    assert f"the best network so far is in {out}" in err and "Traceback" not in err
    saved = serialize.load(out)
    assert saved.meta["evolution"]["generations_done"] >= 3


@pytest.mark.parametrize("body, field, words", [
    ("fitness: nosuch", "tasks.0.fitness", "no fitness provider 'nosuch'"),
    ("fitness: rows\n    population: 1", "tasks.0.population", "at least 2"),
    ("fitness: rows\n    epochs: 10", "tasks.0.epochs", "no 'epochs'"),
    ("fitness: rows\n    options: {speed: 3}", "tasks.0.options", "speed"),
    ("fitness: rows\n    generations: 100000\n    population: 10000", "tasks.0.generations", "episodes"),
    ("sigma: -1\n    fitness: rows", "tasks.0.sigma", "positive"),
    ("fitness: rows\n    resample: true", "tasks.0.resample", "needs validation episodes"),
    ("fitness: rows\n    validation: 2\n    resample: 1", "tasks.0.resample", "true or false"),
])
def test_bad_evolution_tasks_are_one_line_naming_the_field(tmp_path, body, field, words):
    case = tmp_path / "bad.yml"
    case.write_text(f"script: learn_xor\ntasks:\n  - mode: training-evolution\n    {body}\n"
                    + textwrap.indent(textwrap.dedent(ROWS), "    "))
    out = tmp_path / "never.net.yml"
    p = train(case, "-o", out)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert str(case) in p.stderr and field in p.stderr and words in p.stderr
    assert not out.exists()


def test_evolution_keys_belong_to_the_evolution_mode_only(tmp_path):
    case = tmp_path / "bad.yml"
    case.write_text("script: learn_xor\ntasks:\n  - mode: training-backpropagation\n    population: 4\n"
                    + textwrap.indent(textwrap.dedent(ROWS), "    "))
    p = train(case, "-o", tmp_path / "x.yml")
    assert p.returncode == 2 and "tasks.0.population" in p.stderr and "training-evolution and training-reinforce only" in p.stderr


def test_resume_refuses_a_file_of_another_run(tmp_path):
    out = tmp_path / "net.yml"
    assert train(xor_case(tmp_path, generations=2), "-o", out, "-q", "--workers", "1").returncode == 0
    other = xor_case(tmp_path, generations=3, population=6)
    p = train(other, "-o", out, "--resume", "--workers", "1")
    assert p.returncode == 2 and "meta.evolution" in p.stderr and "population" in p.stderr


def test_fitnesses_lists_the_registry():
    p = subprocess.run([sys.executable, "-m", "ann_core", "fitnesses"], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.startswith("epuck-avoid") or "rows:" in p.stdout
    assert "rows:" in p.stdout


class Toy:
    """Training episodes reward weights near 2, validation episodes weights near 1."""
    options: dict = {}

    def __call__(self, net, episode, options):
        from ann_core.episodes import VALIDATION
        aim = 1.0 if episode >= VALIDATION else 2.0
        return -float(np.sum((genome(net) - aim) ** 2)), 1


def test_with_validation_the_network_kept_is_the_best_on_the_validation_episodes(tmp_path, monkeypatch):
    import dataclasses

    from ann_core import fitness
    monkeypatch.setitem(fitness.BUILTIN, "toy", Toy())
    case = tmp_path / "toy.yml"
    case.write_text("script: learn_xor\ntasks:\n  - mode: training-evolution\n    fitness: toy\n"
                    "    generations: 15\n    population: 6\n    episodes: 2\n    validation: 3\n    sigma: 0.3\n"
                    "    input: ['0 0']\n")
    c = load_case(case)
    task = c.tasks[0]
    net = generate(c.script, seed=0)
    state = evolve(net, task, LocalBackend(1))
    assert len(state.validation) == 15
    assert state.best_validation == max([state.start_validation] + state.validation) > state.start_validation
    assert Toy()(net, 10**6, {})[0] == pytest.approx(state.best_validation)      # the kept one, validated
    assert max(max(f) for f in state.fitness) > state.best      # the training fitness would have kept another
    # stopped after 7 generations (what the file holds then) and resumed: the same run
    first7 = dataclasses.replace(task, evolution=dataclasses.replace(task.evolution, generations=7))
    net7 = generate(c.script, seed=0)
    state7 = evolve(net7, first7, LocalBackend(1))
    resumed = evolve(net7, task, LocalBackend(1), resume=state7)
    assert resumed.fitness == state.fitness and resumed.validation == state.validation
    assert np.array_equal(genome(net7), genome(net))


class Recorder:
    """Every episode index it is asked for, in order; the score as Toy's training one."""
    options: dict = {}

    def __init__(self) -> None:
        self.seen: list[int] = []

    def __call__(self, net, episode, options):
        self.seen.append(episode)
        return -float(np.sum((genome(net) - 2.0) ** 2)), 1


@pytest.mark.parametrize("resample", [False, True])
def test_resampled_generations_train_on_episodes_of_their_own(tmp_path, monkeypatch, resample):
    import dataclasses

    from ann_core import fitness
    from ann_core.episodes import VALIDATION
    from ann_core.evolution import EvolutionState
    recorder = Recorder()
    monkeypatch.setitem(fitness.BUILTIN, "recorder", recorder)
    fitness.provider.cache_clear()                  # looked up once per process: this test's recorder
    case = tmp_path / "toy.yml"
    case.write_text("script: learn_xor\ntasks:\n  - mode: training-evolution\n    fitness: recorder\n"
                    f"    generations: 3\n    population: 4\n    episodes: 2\n    validation: 2\n"
                    f"    resample: {'true' if resample else 'false'}\n    sigma: 0.3\n    input: ['0 0']\n")
    c = load_case(case)
    task = c.tasks[0]
    assert task.evolution.resample is resample
    state = evolve(generate(c.script, seed=0), task, LocalBackend(1))
    training = [e for e in recorder.seen if e < VALIDATION]
    # generation 0 (the start) once, then every candidate of generations 1-3 on the same two
    if resample:
        assert training == [0, 1] + [2, 3] * 4 + [4, 5] * 4 + [6, 7] * 4
    else:
        assert training == [0, 1] * 13
    # validation: the same two episodes for the start and each generation's best
    assert [e - VALIDATION for e in recorder.seen if e >= VALIDATION] == [0, 1] * 4
    # the saved state says so, and a run of the other kind does not resume from it
    meta = state.to_meta(task)
    assert meta["resample"] is resample
    other = dataclasses.replace(task, evolution=dataclasses.replace(task.evolution, resample=not resample))
    with pytest.raises(ValueError, match="resample"):
        EvolutionState.from_meta(meta, other)


def test_a_ctrl_c_dropped_where_it_came_stops_the_evolution_at_the_next_episode():
    """Python drops a KeyboardInterrupt raised inside a finalizer; the run must stop anyway."""
    import time

    from ann_core.cli import Interrupt
    before = signal.getsignal(signal.SIGINT)
    with Interrupt().installed() as interrupt:
        interrupt.check()                                  # nothing asked yet
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1.0)
        except KeyboardInterrupt:
            pass                                           # dropped, as in a __del__
        with pytest.raises(KeyboardInterrupt):
            interrupt.check()
    assert signal.getsignal(signal.SIGINT) is before


def test_a_generation_mean_far_below_the_rest_is_drawn_as_an_arrow_at_the_axis_edge():
    """One generation of mostly failed candidates (mean -3) must not squash the curves of
    the others (means about 1.5, best values about 1.8) into a band."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ann_core.draw import clip_outlying_means
    means = [1.4, 1.6, 1.5, -3.0, 1.55, 1.45]
    others = [1.8, 1.82, 1.79, 1.81, 1.83, 1.8, 1.67]
    fig, ax = plt.subplots()
    ax.plot(range(1, 7), means)
    clip_outlying_means(ax, range(1, 7), means, others)
    low, high = ax.get_ylim()
    assert 1.3 < low < 1.4 and high > 1.83                  # every other value still on the axis
    [arrow] = [t for t in ax.texts if t.get_text().startswith("mean")]
    assert arrow.get_text() == "mean -3" and arrow.xy == (4, low)
    # nothing outlying: the axis is left as matplotlib chose it
    fig2, ax2 = plt.subplots()
    ax2.plot(range(1, 6), [1.4, 1.6, 1.5, 1.3, 1.55])
    before = ax2.get_ylim()
    clip_outlying_means(ax2, range(1, 6), [1.4, 1.6, 1.5, 1.3, 1.55], others)
    assert ax2.get_ylim() == before and not ax2.texts
    plt.close(fig)
    plt.close(fig2)
