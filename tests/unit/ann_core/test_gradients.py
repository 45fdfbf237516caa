"""Backpropagation against finite differences of E = 1/2 sum (t - y)^2."""
import numpy as np
import pytest

from ann_core.network import Ann

from helpers import script
from paths import package_dir


def numeric_gradient(net: Ann, x, t, link: str, h: float = 1e-6) -> np.ndarray:
    W = net.links[link].W
    g = np.zeros_like(W)
    for idx in np.ndindex(W.shape):
        old = W[idx]
        W[idx] = old + h
        ep = 0.5 * np.sum((t - net.run(x, training=True)) ** 2)
        W[idx] = old - h
        em = 0.5 * np.sum((t - net.run(x, training=True)) ** 2)
        W[idx] = old
        g[idx] = (ep - em) / (2 * h)
    return g


NETS = {
    "xor-like": """
        layers:
          input: {size: 3, bias_node: true}
          hidden: {size: 4, activation_function: logistic, bias_node: true}
          output: {size: 2, activation_function: linear}
        links:
          ih: {pre: input, post: hidden, weights: [-1, 1]}
          ho: {pre: hidden, post: output, weights: [-1, 1]}
        order: [input, hidden, output]
    """,
    "deep, tanh, gain, masks, skip link": """
        layers:
          input: {size: 3, bias_node: true}
          h1: {size: 3, activation_function: tanh, gain: 1.7, threshold: 0.2, bias_node: true}
          h2: {size: 4, activation_function: logistic, gain: 0.8}
          output: {size: 2, activation_function: tanh}
        links:
          a: {pre: input, post: h1, connection_type: one-to-one, weights: [-1, 1]}
          b: {pre: h1, post: h2, connection_type: triangular, weights: [-1, 1]}
          c: {pre: h2, post: output, weights: [-1, 1]}
          skip: {pre: input, post: output, connection_type: stochastic, connection_probability: 0.6, weights: [-1, 1]}
        order: [input, h1, h2, output]
    """,
}


@pytest.mark.parametrize("name", NETS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_backprop_gradient_matches_finite_differences(name, seed):
    net = Ann(script(NETS[name]), seed=seed)
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1, 1, net.input.size)
    t = rng.uniform(-1, 1, net.output.size)
    grads = net.gradients(x, t)
    assert set(grads) == set(net.links)
    for link in net.links:
        numeric = numeric_gradient(net, x, t, link)
        arcs = net.links[link].arcs
        assert np.allclose(grads[link][arcs], numeric[arcs], atol=1e-7, rtol=1e-5), link
        # an absent arc gets no gradient (it must stay absent)
        assert np.all(grads[link][~arcs] == 0)


def test_backprop_step_descends_and_respects_rates_and_plasticity():
    spec = script("""
        layers:
          input: {size: 2, bias_node: true}
          hidden: {size: 2, activation_function: logistic, bias_node: true}
          output: {size: 1}
        links:
          ih: {pre: input, post: hidden, learning_rate: 0.5, weights: [-1, 1]}
          ho: {pre: hidden, post: output, plastic: false, weights: [-1, 1]}
        order: [input, hidden, output]
    """)
    net = Ann(spec, seed=3)
    x, t = np.array([0.3, -0.8]), np.array([0.9])
    before = net.weights()
    g = net.gradients(x, t)
    net.backprop_step(x, t)
    assert np.allclose(net.links["ih"].W, before["ih"] - 0.5 * g["ih"])
    assert np.array_equal(net.links["ho"].W, before["ho"])      # not plastic
    err_before = np.sum((t - Ann(spec, seed=3).run(x)) ** 2)
    assert np.sum((t - net.run(x)) ** 2) < err_before


