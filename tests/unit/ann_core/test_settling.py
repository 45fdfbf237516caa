"""Recurrent layers settle: stop on quiescence (a tolerance) or on the round limit."""
import numpy as np
import pytest

from ann_core.network import Ann

from helpers import script


def self_loop(weight: float, quiescence: float = 1e-3, rounds: int = 100) -> Ann:
    return Ann(script(f"""
        layers:
          input: {{size: 1}}
          r: {{size: 1, quiescence_threshold: {quiescence}, max_settling_rounds: {rounds}}}
        links:
          in_r: {{pre: input, post: r, weights: 1.0}}
          r_r: {{pre: r, post: r, weights: {weight}}}
        order: [input, r]
    """))


def test_settles_on_quiescence():
    # y_k = 1 + 0.5 * y_{k-1}: the change at round k is 0.5^(k-1), first below 1e-3 at k = 11
    net = self_loop(0.5)
    assert net.layers["r"].recurrent
    y = net.run(np.array([1.0]))
    assert net.layers["r"].settling_rounds == 11
    assert y[0] == pytest.approx(2 * (1 - 0.5 ** 11))


def test_stops_at_the_round_limit():
    net = self_loop(0.5, rounds=3)
    y = net.run(np.array([1.0]))
    assert net.layers["r"].settling_rounds == 3
    assert y[0] == pytest.approx(1.75)


def test_a_diverging_loop_is_cut_off_by_the_round_limit():
    net = self_loop(1.0, rounds=7)
    y = net.run(np.array([1.0]))
    assert net.layers["r"].settling_rounds == 7 and y[0] == pytest.approx(7.0)


def test_quiescence_is_a_tolerance_not_equality():
    # with a loose tolerance the layer stops early, far from the exact fixed point
    net = self_loop(0.5, quiescence=0.2)
    net.run(np.array([1.0]))
    assert net.layers["r"].settling_rounds == 4      # changes 1, .5, .25, .125


def test_backward_link_carries_the_previous_input_state():
    # context layer: h gets input now and out from the previous step (Elman style)
    net = Ann(script("""
        layers:
          input: {size: 1}
          h: {size: 1}
          out: {size: 1}
        links:
          ih: {pre: input, post: h, weights: 1.0}
          ho: {pre: h, post: out, weights: 1.0}
          oh: {pre: out, post: h, weights: 0.5}
        order: [input, h, out]
    """))
    assert net.links["oh"].recurrent and not net.links["ih"].recurrent
    assert net.run(np.array([1.0]))[0] == pytest.approx(1.0)   # out was 0
    assert net.run(np.array([1.0]))[0] == pytest.approx(1.5)   # 1 + 0.5 * 1
    net.reset()
    assert net.run(np.array([1.0]))[0] == pytest.approx(1.0)
