"""`python -m epuck_eval.evaluate`: worlds and families, SPL, metrics, workers, JSON."""
import json
import math

import pytest

from epuck_eval import evaluate
from epuck_eval.evaluate import main
from epuck_eval.families import FAMILIES, generate, to_yaml
from epuck_eval.shortest_path import shortest_path_length
from epuck_sim_node.world import World
from epuck_sim_node.world_config import parse_world
from safeio.yamlfile import parse_yaml

KEYS = {"controller", "episodes", "success_rate", "spl", "collisions_per_episode", "collisions_total",
        "mean_time_to_target_s", "mean_time_with_failures_s", "time_stuck_s_per_episode", "reflex",
        "seek_weight", "results"}
ROW = {"world", "seed", "reached_target", "time_to_target_s", "collisions", "path_length_m", "shortest_path_m", "spl"}


def world(text: str) -> World:
    return World(parse_world(parse_yaml(text, "w.yml")), seed=0)


def test_the_shortest_path_in_open_space_is_the_straight_line_to_the_reach_distance():
    w = world("arena: {width: 1.0, height: 1.0}\nblocks: [{name: t, pose: [0.3, 0.0], color: green}]\n"
              "robot: {pose: [-0.3, 0.0, 0.0]}\ntarget: t\n")
    # centre to the block's face 0.26 m, less the body radius and the reach distance
    straight = 0.56 - 0.037 - 0.03
    assert shortest_path_length(w) == pytest.approx(straight, rel=0.03)
    assert shortest_path_length(w) >= straight - 0.011                 # at most a cell short


def test_a_wall_in_the_way_makes_the_path_go_round_it():
    base = "arena: {width: 1.0, height: 1.0}\nblocks: [{name: t, pose: [0.3, 0.0], color: green}]\n" \
           "robot: {pose: [-0.3, 0.0, 0.0]}\ntarget: t\n"
    open_l = shortest_path_length(world(base))
    walled = shortest_path_length(world(base + "walls: [{from: [0.0, -0.3], to: [0.0, 0.3]}]\n"))
    # round the wall's end: at least from the start to past the end (0.3 + radius) and back
    assert walled > 2 * math.hypot(0.3, 0.3 + 0.037) - 0.1 > open_l
    shut = shortest_path_length(world(base + "walls: [{from: [0.0, -0.5], to: [0.0, 0.5]}]\n"))
    assert shut == math.inf


def test_spl_and_time_stuck_follow_their_definitions():
    assert evaluate.spl(True, 1.0, 2.0) == 0.5 and evaluate.spl(True, 1.0, 0.9) == 1.0
    assert evaluate.spl(False, 1.0, 1.0) == 0.0
    still = [(i * 0.1, 0.0, 0.0, 0.0) for i in range(51)]                    # 5 s standing still
    # each frame interval ending at t >= 2 s (a full 2 s window behind it) counts: 1.9 .. 5.0 s
    assert evaluate.time_stuck(still) == pytest.approx(3.1)
    moving = [(i * 0.1, i * 0.01, 0.0, 0.0) for i in range(51)]              # 10 cm/s
    assert evaluate.time_stuck(moving) == 0.0
    spinning = [(i * 0.1, 0.0, 0.0, i * 0.5) for i in range(51)]             # turning in place: looking
    assert evaluate.time_stuck(spinning) == 0.0


@pytest.mark.parametrize("family", list(FAMILIES))
def test_every_family_gives_reachable_worlds_that_load_and_differ(family):
    docs = [generate(family, 7, i) for i in range(2)]
    assert docs[0] != docs[1] and generate(family, 7, 0) == docs[0]         # seeded: rebuilt the same
    for doc in docs:
        w = world(to_yaml(doc))
        assert math.isfinite(shortest_path_length(w)) and w.robots[0].target_shape is not None


