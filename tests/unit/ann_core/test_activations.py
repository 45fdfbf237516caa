import numpy as np
import pytest

from ann_core import activations


@pytest.mark.parametrize("name", ["linear", "logistic", "tanh", "relu"])
@pytest.mark.parametrize("gain,threshold", [(1.0, 0.0), (2.5, 0.3)])
def test_derivative_matches_finite_difference(name, gain, threshold):
    act = activations.resolve(name)
    u = np.array([-2.1, -0.7, 0.4, 1.3, 3.2])  # away from the ReLU kink
    h = 1e-6
    numeric = (activations.apply(act, u + h, gain, threshold)
               - activations.apply(act, u - h, gain, threshold)) / (2 * h)
    y = activations.apply(act, u, gain, threshold)
    assert np.allclose(activations.derivative(act, u, y, gain, threshold), numeric, atol=1e-6)


def test_hand_values():
    u = np.array([-1.0, 0.0, 2.0])
    assert np.allclose(activations.resolve("logistic").fn(u), 1 / (1 + np.exp(-u)))
    assert np.array_equal(activations.resolve("step").fn(u), [0.0, 1.0, 1.0])
    assert np.array_equal(activations.resolve("relu").fn(u), [0.0, 0.0, 2.0])
    # step with a threshold: fires at u >= threshold
    step = activations.resolve("step")
    assert np.array_equal(activations.apply(step, u, 1.0, 0.5), [0.0, 0.0, 1.0])


def test_logistic_does_not_overflow():
    y = activations.resolve("logistic").fn(np.array([-1000.0, 1000.0]))
    assert np.array_equal(y, [0.0, 1.0])


def test_aliases_resolve_to_the_same_function():
    assert activations.resolve("sigmoid") is activations.resolve("logistic")
    assert activations.resolve("positive-linear") is activations.resolve("relu")
