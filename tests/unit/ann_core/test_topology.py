"""Arcs of each connection type, index by index."""
import numpy as np
import pytest

from ann_core.network import Ann

from helpers import two_layer


def arcs(spec, link="ab"):
    return Ann(spec).links[link].arcs


def test_full():
    a = arcs(two_layer(3, 2, "full"))
    assert a.shape == (2, 3) and a.all()


def test_one_to_one_connects_equal_indices():
    a = arcs(two_layer(4, 4, "one-to-one"))
    for j in range(4):
        for i in range(4):
            assert a[j, i] == (i == j), (j, i)


def test_one_to_one_bias_reaches_every_post_node():
    a = arcs(two_layer(3, 3, "one-to-one", bias=True))
    assert a[:, 3].all()
    assert np.array_equal(a[:, :3], np.eye(3, dtype=bool))


def test_triangular_connects_pre_i_to_post_j_when_i_le_j():
    a = arcs(two_layer(3, 4, "triangular"))
    for j in range(4):
        for i in range(3):
            assert a[j, i] == (i <= j), (j, i)
    assert a.sum() == 3 + 3 + 2 + 1


def test_stochastic_is_seeded_and_near_its_probability():
    extra = ", connection_probability: 0.3, connection_seed: 7"
    a1 = arcs(two_layer(40, 50, "stochastic", extra))
    a2 = arcs(two_layer(40, 50, "stochastic", extra))
    a3 = arcs(two_layer(40, 50, "stochastic", ", connection_probability: 0.3, connection_seed: 8"))
    assert np.array_equal(a1, a2)
    assert not np.array_equal(a1, a3)
    assert 0.25 < a1.mean() < 0.35


@pytest.mark.parametrize("p,expected", [(0.0, 0), (1.0, 6)])
def test_stochastic_extremes(p, expected):
    assert arcs(two_layer(2, 3, "stochastic", f", connection_probability: {p}")).sum() == expected


def test_custom_arcs_and_their_weights():
    spec = two_layer(3, 2, "custom", ", arcs: [[0, 1, 0.5], [2, 0, -1.5], [bias, 1, 0.25]]", bias=True)
    net = Ann(spec)
    link = net.links["ab"]
    expected = np.zeros((2, 4), dtype=bool)
    expected[1, 0] = expected[0, 2] = expected[1, 3] = True
    assert np.array_equal(link.arcs, expected)
    assert link.W[1, 0] == 0.5 and link.W[0, 2] == -1.5 and link.W[1, 3] == 0.25
    assert np.count_nonzero(link.W) == 3


def test_missing_arcs_stay_zero_through_training():
    spec = two_layer(3, 3, "one-to-one")
    net = Ann(spec)
    for _ in range(5):
        net.backprop_step(np.array([1.0, 2.0, 3.0]), np.array([0.0, 1.0, 0.0]))
    W = net.links["ab"].W
    assert np.all(W[~np.eye(3, dtype=bool)] == 0)


def test_initial_weights_fixed_range_and_matrix():
    fixed = Ann(two_layer(2, 2, "full")).links["ab"].W
    assert np.all(fixed == 1.0)
    from helpers import script
    ranged = Ann(script("""
        layers: {a: {size: 5}, b: {size: 6}}
        links: {ab: {pre: a, post: b, weights: [0.3, 0.7]}}
        order: [a, b]
    """), seed=4).links["ab"].W
    assert ranged.min() >= 0.3 and ranged.max() <= 0.7 and ranged.std() > 0
    matrix = Ann(script("""
        layers: {a: {size: 2, bias_node: true}, b: {size: 2}}
        links: {ab: {pre: a, post: b, weights: [[1, 2, 3], [4, 5, 6]]}}
        order: [a, b]
    """)).links["ab"].W
    assert np.array_equal(matrix, [[1, 2, 3], [4, 5, 6]])