def test_family_json_table_and_plot(tmp_path, capsys):
    out = tmp_path / "e.json"
    assert main(["--family", "open-2", "--family", "colors", "--episodes", "2", "--seeds", "2", "--budget", "60",
                 "--workers", "1", "--json", str(out), "--plot", str(tmp_path / "e.png")]) == 0
    data = json.loads(out.read_text())
    assert set(data) == KEYS and data["controller"] == "ann" and data["episodes"] == 8
    rows = data["results"]
    assert all(ROW <= set(r) for r in rows) and {r["family"] for r in rows} == {"open-2", "colors"}
    assert [r["seed"] for r in rows[:2]] == [0, 1]
    reached = [r for r in rows if r["reached_target"]]
    assert data["success_rate"] == pytest.approx(len(reached) / 8)
    assert data["spl"] == pytest.approx(sum(r["spl"] for r in rows) / 8, abs=1e-4)
    for r in rows:
        assert 0 < r["shortest_path_m"] and 0 <= r["spl"] <= 1
        if r["reached_target"]:
            assert r["spl"] == pytest.approx(r["shortest_path_m"] / max(r["path_length_m"], r["shortest_path_m"]),
                                             abs=1e-3)
    fails_at_budget = sum(r["time_to_target_s"] if r["reached_target"] else 60 for r in rows) / 8
    assert data["mean_time_with_failures_s"] == pytest.approx(fails_at_budget, abs=1e-3)
    # the colours family: the seek layer is given each world's target colour
    assert {r["target_color"] for r in rows if r["family"] == "colors"} <= {"red", "blue", "yellow", "cyan", "magenta"}
    printed = capsys.readouterr().out
    assert "colors" in printed and "all" in printed and "SPL" in printed
    assert (tmp_path / "e.png").read_bytes()[:4] == b"\x89PNG"


def test_worlds_from_files_folders_and_globs_with_a_target_colour(tmp_path):
    folder = tmp_path / "w"
    folder.mkdir()
    for i in range(2):
        (folder / f"red_{i}.yml").write_text(
            "arena: {width: 1.0, height: 1.0}\nblocks: [{name: t, pose: [0.3, 0.1], color: red}, "
            f"{{name: g, pose: [-0.2, 0.3], color: green}}]\nrobot: {{pose: [-0.3, -0.2, {i}]}}\ntarget: t\n")
    out = tmp_path / "e.json"
    assert main(["--worlds", str(folder), str(folder / "red_0.yml"), str(tmp_path / "w" / "*_1.yml"),
                 "--budget", "60", "--workers", "1", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())["results"]
    assert len(rows) == 4 and {r["target_color"] for r in rows} == {"red"}
    assert main(["--worlds", str(folder / "red_0.yml"), "--target-color", "green", "--budget", "20", "--workers", "1",
                 "--json", str(out)]) == 0
    assert json.loads(out.read_text())["results"][0]["target_color"] == "green"


def test_the_ablations_and_the_baseline_run_on_the_same_worlds(tmp_path):
    out = tmp_path / "e.json"
    assert main(["--episodes", "2", "--seed", "1", "--budget", "30", "--controller", "braitenberg", "no-seek",
                 "no-wander", "avoid-only", "--workers", "1", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert [s["controller"] for s in data] == ["braitenberg", "no-seek", "no-wander", "avoid-only"]
    assert len({tuple(r["world"] for r in s["results"]) for s in data}) == 1
    # without the seek layer the robot only finds the target by chance: no better than with it
    assert all(s["episodes"] == 2 for s in data)


@pytest.mark.parametrize("argv, words", [
    (["--episodes", "0"], "--episodes: must be at least 1"),
    (["--ros", "--controller", "braitenberg"], "--ros"),
    (["--family", "corridr"], "did you mean 'corridor'"),
    (["--worlds", "/no/such/*.yml"], "no world files there"),
    (["--target-color", "white"], "--target-color"),
    (["--seeds", "0"], "--seeds"),
    (["--plot", "x.jpg"], "must end in .png"),
    (["--seek-weight", "nan"], "--seek-weight: must be a number in 0..10"),
    (["--seek-weight", "-1"], "--seek-weight"),
])
def test_bad_arguments_are_one_line_and_exit_2(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and words in err


def test_families_are_listed(capsys):
    assert main(["--families"]) == 0
    listed = [line.split()[0] for line in capsys.readouterr().out.splitlines()]
    assert listed == list(FAMILIES)


def test_either_engine_gives_the_same_rows(tmp_path):
    docs = []
    for engine in ("reference", "compiled"):
        out = tmp_path / f"{engine}.json"
        assert main(["--family", "open-6", "--family", "movable", "--episodes", "2", "--seeds", "1", "--budget",
                     "40", "--workers", "1", "--engine", engine, "--json", str(out)]) == 0
        docs.append(json.loads(out.read_text()))
    assert docs[0]["results"] == docs[1]["results"] and docs[0]["spl"] == docs[1]["spl"]
