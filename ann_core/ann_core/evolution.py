"""Learning from reward: CMA-ES over a network's plastic weights (the `cma` package), or
REINFORCE on them (training-reinforce: policy_gradient.py, which shares generation 0,
validation, the record and its saving with this module).

The genome is every arc of every plastic link, link by link in the script's order, row by
row ((sum of arcs,) floats); non-plastic links and missing arcs are left as they are.
A generation: CMA-ES proposes `population` genomes around its mean; each is scored by the
task's fitness provider (ann_core/fitness.py) on `episodes` episodes, the same episodes
for every candidate, and its fitness is their mean; CMA-ES then moves its mean and
covariance toward the better ones.  The network kept is the best candidate seen so far.

With `validation: V`, the network kept is chosen on other episodes than those it is trained
on: each generation's best candidate is also scored on V validation episodes (numbered
from VALIDATION, so a provider can draw them from elsewhere), and it replaces the kept one
only when it scores better there; the starting network is scored there too.  That is
early stopping against overfitting the training episodes.

With `resample: true` every generation is trained on episodes of its own (generation g on
episodes gE .. gE + E - 1, E = `episodes`; the start, generation 0, on 0 .. E - 1), so a
provider that draws a new world for each episode index shows the search E new worlds a
generation instead of the same E again: the search then follows the mean over the worlds'
distribution instead of fitting E of them, and the rare world that goes wrong turns up now
and then.  Fitnesses of different generations are then on different episodes, so only the
validation episodes (the same for every generation) choose the network kept.

Resuming without pickles: CMA-ES is deterministic for its seed and the fitnesses it is told,
so the saved network's meta keeps the starting genome and every generation's fitnesses, and
a resumed run replays them (ask, tell) to the state it stopped in, without one episode.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ann_core.case import Task
from ann_core.episodes import (
    Generation,
    Tick,
    genome,
    run_episode,
    score,
    set_genome,
    training_episodes,
    validation_episodes,
)
from ann_core.network import Ann
from ann_core.policy_gradient import reinforce


@dataclass
class EvolutionState:
    """What a run has done: enough to save it, draw it and resume it."""
    x0: list[float]
    start: float | None = None          # the starting network's fitness (generation 0)
    start_validation: float | None = None
    fitness: list[list[float]] = field(default_factory=list)    # per generation, per candidate
    validation: list[float] = field(default_factory=list)       # per generation: its best, validated
    generations: list[Generation] = field(default_factory=list)
    best: float = -math.inf
    best_validation: float | None = None
    env_steps: int = 0
    theta: list[float] | None = None    # reinforce: the weights the next update starts from

    def to_meta(self, task: Task) -> dict:
        evo = task.evolution
        reinforce = ({"theta": self.theta, "learning_rate": evo.learning_rate, "noise": evo.noise}
                     if evo.method == "reinforce" else {})
        return {"task": task.index + 1, "method": evo.method, **reinforce, "fitness_provider": evo.fitness, "seed": evo.seed,
                "population": evo.population, "episodes": evo.episodes, "resample": evo.resample, "sigma": evo.sigma,
                "generations_done": len(self.fitness), "generations": evo.generations,
                "best_fitness": self.best, "env_steps": self.env_steps, "x0": list(self.x0),
                "start_fitness": self.start, "validation_episodes": evo.validation,
                "start_validation": self.start_validation, "best_validation": self.best_validation,
                "fitness": self.fitness, "validation": self.validation,
                "curve": [[g.index, g.best, g.mean, g.best_so_far, g.env_steps, g.validation, g.validation_kept]
                          for g in self.generations]}

    @classmethod
    def from_meta(cls, meta: dict, task: Task) -> "EvolutionState":
        """The state saved by to_meta, checked to be this task's run (ValueError otherwise)."""
        evo = task.evolution
        checked = [("method", evo.method), ("fitness_provider", evo.fitness), ("seed", evo.seed),
                   ("population", evo.population), ("episodes", evo.episodes), ("sigma", evo.sigma),
                   ("validation_episodes", evo.validation), ("resample", evo.resample)]
        if evo.method == "reinforce":
            checked += [("learning_rate", evo.learning_rate), ("noise", evo.noise)]
        for key, want in checked:
            if meta.get(key, {"method": "cma-es", "resample": False}.get(key)) != want:
                raise ValueError(f"it was made with {key} {meta.get(key)!r}, the case says {want!r}")
        fitness = meta.get("fitness") or []
        if any(len(f) != evo.population for f in fitness):
            raise ValueError("its fitness log does not have one value per candidate")
        validation = meta.get("validation") or []
        if evo.validation and len(validation) != len(fitness):
            raise ValueError("its validation log does not have one value per generation")
        opt = lambda v: None if v is None else float(v)                          # noqa: E731
        state = cls(x0=[float(v) for v in meta["x0"]], fitness=[[float(v) for v in f] for f in fitness],
                    start=opt(meta.get("start_fitness")), start_validation=opt(meta.get("start_validation")),
                    validation=[float(v) for v in validation], best=float(meta.get("best_fitness", -math.inf)),
                    best_validation=opt(meta.get("best_validation")), env_steps=int(meta.get("env_steps", 0)))
        if evo.method == "reinforce" and fitness:
            state.theta = [float(v) for v in meta["theta"]]
            if len(state.theta) != len(state.x0):
                raise ValueError("its theta does not have one weight per plastic arc")
        state.generations = [Generation(int(c[0]), c[1], c[2], c[3], int(c[4]), *(list(c[5:7]) + [None, None])[:2])
                             for c in meta.get("curve", [])]
        return state


