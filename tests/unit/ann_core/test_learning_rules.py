"""Hebbian and Oja updates against hand-computed values; Oja converges to unit length."""
import numpy as np
import pytest

from ann_core.case import load_case
from ann_core.learning_rules import hebbian, oja
from ann_core.network import Ann
from ann_core.training import run_case

from helpers import script


def one_link(rule: str, weights="[[0.5, -0.2]]", rate=0.1):
    return Ann(script(f"""
        layers: {{x: {{size: 2}}, y: {{size: 1}}}}
        links: {{xy: {{pre: x, post: y, learning_rule: {rule}, learning_rate: {rate}, weights: {weights}}}}}
        order: [x, y]
    """))


def test_hebbian_by_hand():
    net = one_link("hebbian")
    net.hebbian_step(np.array([1.0, 2.0]))
    # y = 0.5*1 - 0.2*2 = 0.1;  dw = 0.1 * 0.1 * [1, 2]
    assert np.allclose(net.links["xy"].W, [[0.51, -0.18]])


def test_oja_by_hand_uses_pre_minus_post_times_weight():
    net = one_link("oja")
    net.hebbian_step(np.array([1.0, 2.0]))
    # dw = eta * y * (x - y * w) = 0.1 * 0.1 * ([1, 2] - 0.1 * [0.5, -0.2]) = [0.0095, 0.0202]
    assert np.allclose(net.links["xy"].W, [[0.5095, -0.1798]])


def test_rule_functions_directly():
    W = np.array([[0.2, 0.4], [-0.3, 0.1]])
    x, y = np.array([1.0, -1.0]), np.array([0.5, 2.0])
    assert np.allclose(hebbian(W, x, y, 0.2), [[0.1, -0.1], [0.4, -0.4]])
    expected = np.array([[0.5 * (1 - 0.5 * 0.2), 0.5 * (-1 - 0.5 * 0.4)],
                         [2.0 * (1 - 2.0 * -0.3), 2.0 * (-1 - 2.0 * 0.1)]]) * 0.2
    assert np.allclose(oja(W, x, y, 0.2), expected)


def test_non_plastic_and_backprop_links_do_not_learn_hebbian():
    for net in (one_link("backprop"), one_link("none")):
        before = net.links["xy"].W.copy()
        net.hebbian_step(np.array([1.0, 2.0]))
        assert np.array_equal(net.links["xy"].W, before)


def test_oja_converges_to_the_unit_principal_component():
    rng = np.random.default_rng(0)
    # zero-mean data stretched along (1, 1)/sqrt(2)
    z = rng.normal(size=(300, 2)) * [2.0, 0.3]
    rot = np.array([[1, -1], [1, 1]]) / np.sqrt(2)
    data = z @ rot.T
    net = one_link("oja", weights="[[0.3, -0.1]]", rate=0.005)
    for _ in range(30):
        for x in data:
            net.hebbian_step(x)
    w = net.links["xy"].W[0]
    assert np.linalg.norm(w) == pytest.approx(1.0, abs=0.05)
    assert abs(w @ np.array([1, 1]) / np.sqrt(2)) == pytest.approx(1.0, abs=0.02)


def test_plain_hebbian_grows_without_bound_where_oja_does_not():
    data = np.array([[1.0, 0.5], [0.8, 0.9]])
    heb, oj = one_link("hebbian", "[[0.3, 0.3]]", 0.05), one_link("oja", "[[0.3, 0.3]]", 0.05)
    for _ in range(200):
        for x in data:
            heb.hebbian_step(x)
            oj.hebbian_step(x)
    assert np.linalg.norm(heb.links["xy"].W) > 10
    assert np.linalg.norm(oj.links["xy"].W) < 1.5


def test_training_hebbian_task_from_a_case_file(tmp_path):
    (tmp_path / "pca.yml").write_text("""
layers:
  x: {size: 2}
  y: {size: 1}
links:
  xy: {pre: x, post: y, learning_rule: oja, learning_rate: 0.02, weights: [[0.3, -0.1]]}
order: [x, y]
""")
    (tmp_path / "case.yml").write_text("""
class: text
script: pca
tasks:
  - mode: training-hebbian
    epochs: 200
    input: ['2 2', '-2 -2', '0.3 -0.3', '-0.3 0.3']
""")
    case = load_case(tmp_path / "case.yml")
    net = Ann(case.script)
    [result] = run_case(net, case)
    assert result.epochs == 200
    w = net.links["xy"].W[0]
    assert np.allclose(np.abs(w), [np.sqrt(0.5)] * 2, atol=0.02)
