"""Backpropagation against finite differences of E = 1/2 sum (t - y)^2."""
import numpy as np
import pytest

from ann_core.network import Ann

from helpers import script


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
    from pathlib import Path
    case = load_case(Path(__file__).resolve().parents[1] / "ann_core" / "cases" / f"{name}.yml")
    fast, general = generate(case.script, seed=3), generate(case.script, seed=3)
    assert fast._chain is not None
    general._chain = None                     # the bookkeeping path, as for any other topology
    task = case.tasks[0]
    for _ in range(20):
        assert fast.train_epoch(task.inputs, task.outputs) == general.train_epoch(task.inputs, task.outputs)
    for k in fast.links:
        assert np.array_equal(fast.links[k].W, general.links[k].W)
