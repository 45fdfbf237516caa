"""The harder families (`--family hard`) are built as they say: doors 13-20 cm wide
between two rooms with the robot and the target apart, corridors 1.6-2.2 robot diameters
wide, traps opening toward the robot with the target behind their closed end, the 3 m and
dense arenas' block counts."""
import math

import pytest

from epuck_common.epuck import BODY_RADIUS
from epuck_eval.evaluate import family_names
from epuck_eval.families import BASIC, HARD, generate


def test_all_is_the_nine_basic_families_and_hard_the_rest():
    assert family_names(["all"]) == list(BASIC) and len(BASIC) == 9
    assert family_names(["hard"]) == list(HARD) == ["cul-de-sac", "rooms", "arena-3m", "dense", "narrow"]
    assert family_names(["corridor", "all"])[0] == "corridor" and len(family_names(["corridor", "all"])) == 9


@pytest.mark.parametrize("i", range(6))
def test_rooms_are_joined_by_a_door_and_the_robot_and_target_are_apart(i):
    doc = generate("rooms", 3, i)
    (a, b) = doc["walls"]
    assert a["from"][0] == a["to"][0] == b["from"][0] == b["to"][0]          # one dividing line
    door = b["from"][1] - a["to"][1]
    assert 0.13 <= door + 1e-9 and door <= 0.2 + 1e-9
    x0 = a["from"][0]
    target = next(blk for blk in doc["blocks"] if blk["name"] == "target")
    assert (doc["robot"]["pose"][0] - x0) * (target["pose"][0] - x0) < 0


@pytest.mark.parametrize("i", range(6))
def test_narrow_corridors_are_1_6_to_2_2_diameters_wide(i):
    doc = generate("narrow", 3, i)
    walls = doc["walls"]
    half = len(walls) // 2
    assert half in (2, 3)                                   # one or two bends
    (ax, ay), (bx, by) = walls[0]["from"], walls[0]["to"]   # the first leg, one side and the other
    (cx, cy), _ = walls[half]["from"], walls[half]["to"]
    gap = abs((cx - ax) * (by - ay) - (cy - ay) * (bx - ax)) / math.hypot(bx - ax, by - ay)
    clear = gap - walls[0]["thickness"]
    assert 1.6 * 2 * BODY_RADIUS - 1e-3 <= clear <= 2.2 * 2 * BODY_RADIUS + 1e-3


@pytest.mark.parametrize("i", range(6))
def test_a_cul_de_sac_opens_toward_the_robot_with_the_target_behind_it(i):
    doc = generate("cul-de-sac", 3, i)
    xs = [p[0] for w in doc["walls"] for p in (w["from"], w["to"])]
    target = next(blk for blk in doc["blocks"] if blk["name"] == "target")
    assert doc["robot"]["pose"][0] < min(xs) and target["pose"][0] > max(xs)
    assert len(doc["walls"]) in (2, 3)                     # a V or a U


def test_the_big_and_dense_arenas_have_their_blocks():
    assert doc_blocks("arena-3m") >= 21 and doc_blocks("dense") >= 17     # the others and the target
    assert generate("arena-3m", 3, 0)["arena"]["width"] == 3.0


def doc_blocks(family: str) -> int:
    return min(len(generate(family, 3, i)["blocks"]) for i in range(3))
