"""Saving and loading networks: exact round trip, continued training, refusal of bad files."""

import numpy as np
import pytest

from ann_core import serialize
from ann_core.case import load_case
from safeio.errors import InputError
from ann_core.network import Ann, generate

from helpers import script
from paths import package_dir

CASES = package_dir("ann_core") / "cases"


def trained_xor(epochs: int, seed: int = 1) -> tuple[Ann, object]:
    case = load_case(CASES / "learn_xor.yml")
    net = generate(case.script, seed=seed)
    task = case.tasks[0]
    for _ in range(epochs):
        net.train_epoch(task.inputs, task.outputs)
    return net, task


def test_round_trip_gives_identical_outputs_and_weights(tmp_path):
    net, task = trained_xor(300)
    path = serialize.save(net, tmp_path / "xor.net.yml", meta={"seed": 1})
    back = serialize.load(path)
    for name in net.links:
        assert np.array_equal(back.links[name].W, net.links[name].W)
    for x in task.inputs:
        assert np.array_equal(back.run(x), net.run(x))
    assert back.spec.layers == net.spec.layers and back.spec.order == net.spec.order


def test_a_file_loaded_again_is_a_new_network_and_a_rewritten_file_is_read_again(tmp_path):
    net, task = trained_xor(300)
    path = serialize.save(net, tmp_path / "xor.net.yml", meta={"seed": 1, "notes": [1, 2]})
    first, second = serialize.load(path), serialize.load(path)          # the second from the parsed cache
    assert first is not second and first.links["input_hidden"].W is not second.links["input_hidden"].W
    for x in task.inputs:
        assert np.array_equal(first.run(x), second.run(x))
    first.train_epoch(task.inputs, task.outputs)                         # training one leaves the other
    first.meta["notes"].append(3)
    third = serialize.load(path)
    for name in net.links:
        assert np.array_equal(third.links[name].W, net.links[name].W)
        assert not np.array_equal(first.links[name].W, net.links[name].W)
    assert third.meta["notes"] == [1, 2]
    serialize.save(first, path, meta={"seed": 1})                        # the file changes: read again
    for name in net.links:
        assert np.array_equal(serialize.load(path).links[name].W, first.links[name].W)


def test_round_trip_keeps_masks_settings_and_recurrence(tmp_path):
    spec = script("""
        layers:
          input: {size: 3, bias_node: true}
          h: {size: 3, activation_function: tanh, gain: 1.3, quiescence_threshold: 0.01, max_settling_rounds: 9}
          out: {size: 2, activation_function: logistic}
        links:
          a: {pre: input, post: h, connection_type: one-to-one, learning_rate: 0.05}
          b: {pre: h, post: out, connection_type: stochastic, connection_probability: 0.5, connection_seed: 3}
          c: {pre: h, post: h, connection_type: custom, arcs: [[0, 1, 0.2], [2, 0, -0.1]], learning_rule: oja}
        order: [input, h, out]
    """)
    net = Ann(spec, seed=5)
    back = serialize.load(serialize.save(net, tmp_path / "n.yml"))
    for name, link in net.links.items():
        assert np.array_equal(back.links[name].arcs, link.arcs)
        assert back.links[name].spec.learning_rule == link.spec.learning_rule
    x = np.array([0.2, -0.5, 0.9])
    assert np.array_equal(back.run(x), net.run(x))
    assert back.layers["h"].recurrent


def test_a_loaded_network_keeps_training_exactly_as_if_never_saved(tmp_path):
    net_a, task = trained_xor(200)
    path = serialize.save(net_a, tmp_path / "half.yml")
    net_b = serialize.load(path)
    for _ in range(200):
        net_a.train_epoch(task.inputs, task.outputs)
        net_b.train_epoch(task.inputs, task.outputs)
    whole, _ = trained_xor(400)
    for name in whole.links:
        assert np.array_equal(net_b.links[name].W, whole.links[name].W)
        assert np.array_equal(net_a.links[name].W, whole.links[name].W)


def _saved_text(tmp_path) -> str:
    net, _ = trained_xor(10)
    return serialize.save(net, tmp_path / "ok.yml").read_text()


@pytest.mark.parametrize("mutate,field,words", [
    (lambda t: t.replace("version: 1", "version: 7"), "version", "version 7 is not supported"),
    (lambda t: t.replace("format: ann_core-network", "format: other"), "format", "not an ann_core network"),
    (lambda t: t.replace("hidden:\n    size: 2", "hidden:\n    size: 3", 1).replace("{size: 2, activation_function: logistic", "{size: 3, activation_function: logistic"),
     "links.input_hidden.weights", "expected 3x3"),
])
def test_bad_network_files_are_refused(tmp_path, mutate, field, words):
    bad = tmp_path / "bad.yml"
    bad.write_text(mutate(_saved_text(tmp_path)))
    with pytest.raises(InputError) as err:
        serialize.load(bad)
    assert err.value.path == field and words in str(err.value)
    assert str(bad) in str(err.value)


def test_nan_weights_are_refused(tmp_path):
    text = _saved_text(tmp_path)
    import re
    bad = tmp_path / "nan.yml"
    bad.write_text(re.sub(r"(weights:\n\s*- \[)[-0-9.e]+", r"\1.nan", text, count=1))
    with pytest.raises(InputError) as err:
        serialize.load(bad)
    assert "finite" in str(err.value) and err.value.path.startswith("links.input_hidden.weights")
    assert err.value.line is not None


def test_saving_nan_leaves_the_old_file_and_no_temporaries(tmp_path):
    net, _ = trained_xor(10)
    path = serialize.save(net, tmp_path / "net.yml")
    before = path.read_bytes()
    net.links["hidden_output"].W[0, 0] = np.nan
    with pytest.raises(InputError):
        serialize.save(net, path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["net.yml"]


def test_save_is_atomic_when_writing_fails(tmp_path, monkeypatch):
    net, _ = trained_xor(10)
    path = serialize.save(net, tmp_path / "net.yml")
    before = path.read_bytes()

    def broken_replace(src, dst):
        raise OSError(28, "No space left on device")
    from safeio import atomic
    monkeypatch.setattr(atomic.os, "replace", broken_replace)
    net.links["hidden_output"].W[0, 0] += 1.0
    with pytest.raises(OSError):
        serialize.save(net, path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["net.yml"]


def test_the_file_is_human_readable_yaml_without_python_tags(tmp_path):
    text = _saved_text(tmp_path)
    assert "!!python" not in text and "format: ann_core-network" in text
    assert "learning_rate: 0.2" in text and "activation_function: logistic" in text