def evolve(net: Ann, task: Task, backend, resume: EvolutionState | None = None,
           on_generation: Callable[[Ann, EvolutionState], None] = lambda net, state: None,
           start_generation: Callable[[int], Tick] = lambda g: (lambda: None)) -> EvolutionState:
    """Run the task's CMA-ES (or REINFORCE) on `net` (changed in place to the best
    candidate), on `backend` (ann_core.backends).  After each generation
    `on_generation(net, state)` (save it, draw it); `start_generation(g)` returns a
    callback ticked per episode done."""
    state = resume or EvolutionState(x0=genome(net).tolist())
    if state.start is None:
        score_start(net, task.evolution, backend, state, start_generation(0))
    if task.evolution.method == "reinforce":
        return reinforce(net, task, backend, state, on_generation, start_generation)
    return cma_es(net, task, backend, state, on_generation, start_generation)


def score_start(net: Ann, evo, backend, state: EvolutionState, tick: Tick) -> None:
    """Generation 0: the starting network on the same episodes, so that the network kept
    is never worse than the one the run started from (CMA-ES samples around it only)."""
    state.start, steps = score(evo, net.spec, backend, state.x0, training_episodes(evo, 0), tick)
    state.best = state.start
    state.env_steps += steps
    if evo.validation > 0:
        state.start_validation, steps = score(evo, net.spec, backend, state.x0, validation_episodes(evo), tick)
        state.best_validation = state.start_validation
        state.env_steps += steps


def better(evo, fitness_k: float, validation_k: float | None, best: float, best_validation: float | None) -> bool:
    """Does a generation's best (fitness_k, validated validation_k) replace the network kept
    (fitness `best`, validated `best_validation`)?  With validation, only that decides."""
    return validation_k > best_validation if evo.validation > 0 else fitness_k > best


def cma_es(net: Ann, task: Task, backend, state: EvolutionState, on_generation, start_generation) -> EvolutionState:
    """The generations of a training-evolution task after generation 0 (a resumed run's
    replayed first), on `state` in place."""
    import cma                      # heavy: only runs that evolve need it
    evo = task.evolution
    # cma draws from numpy's global generator, seeded here: seed 0 would mean "random"
    es = cma.CMAEvolutionStrategy(np.array(state.x0), evo.sigma,
                                  {"seed": evo.seed + 1, "popsize": evo.population, "verbose": -9})
    replay(es, net, evo, state)
    for g in range(len(state.fitness) + 1, evo.generations + 1):
        generation(es, net, evo, backend, state, g, start_generation(g))
        on_generation(net, state)
    return state


def replay(es, net: Ann, evo, state: EvolutionState) -> None:
    """A resumed run: ask and tell CMA-ES what was done, which leads it to the state it
    stopped in (checked against the network saved)."""
    best_x, best, best_validation = None, state.start, state.start_validation
    for g, fitness in enumerate(state.fitness):
        X = es.ask()
        es.tell(X, [-f for f in fitness])
        k = int(np.argmax(fitness))
        v = state.validation[g] if evo.validation > 0 else None
        if better(evo, fitness[k], v, best, best_validation):
            best_x, best, best_validation = X[k], fitness[k], v
    if best_x is not None:
        if not np.allclose(genome(net), best_x, rtol=0, atol=1e-9):
            raise ValueError("replaying its fitness log does not lead to its weights")
        set_genome(net, best_x)


def generation(es, net: Ann, evo, backend, state: EvolutionState, g: int, tick: Tick) -> None:
    """Generation g: every candidate on the generation's episodes, CMA-ES told their
    fitnesses (population,), the best validated and kept if it is better."""
    X = es.ask()
    jobs = [(evo.fitness, evo.options, net.spec, x.tolist(), e) for x in X for e in training_episodes(evo, g)]
    results = backend.map(run_episode, jobs, tick)
    fitness = np.array([s for s, _ in results]).reshape(evo.population, evo.episodes).mean(axis=1).tolist()
    steps = sum(n for _, n in results)
    es.tell(X, [-f for f in fitness])
    k = int(np.argmax(fitness))
    v = None
    if evo.validation > 0:
        v, n = score(evo, net.spec, backend, X[k].tolist(), validation_episodes(evo), tick)
        steps += n
        state.validation.append(v)
    if better(evo, fitness[k], v, state.best, state.best_validation):
        state.best, state.best_validation = fitness[k], v if evo.validation > 0 else None
        set_genome(net, X[k])
    state.fitness.append(fitness)
    state.env_steps += steps
    state.generations.append(Generation(g, fitness[k], float(np.mean(fitness)), state.best, steps,
                                        v, state.best_validation))
