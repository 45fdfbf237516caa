"""Learning from reward by the policy gradient: REINFORCE with a baseline (Williams 1992)
on the same network, its plastic weights theta (the genome of ann_core/evolution.py).

The policy is the network with Gaussian noise on its outputs, drawn anew at every step
(every call of `run`):

    a = y + sigma * eps,   y = f(x; theta),   eps ~ N(0, I)

so that its score function is what backpropagation already computes: with the target a,
E = 1/2 |a - y|^2 has dE/dtheta = -(a - y) dy/dtheta, hence

    grad_theta log pi(a | x) = (a - y) / sigma^2 * dy/dtheta = -dE/dtheta / sigma^2

(`Ann.gradients`, feed-forward links; recurrent links count as inputs).  With
`noise: nonzero-input` a step whose input is all zero gets no noise (and adds nothing to
G): for networks whose inputs say what is sensed, such as the robot's thresholded sensors,
most steps sense nothing, and their noise only hides which of the other steps decided the
score (on the avoidance task two estimates from independent noise agree with a cosine
of 0.91 instead of 0.69, 96 rollouts each).  An episode's
score-function sum G = sum over its steps is returned with its score R by the worker that
ran it, wherever that is (backends.py).

An update: each of `episodes` episodes is run `population` times, each rollout with its own
noise; the baseline of an episode is the mean score of its rollouts (episodes differ far
more from one another than rollouts of one episode do), and

    g = 1 / (episodes * population) * sum_e sum_r (R_er - b_e) G_er
    theta <- theta + learning_rate * g / |g|

a step of fixed length along the estimated gradient (the scores' scale and the episodes'
length then do not change the step).  After each update the new weights are scored without
noise on the training episodes (the generation's "best") and, with `validation`, on the
validation episodes; the network kept is the best so far by those, never worse than the
start (generation 0 scores it on the same episodes), as for CMA-ES.

Resuming: the noise of rollout r of episode e in update g comes from the seed
(seed, g, r, e), so an update is a plain function of the weights it starts from; the saved
meta keeps those weights (`theta`) and the record, and a resumed run goes on from them.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from ann_core.case import Task
from ann_core.episodes import Generation, score, set_genome, training_episodes, validation_episodes
from ann_core.fitness import provider, score_and_steps
from ann_core.network import Ann


def plastic_gradient(net: Ann, grads: dict[str, np.ndarray]) -> np.ndarray:
    """`Ann.gradients`' per-link arrays in the genome's layout (plastic arcs, link by link,
    row by row); zero for a plastic link backpropagation does not reach (recurrent)."""
    parts = []
    for name, link in net.links.items():
        if link.spec.plastic:
            g = grads.get(name)
            parts.append(g[link.arcs] if g is not None else np.zeros(int(link.arcs.sum())))
    return np.concatenate(parts) if parts else np.zeros(0)


class GaussianPolicy(Ann):
    """The network with noise on its outputs: what a provider sees as the candidate (it is
    an Ann: the layers take it as they take any network), summing the score function of
    every action it returns into `score_gradient`, (genome size,)."""

    def __init__(self, spec, theta: np.ndarray, sigma: float, rng: np.random.Generator,
                 only_nonzero_input: bool = False) -> None:
        super().__init__(spec)
        set_genome(self, theta)
        self.sigma, self.rng, self.only_nonzero_input = sigma, rng, only_nonzero_input
        self.score_gradient = np.zeros(len(theta))

    def run(self, x: np.ndarray, training: bool = False) -> np.ndarray:
        if training:                      # backpropagation's own forward pass (in gradients)
            return super().run(x, training=True)
        y = super().run(x)
        if self.only_nonzero_input and not np.any(x):
            return y
        a = y + self.sigma * self.rng.standard_normal(y.shape)
        self.score_gradient -= plastic_gradient(self, self.gradients(x, a)) / self.sigma ** 2
        return a


def run_rollout(job: tuple) -> tuple[float, int, list[float]]:
    """(fitness name, options, script, theta, episode, sigma, noise seed, noise mode) ->
    (score, steps, score-function sum G): one noisy episode, a plain function of plain data
    (a worker process or a Ray task runs it as well as this one)."""
    name, options, spec, theta, episode, sigma, noise_seed, noise = job
    policy = GaussianPolicy(spec, np.asarray(theta, dtype=float), sigma, np.random.default_rng(noise_seed),
                            only_nonzero_input=noise == "nonzero-input")
    score, steps = score_and_steps(provider(name)(policy, episode, options))
    return score, steps, policy.score_gradient.tolist()


def policy_gradient(results: list[tuple[float, int, list[float]]], episodes: int, population: int) -> np.ndarray:
    """The REINFORCE estimate from rollouts ordered episode by episode (`population` of
    each): sum (R - b_e) G / (episodes * population), b_e the mean score of episode e."""
    R = np.array([r[0] for r in results]).reshape(episodes, population)
    G = np.array([r[2] for r in results]).reshape(episodes, population, -1)
    advantage = R - R.mean(axis=1, keepdims=True)                    # (episodes, population)
    return np.einsum("ep,epk->k", advantage, G) / (episodes * population)


def reinforce(net: Ann, task: Task, backend, state, on_generation: Callable, start_generation: Callable):
    """The updates of a training-reinforce task, after generation 0 (evolution.evolve runs
    that and calls this): `net` is left as the network kept, `state` (EvolutionState) is
    extended in place; the weights are scored without noise after each update."""
    evo = task.evolution
    validate = evo.validation > 0
    theta = np.asarray(state.theta if state.theta is not None else state.x0, dtype=float)
    for g in range(len(state.fitness) + 1, evo.generations + 1):
        tick = start_generation(g)
        jobs = [(evo.fitness, evo.options, net.spec, theta.tolist(), e, evo.sigma, (evo.seed, g, r, e), evo.noise)
                for e in training_episodes(evo, g) for r in range(evo.population)]
        results = backend.map(run_rollout, jobs, tick)
        steps = sum(n for _, n, _ in results)
        grad = policy_gradient(results, evo.episodes, evo.population)
        norm = float(np.linalg.norm(grad))
        if norm > 0:
            theta = theta + evo.learning_rate * grad / norm
        # each rollout set's mean score (r-th rollout of every episode): the noisy policy's fitness
        noisy = np.array([s for s, _, _ in results]).reshape(evo.episodes, evo.population).mean(axis=0).tolist()
        fitness, n = score(evo, net.spec, backend, theta, training_episodes(evo, g), tick)
        steps += n
        v = None
        if validate:
            v, n = score(evo, net.spec, backend, theta, validation_episodes(evo), tick)
            steps += n
            state.validation.append(v)
        if (v > state.best_validation) if validate else (fitness > state.best):
            state.best, state.best_validation = fitness, v if validate else None
            set_genome(net, theta)
        state.fitness.append(noisy)
        state.theta = theta.tolist()
        state.env_steps += steps
        state.generations.append(Generation(g, fitness, float(np.mean(noisy)), state.best, steps,
                                            v, state.best_validation))
        on_generation(net, state)
    return state
