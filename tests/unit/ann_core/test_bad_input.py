"""Every class of bad input: one line naming file, field and line; exit 2; nothing written."""
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ann_core.case import parse_row
from ann_core.cli import main
from safeio.errors import InputError
from ann_core.script import parse_script
from safeio.yamlfile import Source, parse_yaml

GOOD_SCRIPT = """\
layers:
  input:
    size: 2
    bias_node: true
  hidden:
    size: 2
    activation_function: logistic
  output:
    size: 1
links:
  input_hidden:
    pre: input
    post: hidden
  hidden_output:
    pre: hidden
    post: output
    learning_rule: backprop
order: [input, hidden, output]
"""

GOOD_CASE = """\
class: text
script: net
tasks:
  - mode: training-backpropagation
    epochs: 10
    input: ['0 0', '1 1']
    output: ['0', '1']
"""

# (what to replace in the script, with what, expected field path, expected line, words)
SCRIPT_CASES = [
    ("activation_function: logistic", "activaton_function: logistic", "layers.hidden.activaton_function", 7,
     "did you mean 'activation_function'"),
    ("size: 2\n    bias", "size: six\n    bias", "layers.input.size", 3, "expected a whole number"),
    ("pre: hidden", "pre: hiden", "links.hidden_output.pre", 15, "unknown layer 'hiden' (did you mean 'hidden'?)"),
    ("size: 1", "size: 0", "layers.output.size", 9, "at least 1"),
    ("activation_function: logistic", "activation_function: sigmod", "layers.hidden.activation_function", 7,
     "unknown activation function 'sigmod' (did you mean 'sigmoid'?)"),
    ("learning_rule: backprop", "learning_rule: hebian", "links.hidden_output.learning_rule", 17,
     "unknown learning rule 'hebian' (did you mean 'hebbian'?)"),
    ("order: [input, hidden, output]", "order: [input, hidden, outptu]", "order.2", 18, "unknown layer 'outptu'"),
    ("    post: hidden\n", "    post: hidden\n    weights: [[1, 2], [3, 4]]\n", "links.input_hidden.weights", 14,
     "expected 2x3"),
    ("    post: hidden\n", "    post: hidden\n    weights: [.nan, 1]\n", "links.input_hidden.weights.0", 14,
     "finite"),
    ("    post: hidden\n", "    post: hidden\n    connection_type: one-to-many\n",
     "links.input_hidden.connection_type", 14, "did you mean 'one-to-one'"),
    ("  hidden_output:\n", "  hidden_output:\n    lerning_rate: 0.3\n", "links.hidden_output.lerning_rate", 15,
     "did you mean 'learning_rate'"),
    ("layers:", "layers:\n  extra:\n    size: 3", "layers.extra", 2, "missing from 'order'"),
    ("  input:\n    size: 2", "  input:\n    size: [2", "", None, "invalid YAML"),
]


def write(tmp_path, script=GOOD_SCRIPT, case=GOOD_CASE):
    (tmp_path / "net.yml").write_text(script)
    (tmp_path / "case.yml").write_text(case)
    return tmp_path / "case.yml"


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def test_the_good_files_are_good(tmp_path, capsys):
    case = write(tmp_path)
    assert main(["check", str(case), str(tmp_path / "net.yml")]) == 0


@pytest.mark.parametrize("old,new,field,line,words", SCRIPT_CASES)
def test_bad_script(tmp_path, capsys, old, new, field, line, words):
    assert old in GOOD_SCRIPT
    case = write(tmp_path, script=GOOD_SCRIPT.replace(old, new, 1))
    out = tmp_path / "out.net.yml"
    assert main(["train", str(case), "-o", str(out), "-q"]) == 2
    msg = one_error_line(capsys)
    script_file = str(tmp_path / "net.yml")
    if line is not None:
        assert msg.startswith(f"error: {script_file}:{line}: {field}: "), msg
    else:
        assert msg.startswith(f"error: {script_file}:"), msg
    assert words in msg
    assert not out.exists()
    assert main(["check", str(tmp_path / "net.yml")]) == 2
    assert one_error_line(capsys) == msg


