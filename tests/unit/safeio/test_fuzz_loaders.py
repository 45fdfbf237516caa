"""Property-based fuzzing of every loader: YAML text, scripts, cases, network files and
world files.  Whatever the input, the loader returns a valid object or raises InputError
with one line that names the file; nothing else escapes."""
from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ann_core import serialize
from ann_core.case import load_case
from ann_core.script import parse_script
from epuck_sim_node.world import World
from epuck_sim_node.world_config import load_world, parse_world
from safeio.errors import InputError
from safeio.yamlfile import parse_yaml
from paths import ROOT, package_dir

FILES = {
    "network": (package_dir("ann_core") / "networks" / "avoidance.net.yml").read_text(),
    "case": (package_dir("ann_core") / "cases" / "learn_xor.yml").read_text(),
    "script": (package_dir("ann_core") / "scripts" / "avoidance.yml").read_text(),
    "world": (package_dir("epuck_sim_node") / "worlds" / "default.yml").read_text(),
}
FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])

scalars = (st.none() | st.booleans() | st.integers(-10**30, 10**30) | st.floats(allow_nan=True)
           | st.text(max_size=12) | st.sampled_from(["green", "full", "bias", "logistic", "input", "-1e308"]))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4)
                      | st.dictionaries(st.text(max_size=8), inner, max_size=4), max_leaves=12)


def clean(err: InputError, file: str) -> None:
    assert str(err).startswith(file) and "\n" not in str(err), str(err)


def paths(data, prefix=()):
    """Every (path, value) in a nested document."""
    yield prefix, data
    if isinstance(data, dict):
        for k, v in data.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from paths(v, prefix + (i,))


def mutated(kind: str) -> st.SearchStrategy[str]:
    """The kind's good file with one value anywhere replaced by anything."""
    base = yaml.safe_load(FILES[kind])
    spots = [p for p, _ in paths(base) if p]

    @st.composite
    def build(draw):
        doc = yaml.safe_load(FILES[kind])
        where = draw(st.sampled_from(spots))
        node = doc
        for key in where[:-1]:
            node = node[key]
        node[where[-1]] = draw(values)
        return yaml.safe_dump(doc, allow_unicode=True)
    return build()


def load(kind: str, path: Path) -> None:
    if kind == "network":
        serialize.load(path)
    elif kind == "case":
        load_case(path)
    elif kind == "script":
        parse_script(parse_yaml(path.read_text(), str(path)))
    else:
        World(load_world(path))


@FUZZ
@given(text=st.text(max_size=300))
def test_any_text_parses_or_is_a_clean_error(text):
    try:
        parse_yaml(text, "t.yml")
    except InputError as err:
        clean(err, "t.yml")


@pytest.mark.parametrize("kind", list(FILES))
@FUZZ
@given(data=st.data())
def test_any_value_anywhere_in_a_file(kind, tmp_path, data):
    f = tmp_path / f"{kind}.yml"
    f.write_text(data.draw(mutated(kind)))
    try:
        load(kind, f)
    except InputError as err:
        clean(err, str(f))


@FUZZ
@given(cut=st.integers(0, 4000), junk=st.text(max_size=20))
def test_truncated_and_spliced_files_are_clean_errors(tmp_path, cut, junk):
    for kind, text in FILES.items():
        f = tmp_path / f"{kind}.yml"
        f.write_text(text[:cut] + junk + text[cut:][: len(junk)])
        try:
            load(kind, f)
        except InputError as err:
            clean(err, str(f))


def test_the_shipped_files_all_load():
    for kind in FILES:
        folder = {"network": "ann_core/ann_core/networks", "case": "ann_core/ann_core/cases", "script": "ann_core/ann_core/scripts",
                  "world": "epuck_sim_node/epuck_sim_node/worlds"}[kind]
        for f in sorted((ROOT / folder).glob("*.yml")):
            load(kind, f)
    assert re.search(r"format: ann_core-network", FILES["network"])
    assert parse_world(parse_yaml(FILES["world"], "w.yml")).target == "green"


def plausible_world() -> st.SearchStrategy[str]:
    """The default world with one to three of its numbers or colours changed to values a
    user might write (most still load): poses, sizes and colours, the target's among them."""
    base = yaml.safe_load(FILES["world"])
    spots = [p for p, v in paths(base) if p and (isinstance(v, (int, float)) and not isinstance(v, bool)
                                                 or str(p[-1]) == "color" or str(p[-1]).endswith("_color"))]
    numbers = st.floats(-0.6, 0.6) | st.sampled_from([0.0, 0.001, 0.02, 0.3, 1.0, 2.0])
    colors = st.lists(st.sampled_from([0.0, 0.3, 0.5, 0.6, 1.0]), min_size=3, max_size=3) | st.sampled_from(
        ["green", "red", "gray", "white", "black", "blue"])

    @st.composite
    def build(draw):
        doc = yaml.safe_load(FILES["world"])
        for where in draw(st.lists(st.sampled_from(spots), min_size=1, max_size=3, unique=True)):
            node = doc
            for key in where[:-1]:
                node = node[key] if isinstance(node, (dict, list)) else None
            if not isinstance(node, (dict, list)):
                continue            # inside a colour an earlier change made a name
            color = where[-1] == "color" or str(where[-1]).endswith("_color")
            node[where[-1]] = draw(colors if color else numbers)
        return yaml.safe_dump(doc)
    return build()


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=plausible_world())
def test_any_world_that_loads_is_evaluated_or_refused_in_one_line(tmp_path, capsys, text):
    """Past the loader: a world that loads runs through `evaluate` (a second of sim time) or
    is refused in one line (a target the seek layer cannot seek was a traceback here)."""
    from epuck_eval import evaluate
    f = tmp_path / "world.yml"
    f.write_text(text)
    try:
        World(load_world(f))
    except InputError:
        return
    capsys.readouterr()
    rc = evaluate.main(["--worlds", str(f), "--budget", "1", "--workers", "1"])
    err = capsys.readouterr().err
    assert rc in (0, 2) and "Traceback" not in err, err
    if rc == 2:
        assert err.startswith(f"error: {f}") and err.count("\n") == 1, err
