"""Training the report's cases: XOR, avoidance and seek reach their thresholds."""

import numpy as np
import pytest

from ann_core import serialize
from ann_core.case import load_case
from ann_core.network import generate
from ann_core.report import training_line
from ann_core.training import run_case, total_error, train_backprop
from paths import package_dir

PKG = package_dir("ann_core")


def test_xor_reaches_its_threshold_for_most_seeds():
    case = load_case(PKG / "cases" / "learn_xor.yml")
    task = case.tasks[0]
    assert (task.epochs, task.error_threshold) == (3000, 0.01)
    results = [train_backprop(generate(case.script, seed=s), task) for s in range(20)]
    passed = [r for r in results if r.passed]
    assert len(passed) >= 14, [round(r.error, 4) for r in results]
    for r in passed:
        assert r.error < 0.01 and r.epochs <= 3000


@pytest.mark.parametrize("name", ["learn_xor", "avoidance", "seek"])
def test_trained_case_passes_its_testing_task(name):
    case = load_case(PKG / "cases" / f"{name}.yml")
    seed = serialize.load(PKG / "networks" / f"{name}.net.yml").meta["seed"]
    net = generate(case.script, seed=seed)
    train, test = run_case(net, case)
    assert train.passed and train.error < train.task.error_threshold
    assert test.task.mode == "testing" and test.passed
    assert test.error <= test.task.error_threshold
    # the reported training error is the network's real error on the rows
    assert train.error == pytest.approx(total_error(net, train.task)[0])


@pytest.mark.parametrize("name", ["learn_xor", "avoidance", "seek"])
def test_shipped_network_passes_its_case(name):
    case = load_case(PKG / "cases" / f"{name}.yml")
    net = serialize.load(PKG / "networks" / f"{name}.net.yml")
    [test] = run_case(net, case, testing_only=True)
    assert test.passed, test.error


def test_training_stops_once_the_threshold_is_reached():
    case = load_case(PKG / "cases" / "avoidance.yml")
    task = case.tasks[0]
    net = generate(case.script, seed=0)
    result = train_backprop(net, task)
    assert result.passed and result.epochs < task.epochs
    # the same training, replayed epoch by epoch: nothing stopped it earlier
    again = generate(case.script, seed=0)
    for epoch in range(1, result.epochs):
        running = again.train_epoch(task.inputs, task.outputs)
        assert running >= task.error_threshold or total_error(again, task)[0] >= task.error_threshold
    again.train_epoch(task.inputs, task.outputs)
    assert total_error(again, task)[0] == result.error < task.error_threshold


def test_a_task_that_ends_above_its_threshold_says_so():
    case = load_case(PKG / "cases" / "learn_xor.yml")
    task = case.tasks[0]
    import dataclasses
    short = dataclasses.replace(task, epochs=20)
    result = train_backprop(generate(case.script, seed=1), short)
    assert not result.passed and result.epochs == 20
    line = training_line(result)
    assert "epoch limit (20)" in line and f"{result.error:.6g}" in line and "--seed" in line


def test_per_link_learning_rates_are_used():
    case = load_case(PKG / "cases" / "seek.yml")
    net = generate(case.script, seed=0)
    assert {link.spec.learning_rate for link in net.links.values()} == {0.3}
    avoid = generate(load_case(PKG / "cases" / "avoidance.yml").script, seed=0)
    # avoidance.yml gives no rate: the default from defaults.yml
    assert {link.spec.learning_rate for link in avoid.links.values()} == {0.1}


def test_inactive_layer_is_silent_in_training_only():
    from helpers import script
    spec = script("""
        layers:
          input: {size: 1}
          side: {size: 1, active_during_training: false}
          out: {size: 1}
        links:
          a: {pre: input, post: side, weights: 1.0}
          b: {pre: side, post: out, weights: 2.0}
          c: {pre: input, post: out, weights: 1.0}
        order: [input, side, out]
    """)
    net = generate(spec)
    x = np.array([1.0])
    assert net.run(x)[0] == pytest.approx(3.0)
    assert net.run(x, training=True)[0] == pytest.approx(1.0)
