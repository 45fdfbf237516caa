"""epuck_eval.compare: two evaluate runs compared episode by episode (no ROS)."""
import math
import random

import pytest
from scipy import stats

from epuck_eval.compare import compare, format_table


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