CASE_CASES = [
    ("input: ['0 0', '1 1']", "input: ['0 0', '1 1 1']", "tasks.0.input.1", 6, "3 values, expected 2"),
    ("input: ['0 0', '1 1']", "input: ['0 0', '1 x']", "tasks.0.input.1", 6, "'x' is not a number"),
    ("input: ['0 0', '1 1']", "input: ['0 0', '1 nan']", "tasks.0.input.1", 6, "not a finite number"),
    ("output: ['0', '1']", "output: ['0 1', '1']", "tasks.0.output.0", 7, "2 values, expected 1"),
    ("output: ['0', '1']", "output: ['0']", "tasks.0.output", 7, "1 output rows for 2 input rows"),
    ("mode: training-backpropagation", "mode: training-backprop", "tasks.0.mode", 4,
     "did you mean 'training-backpropagation'"),
    ("epochs: 10", "epochs: -3", "tasks.0.epochs", 5, "at least 1"),
    ("epochs: 10", "epoch: 10", "tasks.0.epoch", 5, "did you mean 'epochs'"),
    ("script: net", "script: nowhere", "script", 2, "script 'nowhere' not found"),
    ("    output: ['0', '1']\n", "", "tasks.0.output", 4, "needs 'output' rows"),
]


@pytest.mark.parametrize("old,new,field,line,words", CASE_CASES)
def test_bad_case(tmp_path, capsys, old, new, field, line, words):
    assert old in GOOD_CASE
    case = write(tmp_path, case=GOOD_CASE.replace(old, new, 1))
    out = tmp_path / "out.net.yml"
    assert main(["train", str(case), "-o", str(out), "-q"]) == 2
    msg = one_error_line(capsys)
    assert msg.startswith(f"error: {case}:{line}: {field}: "), msg
    assert words in msg
    assert not out.exists()


def test_empty_task_list(tmp_path, capsys):
    case = write(tmp_path, case="class: text\nscript: net\ntasks: []\n")
    assert main(["check", str(case)]) == 2
    assert one_error_line(capsys) == f"error: {case}:3: tasks: the task list is empty"


def test_missing_files(tmp_path, capsys):
    assert main(["train", str(tmp_path / "nope.yml")]) == 2
    assert one_error_line(capsys) == f"error: {tmp_path / 'nope.yml'}: no such file"
    assert main(["show", str(tmp_path / "nope.net.yml")]) == 2
    assert "no such file" in one_error_line(capsys)


def test_a_failed_run_keeps_the_existing_output_file(tmp_path, capsys):
    case = write(tmp_path, case=GOOD_CASE.replace("'1 1'", "'1 q'"))
    out = tmp_path / "out.net.yml"
    out.write_text("precious")
    assert main(["train", str(case), "-o", str(out), "-q"]) == 2
    capsys.readouterr()
    assert out.read_text() == "precious"


# ---- property-based ------------------------------------------------------------------
finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, width=64)     # the documented range


@given(st.lists(finite, min_size=1, max_size=8))
def test_rows_round_trip(values):
    text = " ".join(repr(v) for v in values) + "  # a comment"
    row, label = parse_row(Source("f", None), "r", text)
    assert list(row) == values and label == "a comment"


@given(st.floats(min_value=1e6, exclude_min=True, allow_nan=False))
def test_row_values_beyond_the_limit_are_refused(big):
    for v in (big, -big):
        with pytest.raises(InputError, match="within"):
            parse_row(Source("f", None), "r", f"0 {v!r}")


@given(st.text(max_size=30))
def test_any_row_text_parses_or_is_a_clean_error(text):
    try:
        row, _ = parse_row(Source("f", None), "r", text)
    except InputError as err:
        assert str(err).startswith("f: r: ")
    else:
        assert len(row) >= 1 and all(abs(v) < float("inf") for v in row)


yaml_values = st.recursive(
    st.none() | st.booleans() | st.integers(-5, 5) | finite | st.sampled_from(
        ["input", "hidden", "output", "full", "logistic", "oja", "x"]),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(
        st.sampled_from(["size", "pre", "post", "weights", "bias_node", "order", "q"]), inner, max_size=3),
    max_leaves=8)


@settings(max_examples=300, deadline=None)
@given(section=st.sampled_from(["layers.hidden", "layers.hidden.size", "links.input_hidden",
                                "links.input_hidden.weights", "links.input_hidden.connection_type",
                                "order", "layers", "links.hidden_output.pre"]),
       value=yaml_values)
def test_any_value_anywhere_gives_a_script_or_a_clean_error(section, value):
    import yaml
    data = yaml.safe_load(GOOD_SCRIPT)
    node = data
    *parents, last = section.split(".")
    for key in parents:
        node = node[key]
    node[last] = value
    text = yaml.safe_dump(data)
    try:
        parse_script(parse_yaml(text, "fuzz.yml"))
    except InputError as err:
        assert str(err).startswith("fuzz.yml")
        assert "\n" not in str(err)
