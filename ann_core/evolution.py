"""Learning from reward: CMA-ES over a network's plastic weights (the `cma` package).

The genome is every arc of every plastic link, link by link in the script's order, row by
row ((sum of arcs,) floats); non-plastic links and missing arcs are left as they are.
A generation: CMA-ES proposes `population` genomes around its mean; each is scored by the
task's fitness provider (ann_core/fitness.py) on `episodes` episodes, the same episodes
for every candidate, and its fitness is their mean; CMA-ES then moves its mean and
covariance toward the better ones.  The network kept is the best candidate seen so far.

Resuming without pickles: CMA-ES is deterministic for its seed and the fitnesses it is told,
so the saved network's meta keeps the starting genome and every generation's fitnesses, and
a resumed run replays them (ask, tell) to the state it stopped in, without one episode.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .case import Task
from .fitness import resolve, score_and_steps
from .network import Ann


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

_PROVIDERS: dict[str, object] = {}


def run_episode(job: tuple) -> tuple[float, int]:
    """(fitness name, options, script, genome, episode) -> (score, steps).  A plain
    function of plain data: it runs in a worker process or a Ray task as well as here."""
    name, options, spec, x, episode = job
    provider = _PROVIDERS.get(name)
    if provider is None:
        provider = _PROVIDERS[name] = resolve(name)
    net = Ann(spec)
    set_genome(net, np.asarray(x, dtype=float))
    return score_and_steps(provider(net, episode, options))


# ---- the search ----------------------------------------------------------------------

@dataclass
class Generation:
    index: int                  # 1-based
    best: float                 # this generation's best fitness
    mean: float
    best_so_far: float
    env_steps: int              # in this generation


@dataclass
class EvolutionState:
    """What a run has done: enough to save it, draw it and resume it."""
    x0: list[float]
    start: float | None = None          # the starting network's fitness (generation 0)
    fitness: list[list[float]] = field(default_factory=list)    # per generation, per candidate
    generations: list[Generation] = field(default_factory=list)
    best: float = -math.inf
    env_steps: int = 0

    def to_meta(self, task: Task) -> dict:
        evo = task.evolution
        return {"task": task.index + 1, "fitness_provider": evo.fitness, "seed": evo.seed,
                "population": evo.population, "episodes": evo.episodes, "sigma": evo.sigma,
                "generations_done": len(self.fitness), "generations": evo.generations,
                "best_fitness": self.best, "env_steps": self.env_steps, "x0": list(self.x0),
                "start_fitness": self.start,
                "fitness": self.fitness,
                "curve": [[g.index, g.best, g.mean, g.best_so_far, g.env_steps] for g in self.generations]}

    @classmethod
    def from_meta(cls, meta: dict, task: Task) -> "EvolutionState":
        """The state saved by to_meta, checked to be this task's run (ValueError otherwise)."""
        evo = task.evolution
        for key, want in (("fitness_provider", evo.fitness), ("seed", evo.seed), ("population", evo.population),
                          ("episodes", evo.episodes), ("sigma", evo.sigma)):
            if meta.get(key) != want:
                raise ValueError(f"it was made with {key} {meta.get(key)!r}, the case says {want!r}")
        fitness = meta.get("fitness") or []
        if any(len(f) != evo.population for f in fitness):
            raise ValueError("its fitness log does not have one value per candidate")
        start = meta.get("start_fitness")
        state = cls(x0=[float(v) for v in meta["x0"]], fitness=[[float(v) for v in f] for f in fitness],
                    start=None if start is None else float(start),
                    best=float(meta.get("best_fitness", -math.inf)), env_steps=int(meta.get("env_steps", 0)))
        state.generations = [Generation(int(c[0]), c[1], c[2], c[3], int(c[4])) for c in meta.get("curve", [])]
        return state


Tick = Callable[[], None]


def evolve(net: Ann, task: Task, backend, resume: EvolutionState | None = None,
           on_generation: Callable[[Ann, EvolutionState], None] = lambda net, state: None,
           start_generation: Callable[[int], Tick] = lambda g: (lambda: None)) -> EvolutionState:
    """Run the task's CMA-ES on `net` (changed in place to the best candidate), on
    `backend` (ann_core.backends).  After each generation `on_generation(net, state)` (save
    it, draw it); `start_generation(g)` returns a callback ticked per episode done."""
    import cma
    evo = task.evolution
    state = resume or EvolutionState(x0=genome(net).tolist())
    if state.start is None:
        # Generation 0: the starting network on the same episodes, so that the network kept
        # is never worse than the one the run started from (CMA-ES samples around it only)
        jobs = [(evo.fitness, evo.options, net.spec, list(state.x0), e) for e in range(evo.episodes)]
        results = backend.map(run_episode, jobs, start_generation(0))
        state.start = state.best = float(np.mean([s for s, _ in results]))
        state.env_steps += sum(n for _, n in results)
    # cma draws from numpy's global generator, seeded here: seed 0 would mean "random"
    es = cma.CMAEvolutionStrategy(np.array(state.x0), evo.sigma,
                                  {"seed": evo.seed + 1, "popsize": evo.population, "verbose": -9})
    best_x, best_seen = None, state.start
    for fitness in state.fitness:                 # a resumed run: replay what was done
        X = es.ask()
        es.tell(X, [-f for f in fitness])
        k = int(np.argmax(fitness))
        if fitness[k] > best_seen:
            best_x, best_seen = X[k], fitness[k]
    if best_x is not None:
        if not np.allclose(genome(net), best_x, rtol=0, atol=1e-9):
            raise ValueError("replaying its fitness log does not lead to its weights")
        set_genome(net, best_x)
    for g in range(len(state.fitness) + 1, evo.generations + 1):
        X = es.ask()
        jobs = [(evo.fitness, evo.options, net.spec, x.tolist(), e) for x in X for e in range(evo.episodes)]
        results = backend.map(run_episode, jobs, start_generation(g))
        scores = np.array([s for s, _ in results]).reshape(evo.population, evo.episodes)
        fitness = scores.mean(axis=1).tolist()
        steps = sum(n for _, n in results)
        es.tell(X, [-f for f in fitness])
        k = int(np.argmax(fitness))
        if fitness[k] > state.best:
            state.best = fitness[k]
            set_genome(net, X[k])
        state.fitness.append(fitness)
        state.env_steps += steps
        state.generations.append(Generation(g, fitness[k], float(np.mean(fitness)), state.best, steps))
        on_generation(net, state)
    return state
