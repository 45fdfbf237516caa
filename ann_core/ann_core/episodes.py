"""What CMA-ES (evolution.py) and REINFORCE (policy_gradient.py) share: the genome of a
network's plastic weights, one episode of a fitness provider wherever it runs, the episodes
a generation is trained and validated on, scoring a genome on them, and a generation's
record."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ann_core.fitness import provider, score_and_steps
from ann_core.network import Ann

Tick = Callable[[], None]


def genome(net: Ann) -> np.ndarray:
    """(arcs,) the plastic weights as one vector."""
    parts = [link.W[link.arcs] for link in net.links.values() if link.spec.plastic]
    return np.concatenate(parts) if parts else np.zeros(0)


def set_genome(net: Ann, x: np.ndarray) -> None:
    """Write a vector of `genome`'s layout back into the plastic links."""
    i = 0
    for link in net.links.values():
        if link.spec.plastic:
            n = int(link.arcs.sum())
            link.W[link.arcs] = x[i:i + n]
            i += n
    if i != len(x):
        raise ValueError(f"a genome of {len(x)} weights for a network with {i} plastic arcs")


# ---- one episode, wherever it runs ---------------------------------------------------

VALIDATION = 1_000_000          # validation episode k is episode VALIDATION + k


def run_episode(job: tuple) -> tuple[float, int]:
    """(fitness name, options, script, genome, episode) -> (score, steps).  A plain
    function of plain data: it runs in a worker process or a Ray task as well as here."""
    name, options, spec, x, episode = job
    net = Ann(spec)
    set_genome(net, np.asarray(x, dtype=float))
    return score_and_steps(provider(name)(net, episode, options))


def training_episodes(evo, g: int) -> range:
    """The episodes generation g (0: the start) is trained on."""
    first = g * evo.episodes if evo.resample else 0
    return range(first, first + evo.episodes)


@dataclass
class Generation:
    index: int                  # 1-based
    best: float                 # this generation's best fitness
    mean: float
    best_so_far: float          # training fitness of the network kept
    env_steps: int              # in this generation
    validation: float | None = None        # this generation's best on the validation episodes
    validation_kept: float | None = None   # the network kept, on the validation episodes


def validation_episodes(evo) -> range:
    """The episodes every generation's best is validated on (the same for all of them)."""
    return range(VALIDATION, VALIDATION + evo.validation)


def score(evo, spec, backend, x, episodes: range, tick: Tick) -> tuple[float, int]:
    """The mean score of genome `x` (no noise) on `episodes`, and the steps it took."""
    results = backend.map(run_episode, [(evo.fitness, evo.options, spec, list(x), e) for e in episodes], tick)
    return float(np.mean([s for s, _ in results])), sum(n for _, n in results)