@pytest.mark.parametrize("name", ["learn_xor", "avoidance", "seek"])
def test_the_chain_fast_path_trains_to_the_same_weights_as_the_general_one(name):
    from ann_core.case import load_case
    from ann_core.network import generate
    case = load_case(package_dir("ann_core") / "cases" / f"{name}.yml")
    fast, general = generate(case.script, seed=3), generate(case.script, seed=3)
    assert fast._chain is not None
    general._chain = None                     # the bookkeeping path, as for any other topology
    task = case.tasks[0]
    for _ in range(20):
        for x, t in zip(task.inputs, task.outputs):
            assert fast.backprop_step(x, t) == general.backprop_step(x, t)
    for k in fast.links:
        assert np.array_equal(fast.links[k].W, general.links[k].W)


def _chain_script(activations: list[str], sizes: list[int], bias: list[bool], gains, thresholds) -> str:
    layers = "\n".join(
        f"  l{i}: {{size: {n}, activation_function: {a}, bias_node: {str(b).lower()}, gain: {g}, threshold: {th}}}"
        for i, (a, n, b, g, th) in enumerate(zip(activations, sizes, bias, gains, thresholds)))
    links = "\n".join(f"  k{i}: {{pre: l{i}, post: l{i + 1}, learning_rate: {0.05 + 0.1 * i}, weights: [-1, 1]}}"
                      for i in range(len(sizes) - 1))
    order = ", ".join(f"l{i}" for i in range(len(sizes)))
    return f"layers:\n{layers}\nlinks:\n{links}\norder: [{order}]\n"


CHAINS = {
    # the report's shape
    "logistic hidden, linear out": (["linear", "logistic", "linear"], [2, 3, 1], [True, True, False], [1, 1, 1], [0, 0, 0]),
    # every activation, gains and thresholds, bias nodes on and off, four links
    "every activation, gains": (["tanh", "relu", "logistic", "step", "tanh"], [3, 4, 3, 2, 2],
                                [True, False, True, True, False], [0.9, 1.3, 0.7, 1.0, 1.6],
                                [0.1, -0.2, 0.3, 0.0, 0.05]),
    "one link, logistic out": (["linear", "logistic"], [4, 3], [False, False], [1, 2.0], [0, 0.4]),
}


@pytest.mark.parametrize("name", CHAINS)
def test_the_compiled_epoch_agrees_with_the_per_sample_numpy_steps(name):
    """chain_epoch.py's compiled epoch against backprop_step row by row (the numpy oracle):
    the same errors and weights to rounding, over many epochs and every activation."""
    from ann_core.chain_epoch import CODES
    from ann_core.activations import REGISTRY
    assert set(CODES) == set(REGISTRY)         # a new activation needs its compiled code too
    spec = script(_chain_script(*CHAINS[name]))
    compiled, oracle = Ann(spec, seed=5), Ann(spec, seed=5)
    assert compiled._chain is not None
    rng = np.random.default_rng(1)
    X = rng.uniform(-1, 1, (7, compiled.input.size))
    T = rng.uniform(0, 1, (7, compiled.output.size))
    for _ in range(50):
        err = compiled.train_epoch(X, T)
        oracle_err = sum(oracle.backprop_step(x, t) for x, t in zip(X, T))
        assert err == pytest.approx(oracle_err, rel=1e-12, abs=1e-15)
    assert compiled._compiled                  # it did run compiled
    activations = CHAINS[name][0]
    for i, k in enumerate(compiled.links):
        assert np.allclose(compiled.links[k].W, oracle.links[k].W, rtol=1e-12, atol=1e-14), k
        # it learned, except behind a step layer (whose derivative is zero)
        learned = not np.array_equal(compiled.links[k].W, Ann(spec, seed=5).links[k].W)
        assert learned == ("step" not in activations[i + 1:-1]), k
    # the activations are left as after the last row, as the numpy path leaves them
    for layer in compiled.layers:
        assert np.allclose(compiled.layers[layer].out, oracle.layers[layer].out, rtol=1e-12, atol=1e-14)
        assert np.allclose(compiled.layers[layer].u, oracle.layers[layer].u, rtol=1e-12, atol=1e-14)
