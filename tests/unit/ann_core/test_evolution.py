"""ann_core's training-evolution mode: CMA-ES over the plastic weights, on every backend,
saved after every generation and resumable (no simulator: the `rows` fitness)."""
import os
import signal

import numpy as np
import pytest

from ann_core.backends import LocalBackend
from ann_core.case import load_case
from ann_core.episodes import genome, set_genome
from ann_core.evolution import evolve
from ann_core.network import generate

from helpers import evolve_case, script, xor_evolution_case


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


def test_a_few_generations_on_a_fixed_seed_improve_the_fitness(tmp_path):
    net, state = evolve_case(xor_evolution_case(tmp_path), LocalBackend(1))
    first, last = state.generations[0], state.generations[-1]
    assert len(state.generations) == 12 and state.env_steps == (12 * 8 + 1) * 4   # 4 rows per episode, the start
    assert last.best_so_far > first.best and last.mean > first.mean      # fitness is -error: up is better
    # the network kept is the best candidate: its error is minus the best fitness
    err = sum((t - net.run(x)[0]) ** 2 for x, t in [((0, 0), 0), ((0, 1), 1), ((1, 0), 1), ((1, 1), 0)])
    assert -err == pytest.approx(state.best, abs=1e-12)
    assert all(b.best_so_far >= a.best_so_far for a, b in zip(state.generations, state.generations[1:]))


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
