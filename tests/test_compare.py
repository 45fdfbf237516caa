"""epuck_eval.compare: two evaluate runs compared episode by episode (no ROS)."""
import json
import math
import os
import random
import subprocess
import sys

import pytest
from scipy import stats

from epuck_eval.compare import compare, format_table, main


def rows(reached, spl, collisions, family="open-6", worlds=None):
    worlds = worlds or [f"w{i}.yml" for i in range(len(reached))]
    return [{"world": w, "family": family, "seed": 7, "reached_target": r, "spl": s, "collisions": c}
            for w, r, s, c in zip(worlds, reached, spl, collisions)]


BASE = rows([True, True, False, True], [0.8, 0.6, 0.0, 0.9], [0, 1, 0, 0])
OTHER = rows([True, False, True, True], [0.9, 0.0, 0.7, 1.0], [0, 0, 0, 2])


def test_the_paired_differences_against_hand_computed_values():
    shuffled = OTHER[:]
    random.Random(1).shuffle(shuffled)                       # paired by episode, not by position
    c = compare(BASE + rows([True], [1.0], [0], worlds=["only_here.yml"]), shuffled)
    assert (c.episodes, c.unpaired) == (4, 1)
    # SPL differences 0.1, -0.6, 0.7, 0.1: mean 0.075, s^2 = 0.8475 / 3, se = sqrt(s^2 / 4),
    # t(0.975, 3 degrees of freedom) = 3.182446
    se = math.sqrt(0.8475 / 3 / 4)
    assert c.spl.mean == pytest.approx(0.075)
    assert (c.spl.low, c.spl.high) == pytest.approx((0.075 - 3.182446 * se, 0.075 + 3.182446 * se), abs=1e-6)
    assert c.spl.p == pytest.approx(stats.ttest_rel([0.9, 0.0, 0.7, 1.0], [0.8, 0.6, 0.0, 0.9]).pvalue)
    assert (c.spl.baseline, c.spl.other) == pytest.approx((0.575, 0.65))
    # success: one episode reached only by each side: no evidence either way
    assert c.success.mean == 0 and c.success.p == 1.0 and c.success.verdict == "no difference shown"
    assert c.success.baseline == c.success.other == 0.75
    # collisions 1 against 2; one episode more, one fewer: the sign test's p is 1
    assert c.collisions.mean == pytest.approx(0.25) and c.collisions.p == 1.0
    assert c.families == {"open-6": {"episodes": 4, "failures": [1, 1], "spl": [0.575, 0.65]}}


def test_six_episodes_reached_by_the_other_only_are_a_difference():
    base = rows([False] * 6 + [True] * 94, [0.0] * 6 + [0.8] * 94, [0] * 100)
    other = rows([True] * 100, [0.7] * 6 + [0.8] * 94, [0] * 100)
    c = compare(base, other)
    assert c.success.p == pytest.approx(2 * 0.5 ** 6)        # McNemar exact: 6 of 6 discordant pairs
    assert c.success.verdict == "higher" and c.success.mean == pytest.approx(0.06)
    assert "0 reached by the baseline only, 6 by the other only" in c.success.detail
    # the same episodes reversed: lower
    assert compare(other, base).success.verdict == "lower"
    # identical runs: nothing to tell
    same = compare(base, base)
    assert same.spl.p == 1.0 and same.spl.low == same.spl.high == 0 and same.collisions.verdict == "no difference shown"
    table = format_table(c, ("report", "evolved"))
    assert "100 paired episodes" in table and "higher" in table and "report" in table


def test_runs_without_common_episodes_or_with_an_episode_twice_are_refused():
    with pytest.raises(ValueError, match="no episode is on both sides"):
        compare(BASE, rows([True], [1.0], [0], worlds=["elsewhere.yml"]))
    with pytest.raises(ValueError, match="twice"):
        compare(BASE + BASE[:1], OTHER)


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
