"""ann_core's training-reinforce mode: REINFORCE with a baseline on the plastic weights
(no simulator: the `rows` fitness, whose expected score has a gradient to check against)."""

import numpy as np
import pytest

from ann_core.backends import LocalBackend
from ann_core.case import load_case
from ann_core.episodes import genome
from ann_core.network import generate
from ann_core.policy_gradient import GaussianPolicy, plastic_gradient, policy_gradient, run_rollout

from helpers import INPUT, OR, evolve_case, or_reinforce_case


def test_the_policy_adds_noise_and_sums_its_score_function(tmp_path):
    """Against the definition: grad log N(a; y, sigma^2) = (a - y)/sigma^2 dy/dtheta, dy/dtheta
    by central finite differences of the noiseless network."""
    case = load_case(or_reinforce_case(tmp_path))
    net = generate(case.script, seed=1)
    theta, sigma = genome(net), 0.2
    policy = GaussianPolicy(net.spec, theta, sigma, np.random.default_rng(5))
    x = np.array([1.0, 0.0])
    a = policy.run(x)
    y = net.run(x)
    assert not np.allclose(a, y)                               # noise on the output
    from ann_core.episodes import set_genome
    dy = np.zeros((len(y), len(theta)))
    for k in range(len(theta)):
        for sign in (1, -1):
            t = theta.copy()
            t[k] += sign * 1e-6
            set_genome(net, t)
            dy[:, k] += sign * net.run(x) / 2e-6
    assert policy.score_gradient == pytest.approx((a - y) / sigma ** 2 @ dy, rel=1e-5, abs=1e-6)
    assert policy.run(x, training=True) == pytest.approx(y)   # backprop's own pass: no noise


def test_with_noise_on_nonzero_input_only_an_all_zero_input_is_answered_without_noise(tmp_path):
    case = load_case(or_reinforce_case(tmp_path, extra="    noise: nonzero-input\n"))
    assert case.tasks[0].evolution.noise == "nonzero-input"
    net = generate(case.script, seed=1)
    policy = GaussianPolicy(net.spec, genome(net), 0.2, np.random.default_rng(5), only_nonzero_input=True)
    assert np.array_equal(policy.run(np.zeros(2)), net.run(np.zeros(2)))
    assert not policy.score_gradient.any()                     # no noise, no score term
    assert not np.allclose(policy.run(np.array([0.0, 1.0])), net.run(np.array([0.0, 1.0])))
    assert policy.score_gradient.any()


def test_the_estimate_is_the_gradient_of_the_expected_score(tmp_path):
    """rows: E[score] = -sum (t - y)^2 - const, so the estimate over many rollouts must point
    where that function's gradient (backpropagation's, with the targets) does."""
    case = load_case(or_reinforce_case(tmp_path, output=['0', '1', '1', '0']))
    evo = case.tasks[0].evolution
    net = generate(case.script, seed=1)
    theta = genome(net)
    n = 3000
    results = [run_rollout(("rows", evo.options, net.spec, theta.tolist(), 0, 0.1, (0, r), "always")) for r in range(n)]
    estimate = policy_gradient(results, 1, n)
    exact = np.zeros_like(theta)
    for x, t in zip(np.array(evo.options["input"]), np.array(evo.options["output"])):
        exact -= 2 * plastic_gradient(net, net.gradients(x, t))      # d/dtheta of -(t - y)^2
    cosine = estimate @ exact / np.linalg.norm(estimate) / np.linalg.norm(exact)
    assert cosine > 0.999
    assert np.linalg.norm(estimate) == pytest.approx(np.linalg.norm(exact), rel=0.1)


def test_the_baseline_is_each_episodes_mean_score():
    # two episodes of two rollouts: advantages +-1 and +-2 around each episode's own mean
    results = [(1.0, 1, [1.0, 0.0]), (3.0, 1, [0.0, 1.0]), (10.0, 1, [2.0, 0.0]), (14.0, 1, [0.0, 2.0])]
    assert policy_gradient(results, 2, 2) == pytest.approx([(-1 * 1 + -2 * 2) / 4, (1 * 1 + 2 * 2) / 4])


def test_a_few_updates_on_a_fixed_seed_improve_the_fitness(tmp_path):
    net, state = evolve_case(or_reinforce_case(tmp_path), LocalBackend(1))
    assert len(state.generations) == 20 and len(state.fitness[0]) == 8
    # per update: 8 rollouts, then the new weights without noise, 4 rows each; and the start
    assert state.env_steps == (20 * (8 + 1) + 1) * 4
    first, last = state.generations[0], state.generations[-1]
    assert last.best_so_far > state.start + 0.5 and last.mean > first.mean
    err = sum((float(t) - net.run(np.array(x.split(), float))[0]) ** 2 for x, t in zip(INPUT, OR))
    assert -err == pytest.approx(state.best, abs=1e-12)            # the network kept is the best one
    assert np.linalg.norm(np.array(state.theta) - np.array(state.x0)) <= 20 * 0.1 + 1e-9   # steps of 0.1
