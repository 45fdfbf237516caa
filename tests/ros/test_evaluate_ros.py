"""`python -m epuck_eval.evaluate`: worlds and families, SPL, metrics, workers, JSON."""
import json


from epuck_eval.evaluate import main
from epuck_sim_node.world import World
from epuck_sim_node.world_config import parse_world
from safeio.yamlfile import parse_yaml


def world(text: str) -> World:
    return World(parse_world(parse_yaml(text, "w.yml")), seed=0)


def test_ros_path_gives_the_fast_paths_results(tmp_path, capsys):
    # three episodes: one after another on one rclpy context, each with its own nodes
    fast, ros = tmp_path / "fast.json", tmp_path / "ros.json"
    assert main(["--episodes", "3", "--seed", "2", "--budget", "25", "--json", str(fast)]) == 0
    assert main(["--episodes", "3", "--seed", "2", "--budget", "25", "--json", str(ros), "--ros"]) == 0
    assert json.loads(fast.read_text()) == json.loads(ros.read_text())
    assert json.loads(fast.read_text())["episodes"] == 3


def test_ros_path_gives_the_fast_paths_results_with_the_reflex_and_its_memory(tmp_path, capsys):
    # a cluttered arena where the report's rule drives into a block within 15 s and the
    # reflex turns away (its caution from remembered points, moved by the odom topic)
    fast, ros, plain = tmp_path / "fast.json", tmp_path / "ros.json", tmp_path / "plain.json"
    world = ["--family", "open-10", "--episodes", "1", "--seed", "3", "--budget", "15"]
    assert main([*world, "--no-reflex", "--seek-weight", "0.1", "--json", str(plain)]) == 0
    assert main([*world, "--json", str(fast)]) == 0                    # the reflex is on by default
    assert main([*world, "--reflex", "--json", str(ros), "--ros"]) == 0
    assert json.loads(fast.read_text()) == json.loads(ros.read_text())
    assert json.loads(fast.read_text())["reflex"] is True
    assert json.loads(plain.read_text())["collisions_total"] > 0 == json.loads(fast.read_text())["collisions_total"]


def test_the_seek_weight_reaches_the_arbiter_on_both_paths(tmp_path, capsys):
    world = ["--family", "open-2", "--episodes", "1", "--seed", "3", "--budget", "20"]
    runs = {}
    for name, extra in (("report", ["--seek-weight", "0.1"]), ("fast", []), ("ros", ["--ros"])):
        assert main([*world, *extra, "--json", str(tmp_path / name)]) == 0
        runs[name] = json.loads((tmp_path / name).read_text())
    assert runs["fast"] == runs["ros"] and runs["fast"]["seek_weight"] == 0.6       # the default
    assert runs["report"]["seek_weight"] == 0.1 and runs["report"]["reflex"] is True
    # the target in view pulls harder: another path
    assert runs["fast"]["results"][0]["path_length_m"] != runs["report"]["results"][0]["path_length_m"]
