"""epuck_eval.compare: two evaluate runs compared episode by episode (no ROS)."""
import json
import os
import subprocess
import sys

import pytest


def rows(reached, spl, collisions, family="open-6", worlds=None):
    worlds = worlds or [f"w{i}.yml" for i in range(len(reached))]
    return [{"world": w, "family": family, "seed": 7, "reached_target": r, "spl": s, "collisions": c}
            for w, r, s, c in zip(worlds, reached, spl, collisions)]


BASE = rows([True, True, False, True], [0.8, 0.6, 0.0, 0.9], [0, 1, 0, 0])


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "epuck_eval.compare", *map(str, args)], capture_output=True,
                          text=True, timeout=120)


def write(path, doc):
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("content, words", [
    ('{"results": [1, 2', "bad.json:1: --other: not JSON"),
    ('{"episodes": 3}', "no 'results' list"),
    (json.dumps([{"controller": "ann", "results": []}, {"controller": "reflex", "results": []}]),
     "2 controllers (ann, reflex)"),
    (json.dumps({"results": BASE[:2] + [{"world": "w2.yml", "seed": 7, "reached_target": "yes", "spl": 0.0,
                                         "collisions": 0}]}), "results.2"),
])
def test_a_bad_file_is_one_line_naming_it_and_writes_nothing(tmp_path, content, words):
    good = write(tmp_path / "good.json", {"results": BASE})
    bad = tmp_path / "bad.json"
    bad.write_text(content)
    out = tmp_path / "out.json"
    p = run_cli("--baseline", good, "--other", bad, "--json", out)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert str(bad) in p.stderr and words in p.stderr and "Traceback" not in p.stderr
    assert not out.exists()


def test_two_real_evaluate_runs_of_one_controller_show_no_difference(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    files = []
    for name in ("a", "b"):
        path = tmp_path / f"{name}.json"
        p = subprocess.run([sys.executable, "-m", "epuck_eval.evaluate", "--family", "open-2", "--family", "open-6",
                            "--episodes", "2", "--seeds", "1", "--seed", "3", "--workers", "1", "--json", str(path)],
                           capture_output=True, text=True, timeout=300, env=env)
        assert p.returncode == 0, p.stderr[-2000:]
        files.append(path)
    out = tmp_path / "paired.json"
    p = run_cli("--baseline", files[0], "--other", tmp_path, "--names", "first", "second", "--json", out)
    # the folder holds both runs: every episode twice on that side
    assert p.returncode == 2 and "--other: an episode" in p.stderr and "twice" in p.stderr
    p = run_cli("--baseline", files[0], "--other", files[1], "--names", "first", "second", "--json", out)
    assert p.returncode == 0, p.stderr
    doc = json.loads(out.read_text())
    assert doc["episodes"] == 4 and doc["unpaired"] == 0
    for k in ("success", "spl", "collisions"):
        assert doc[k]["mean"] == 0 and doc[k]["p"] == 1.0 and doc[k]["verdict"] == "no difference shown"
    assert set(doc["families"]) == {"open-2", "open-6"}
    assert "first" in p.stdout and "second" in p.stdout
