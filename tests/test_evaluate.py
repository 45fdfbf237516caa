"""`python -m epuck_bringup.evaluate`: tables, JSON, both controllers, both paths."""
import json

from epuck_bringup.evaluate import main

KEYS = {"episodes", "success_rate", "mean_time_to_target_s", "collisions_total", "controller"}


def test_evaluation_json_and_table(tmp_path, capsys):
    out = tmp_path / "ann.json"
    assert main(["--episodes", "3", "--seed", "1", "--budget", "60", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    data = json.loads(out.read_text())
    assert set(data) == KEYS and data["controller"] == "ann" and len(data["episodes"]) == 3
    reached = [e for e in data["episodes"] if e["reached_target"]]
    assert data["success_rate"] == len(reached) / 3
    assert data["collisions_total"] == sum(e["collisions"] for e in data["episodes"])
    if reached:
        assert abs(data["mean_time_to_target_s"] - sum(e["time_to_target_s"] for e in reached) / len(reached)) < 1e-9
    assert [e["seed"] for e in data["episodes"]] == [10_000, 10_001, 10_002]
    assert "ann: success" in printed and "per episode" in printed


def test_braitenberg_baseline_runs_on_the_same_worlds(tmp_path, capsys):
    out = tmp_path / "b.json"
    assert main(["--episodes", "2", "--seed", "1", "--budget", "30", "--controller", "braitenberg",
                 "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["controller"] == "braitenberg" and len(data["episodes"]) == 2


def test_ros_path_gives_the_fast_paths_results(tmp_path, capsys):
    fast, ros = tmp_path / "fast.json", tmp_path / "ros.json"
    assert main(["--episodes", "1", "--seed", "2", "--budget", "25", "--json", str(fast)]) == 0
    assert main(["--episodes", "1", "--seed", "2", "--budget", "25", "--json", str(ros), "--ros"]) == 0
    a, b = json.loads(fast.read_text()), json.loads(ros.read_text())
    for e in a["episodes"] + b["episodes"]:
        e.pop("wall_time_s")
    assert a == b


def test_bad_arguments(capsys):
    assert main(["--episodes", "0"]) == 2
    assert main(["--ros", "--controller", "braitenberg"]) == 2
    assert capsys.readouterr().err.count("error: ") == 2
