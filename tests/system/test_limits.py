"""Bad input of every kind, refused quickly and cheaply: one line naming the file and the
field, exit code 2, within a couple of seconds and a few hundred MB, nothing written.

Table-driven, one table per class of fault; each row is a file (or arguments) written
here and what the one line must say.
"""
from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import pytest
import yaml

sys.path.insert(0, str(Path(__file__).parent))
from bounded import run  # noqa: E402
from paths import ROOT, package_dir

NETWORK = (package_dir("ann_core") / "networks" / "avoidance.net.yml").read_text()
SCRIPT = (package_dir("ann_core") / "scripts" / "avoidance.yml").read_text()
CASE = (package_dir("ann_core") / "cases" / "learn_xor.yml").read_text()
WORLD = (package_dir("epuck_sim_node") / "worlds" / "default.yml").read_text()
SECONDS, MEGABYTES = 3.0, 400          # what refusing any input may cost, start-up included


def refused(r, *words: str) -> None:
    """Exit 2, exactly one line on stderr, no traceback, the words in the line, and quick."""
    assert r.code == 2, (r.code, r.err[-2000:])
    assert len(r.lines) == 1 and r.lines[0].startswith("error: "), r.err[-2000:]
    assert "Traceback" not in r.err
    for w in words:
        assert w in r.lines[0], (w, r.lines[0])
    assert r.wall_s < SECONDS + 3 and r.peak_mb < MEGABYTES, (r.wall_s, r.peak_mb)


# ---- 1. YAML resource bombs, in every kind of file ---------------------------------------
def alias_bomb(levels: int = 9) -> str:
    text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n"
    for i in range(1, levels + 1):
        text += f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]\n"
    return text


BOMBS = {
    "alias bomb": (alias_bomb(), "aliases are expanded"),
    "many aliases": ("a: &a 1\nb: [" + ", ".join(["*a"] * 5000) + "]\n", "aliases"),
    "deep nesting": ("a: " + "[" * 3000 + "]" * 3000 + "\n", "nest"),
    "nesting past the limit": ("a: " + "[" * 100 + "]" * 100 + "\n", "nested more than 64"),
    "deep mappings": ("".join("  " * i + f"k{i}:\n" for i in range(200)) + "  " * 200 + "v: 1\n", "nested"),
    "self alias": ("a: &a [1, *a]\n", "refers to a node that contains it"),
    "huge file": ("# " + "x" * (5 * 1024 * 1024) + "\n", "MiB"),
}


@pytest.mark.parametrize("bomb", BOMBS)
def test_bombs_in_every_file_kind_are_refused_quickly(bomb, tmp_path):
    text, words = BOMBS[bomb]
    f = tmp_path / "bomb.yml"
    f.write_text(text)
    for argv in (["-m", "ann_core", "check", f], ["-m", "ann_core", "show", f],
                 ["-m", "ann_core", "train", f, "-o", tmp_path / "out.net.yml"]):
        refused(run(*argv), "bomb.yml", words)
    refused(run("-c", f"from epuck_sim_node.world_config import load_world; from safeio.errors import InputError\n"
                      f"try:\n    load_world({str(f)!r})\nexcept InputError as e:\n"
                      f"    import sys; print(f'error: {{e}}', file=sys.stderr); sys.exit(2)"), words)
    assert not (tmp_path / "out.net.yml").exists()


def test_a_bomb_as_a_nodes_network_stops_it_quickly(tmp_path):
    f = tmp_path / "bomb.net.yml"
    f.write_text(alias_bomb())
    refused(run("-m", "avoid_node", "--ros-args", "-p", f"network:={f}"), "bomb.net.yml", "aliases")


def test_a_bomb_as_the_world_stops_the_launcher_and_the_simulator(tmp_path):
    f = tmp_path / "bomb.yml"
    f.write_text(alias_bomb())
    refused(run("-m", "epuck_bringup", "--world", f), "bomb.yml")
    refused(run("-m", "epuck_sim_node", "--ros-args", "-p", f"world:={f}"), "bomb.yml")


# ---- 2. network files checked section by section ------------------------------------------
def net_with(old: str, new: str) -> str:
    assert old in NETWORK
    return NETWORK.replace(old, new, 1)


NETWORK_SECTIONS = [
    ("links as a list", lambda: re.sub(r"^links:\n", "links:\n  - 1\nx_links:\n", NETWORK, flags=re.M), "links"),
    ("meta as a list", lambda: net_with("meta: {case:", "meta: [1, 2]\nx_meta: {case:"), "meta"),
    ("layers as a list", lambda: NETWORK.replace("layers:\n", "layers: [1]\nx_layers:\n", 1), "layers"),
    ("weights as a number", lambda: re.sub(r"    weights:\n(    - .*\n|      .*\n)+", "    weights: 3\n", NETWORK, count=1),
     "weights"),
    ("a layer as a list", lambda: net_with("  hidden: {size: 6,", "  hidden: [6]\n  x_hidden: {size: 6,"), "hidden"),
    ("a negative seed", lambda: net_with("script: avoidance, seed: 0,", "script: avoidance, seed: -1,"), "meta.seed"),
    ("a seed as text", lambda: net_with("script: avoidance, seed: 0,", "script: avoidance, seed: one,"), "meta.seed"),
]


@pytest.mark.parametrize("name,make,field", NETWORK_SECTIONS, ids=[r[0] for r in NETWORK_SECTIONS])
def test_network_file_sections_of_the_wrong_type(name, make, field, tmp_path):
    f = tmp_path / "bad.net.yml"
    f.write_text(make())
    for argv in (["-m", "ann_core", "show", f], ["-m", "ann_core", "check", f],
                 ["-m", "ann_core", "test", package_dir("ann_core") / "cases" / "avoidance.yml", "--net", f]):
        refused(run(*argv), "bad.net.yml", field)
    refused(run("-m", "avoid_node", "--ros-args", "-p", f"network:={f}"), "bad.net.yml")
    refused(run("-m", "seek_node", "--ros-args", "-p", f"network:={f}"), "bad.net.yml")


@pytest.mark.parametrize("node", ["epuck_sim_node", "avoid_node", "seek_node", "wander_node", "arbiter_node"])
def test_rclpys_own_parameter_of_the_wrong_type_is_one_line(node):
    # use_sim_time is declared by rclpy's Node itself, before any of the node's parameters
    refused(run("-m", node, "--ros-args", "-p", "use_sim_time:=7"), f"{node} parameters: use_sim_time:", "BOOL")


# ---- 3. upper bounds --------------------------------------------------------------------
BOUNDS = [
    ("a huge layer", "script", ("size: 6\n    activation_function: logistic", "size: 1000000000000\n    activation_function: logistic"),
     "layers.hidden.size", "at most"),
    ("endless settling", "script", ("size: 6\n    activation_function: logistic",
                                    "size: 6\n    max_settling_rounds: 1000000000000\n    activation_function: logistic"),
     "max_settling_rounds", "at most"),
    ("overflowing weights", "script", ("    weights:\n      - 0.3\n      - 0.7\n  hidden_output", "    weights:\n      - -1.0e+308\n      - 1.0e+308\n  hidden_output"),
     "links.input_hidden.weights.0", "within"),
    ("a huge integer weight", "script", ("    weights:\n      - 0.3\n      - 0.7\n  hidden_output", "    weights:\n      - 0\n      - " + "9" * 400 + "\n  hidden_output"),
     "links.input_hidden.weights.1", "huge"),
    ("endless epochs", "case", ("epochs: 3000", "epochs: 1000000000000"), "tasks.0.epochs", "training steps"),
    ("a probability above 1", "script", ("    connection_type: full\n    display: true\n    weights:\n      - 0.3",
                                         "    connection_type: stochastic\n    connection_probability: 1.5\n    display: true\n    weights:\n      - 0.3"),
     "connection_probability", "between 0 and 1"),
    ("a layer twice in the order", "script", ("  - output", "  - output\n  - hidden"), "order.3", "twice"),
]


def script_with(old: str, new: str) -> str:
    assert old in SCRIPT, old
    return SCRIPT.replace(old, new, 1)


@pytest.mark.parametrize("name,kind,change,field,words", BOUNDS, ids=[b[0] for b in BOUNDS])
def test_sizes_counts_and_magnitudes_are_bounded(name, kind, change, field, words, tmp_path):
    (tmp_path / "scripts").mkdir()
    (tmp_path / "cases").mkdir()
    script = script_with(*change) if kind == "script" else SCRIPT
    (tmp_path / "scripts" / "avoidance.yml").write_text(script)
    case = (package_dir("ann_core") / "cases" / "avoidance.yml").read_text()
    case = case.replace(*change, 1) if kind == "case" else case
    assert kind != "case" or change[1] in case
    f = tmp_path / "cases" / "avoidance.yml"
    f.write_text(case)
    r = run("-m", "ann_core", "train", f, "-o", tmp_path / "out.net.yml")
    refused(r, field, words)
    assert not (tmp_path / "out.net.yml").exists()


def test_weights_too_large_in_a_network_file_stop_the_node(tmp_path):
    f = tmp_path / "big.net.yml"
    f.write_text(re.sub(r"(?<=[\[ ,])-?\d\.\d+(e-?\d+)?(?=[,\]])", "1.0e+308", NETWORK))
    refused(run("-m", "avoid_node", "--ros-args", "-p", f"network:={f}"), "big.net.yml", "within")
    refused(run("-m", "ann_core", "show", f), "big.net.yml", "within")


def test_a_link_with_too_many_arcs(tmp_path):
    f = tmp_path / "s.yml"
    f.write_text("layers:\n  a: {size: 1001}\n  b: {size: 1000}\nlinks:\n  ab: {pre: a, post: b}\norder: [a, b]\n")
    refused(run("-m", "ann_core", "check", f), "links.ab", "arcs")


def test_a_network_that_would_settle_for_ever_is_refused(tmp_path):
    f = tmp_path / "s.yml"
    f.write_text("layers:\n  input: {size: 6}\n  hidden: {size: 1000, max_settling_rounds: 10000, "
                 "quiescence_threshold: 0.0}\n  output: {size: 2}\nlinks:\n  ih: {pre: input, post: hidden}\n"
                 "  hh: {pre: hidden, post: hidden}\n  ho: {pre: hidden, post: output}\norder: [input, hidden, output]\n")
    refused(run("-m", "ann_core", "check", f), "s.yml", "multiply-adds")


def test_a_training_task_that_would_run_for_hours_is_refused(tmp_path):
    (tmp_path / "big.yml").write_text("layers:\n  input: {size: 2}\n  hidden: {size: 1000}\n  output: {size: 1000}\n"
                                      "links:\n  a: {pre: input, post: hidden}\n  b: {pre: hidden, post: output}\n"
                                      "order: [input, hidden, output]\n")
    row = " ".join(["0"] * 1000)
    (tmp_path / "c.yml").write_text(f"script: big\ntasks:\n  - mode: training-backpropagation\n    epochs: 100000\n"
                                    f"    input: ['0 0', '1 1']\n    output: ['{row}', '{row}']\n")
    refused(run("-m", "ann_core", "train", tmp_path / "c.yml", "-o", tmp_path / "o.net.yml"), "tasks.0.epochs",
            "multiply-adds")


def test_custom_arcs_outside_the_layers(tmp_path):
    text = SCRIPT.replace("    connection_type: full\n    display: true\n    weights:\n      - 0.3\n      - 0.7\n  hidden_output",
                          "    connection_type: custom\n    arcs: [[0, 0, 1.0], [9, 0, 1.0]]\n  hidden_output", 1)
    assert "custom" in text
    f = tmp_path / "s.yml"
    f.write_text(text)
    refused(run("-m", "ann_core", "check", f), "links.input_hidden.arcs.1.0", "outside")


# ---- 4. a case's script reference ---------------------------------------------------------
@pytest.mark.parametrize("ref", ["../../../../etc/passwd", "/etc/passwd", "sub/dir", "..", ".hidden"])
def test_a_script_reference_is_a_name_not_a_path(ref, tmp_path):
    f = tmp_path / "c.yml"
    f.write_text(CASE.replace("script: learn_xor", f"script: '{ref}'"))
    r = run("-m", "ann_core", "check", f)
    refused(r, "c.yml:", "script:", "not a path")
    assert "passwd:" not in r.err


# ---- 5. world files ---------------------------------------------------------------------
WORLDS = [
    ("robot in a block", ("robot: {pose: [-0.32, -0.32, 0.0]}", "robot: {pose: [0.30, 0.28, 0.0]}"),
     "robot.pose", "overlaps block 'green'"),
    ("robot outside", ("robot: {pose: [-0.32, -0.32, 0.0]}", "robot: {pose: [3.0, 0.0, 0.0]}"),
     "robot.pose", "inside the arena"),
    ("robot in a wall", ("robot: {pose: [-0.32, -0.32, 0.0]}",
                         "robot: {pose: [0.0, -0.3, 0.0]}\nwalls:\n  - {from: [0.0, -0.5], to: [0.0, 0.0]}"),
     "robot.pose", "overlaps wall 0"),
    ("zero-length wall", ("target: green", "target: green\nwalls:\n  - {from: [0.1, 0.1], to: [0.1, 0.1]}"),
     "walls.0.to", "no length"),
    ("a 1e9 m arena", ("width: 1.0, height: 1.0", "width: 1.0e+9, height: 1.0"), "arena.width", "at most"),
    ("too many random blocks", ("target: green", "target: green\nrandom: {blocks: 1000000}"),
     "random.blocks", "at most"),
    ("too many blocks to place", ("width: 1.0, height: 1.0", "width: 0.4, height: 0.4"),
     "", "outside"),
    ("a white target", ("size: [0.08, 0.08], color: green}", "size: [0.08, 0.08], color: [1, 1, 1]}"),
     "target", "cannot seek"),
]


@pytest.mark.parametrize("name,change,field,words", WORLDS, ids=[w[0] for w in WORLDS])
def test_bad_worlds(name, change, field, words, tmp_path):
    assert change[0] in WORLD
    f = tmp_path / "w.yml"
    f.write_text(WORLD.replace(*change, 1))
    refused(run("-m", "epuck_bringup", "--world", f), "w.yml", field, words)


def test_a_target_the_seek_layer_cannot_seek_is_refused_by_the_evaluation_unless_another_is_given(tmp_path):
    f = tmp_path / "w.yml"
    f.write_text(WORLD.replace("size: [0.08, 0.08], color: green}", "size: [0.08, 0.08], color: [0.5, 0.5, 0.5]}", 1))
    refused(run("-m", "epuck_eval.evaluate", "--worlds", f, "--budget", "1"), "w.yml", "target", "0.5,0.5,0.5")
    r = run("-m", "epuck_eval.evaluate", "--worlds", f, "--budget", "1", "--target-color", "red")
    assert r.code == 0, r.err[-2000:]


def test_thirty_thousand_blocks_are_refused_at_once(tmp_path):
    blocks = "".join(f"  - {{name: b{i}, pose: [0.0, 0.0]}}\n" for i in range(30_000))
    f = tmp_path / "w.yml"
    f.write_text(WORLD.split("blocks:")[0] + "blocks:\n" + blocks + "robot: {pose: [-0.32, -0.32, 0.0]}\n")
    refused(run("-m", "epuck_bringup", "--world", f), "w.yml", "values")


def test_random_placement_that_cannot_fit_is_refused_quickly(tmp_path):
    f = tmp_path / "w.yml"
    f.write_text("arena: {width: 0.5, height: 0.5}\ntarget: green\nrandom: {blocks: 400}\n")
    refused(run("-m", "epuck_bringup", "--world", f), "w.yml", "random.blocks")


def test_the_top_down_picture_is_bounded_whatever_the_arena():
    from epuck_sim_node import topdown
    from epuck_sim_node.world import World
    from epuck_sim_node.world_config import parse_world
    from safeio.yamlfile import parse_yaml
    cfg = parse_world(parse_yaml("arena: {width: 20.0, height: 20.0}\nrobot: {pose: [0, 0, 0]}\n", "w.yml"))
    pic = topdown.render(World(cfg), px_per_m=400)
    assert max(pic.shape[:2]) <= topdown.MAX_SIDE_PX


# ---- 6. launcher arguments ----------------------------------------------------------------
LAUNCHER = [
    (["--rtf", "-1"], "--rtf"), (["--rtf", "nan"], "--rtf"), (["--rtf", "inf"], "--rtf"), (["--rtf", "1e-9"], "--rtf"),
    (["--duration", "nan"], "--duration"), (["--duration", "0"], "--duration"),
    (["--seed", "-1"], "--seed"), (["--namespace", "bad name!"], "--namespace"),
    (["--namespace", "/9lives"], "--namespace"), (["--world", "no/such/file.yml"], "no such file"),
]


@pytest.mark.parametrize("argv,words", LAUNCHER, ids=[" ".join(a) for a, _ in LAUNCHER])
def test_launcher_arguments_are_checked_before_anything_starts(argv, words):
    r = run("-m", "epuck_bringup", *argv)
    refused(r, words)
    assert "started" not in r.out


def test_launcher_report_that_is_a_file_or_unwritable(tmp_path):
    f = tmp_path / "a_file"
    f.write_text("x")
    refused(run("-m", "epuck_bringup", "--report", f), "--report", "is a file")
    refused(run("-m", "epuck_bringup", "--report", f / "sub"), "--report")


@pytest.mark.parametrize("argv, option", [
    (["-m", "epuck_bringup", "--report", "/proc/no_such/report"], "--report"),
    (["-m", "epuck_bringup", "--record", "/proc/no_such/bag"], "--record"),
    (["-m", "epuck_tools.record", "/proc/no_such/bag"], "bag"),
])
def test_an_output_folder_that_cannot_be_made_is_refused_before_anything_starts(argv, option):
    """/proc takes no files, though os.access says it does to root: the folder is tried."""
    refused(run(*argv), option, "cannot write in /proc")


@pytest.mark.parametrize("name", ["123", "my world #1.yml", "it's.yml", "true"])
def test_any_world_file_name_works(name, tmp_path):
    f = tmp_path / name
    f.write_text(WORLD)
    r = run("-m", "epuck_bringup", "--world", f, "--rtf", "0", "--duration", "1", timeout=60)
    assert r.code == 0, r.out[-3000:]
    assert "restarting" not in r.out and "Traceback" not in r.out + r.err
    assert "1 s of sim time done" in r.out


def test_a_node_stopping_on_bad_input_stops_the_launcher_with_its_line():
    from epuck_bringup.launcher import after_exit
    assert after_exit(2, 0, respawn=True) == ("bad input", 0.0)
    assert after_exit(-9, 0, respawn=True) == ("restart", 0.5)
    assert after_exit(1, 3, respawn=True) == ("restart", 4.0)           # backing off
    assert after_exit(1, 5, respawn=True)[0] == "give up"
    assert after_exit(-9, 0, respawn=False)[0] == "leave"
    r = run("-m", "epuck_bringup", "--duration", "3", env={"EPUCK_EXECUTOR": "bogus"})
    refused(r, "EPUCK_EXECUTOR")


# ---- 7. node parameters -------------------------------------------------------------------
BAD_PARAMS = [
    ("epuck_sim_node", "seed:=-1", "seed"), ("epuck_sim_node", "control_period:=-0.1", "control_period"),
    ("epuck_sim_node", "real_time_factor:=.nan", "real_time_factor"), ("epuck_sim_node", "seed:=abc", "seed"),
    ("epuck_sim_node", "real_time_factor:=0.000001", "real_time_factor"),
    ("avoid_node", "threshold:=.nan", "threshold"), ("avoid_node", "threshold:=-5", "threshold"),
    ("arbiter_node", "max_wheel_speed:=.nan", "max_wheel_speed"),
    ("arbiter_node", "max_wheel_speed:=100", "max_wheel_speed"), ("arbiter_node", "avoid_timeout:=0", "avoid_timeout"),
    ("seek_node", "threshold:=.inf", "threshold"), ("seek_node", "target_color:=white", "target_color"),
]


@pytest.mark.parametrize("node,param,name", BAD_PARAMS, ids=[f"{n} {p}" for n, p, _ in BAD_PARAMS])
def test_bad_parameters_stop_the_node_with_one_line(node, param, name):
    refused(run("-m", node, "--ros-args", "-p", param), "parameters", f"{name}:")


def test_integers_are_taken_where_floats_are_expected(add_node):
    from rclpy.parameter import Parameter

    from arbiter_node.arbiter_node import ArbiterNode
    from avoid_node.avoid_node import AvoidNode
    from epuck_sim_node.sim_node import EpuckSimNode
    avoid = add_node(AvoidNode, parameter_overrides=[Parameter("threshold", value=120)])
    assert avoid.layer.threshold == 120.0 and isinstance(avoid.layer.threshold, float)
    add_node(ArbiterNode, parameter_overrides=[Parameter("seek_weight", value=1)])
    sim = add_node(EpuckSimNode, parameter_overrides=[Parameter("real_time_factor", value=0),
                                                      Parameter("free_run", value=True)])
    assert sim.rtf == 0.0


def test_run_time_changes_take_effect_or_are_refused_with_a_reason(add_node):
    from rclpy.parameter import Parameter

    from arbiter_node.arbiter_node import ArbiterNode
    from epuck_sim_node.sim_node import EpuckSimNode
    sim = add_node(EpuckSimNode, parameter_overrides=[Parameter("real_time_factor", value=0.0),
                                                      Parameter("free_run", value=True)])
    [ok] = sim.set_parameters([Parameter("seed", value=7)])
    assert ok.successful and sim.seed == 7
    [bad] = sim.set_parameters([Parameter("seed", value=-3)])
    assert not bad.successful and "seed" in bad.reason and sim.seed == 7
    for name, value in (("real_time_factor", 2.0), ("control_period", 0.032)):
        [r] = sim.set_parameters([Parameter(name, value=value)])
        assert not r.successful and "restart the node" in r.reason
    arb = add_node(ArbiterNode)
    [r] = arb.set_parameters([Parameter("seek_weight", value=0.5)])
    assert r.successful and arb.arbiter.config.fusion.seek_weight == 0.5           # a weight: live
    [r] = arb.set_parameters([Parameter("wander_layer", value=False)])
    assert not r.successful and "read at start" in r.reason                        # the topics: not
    assert arb.get_parameter("wander_layer").value is True and arb.arbiter.config.wander


# ---- 9. the ann_core command line -----------------------------------------------------------
XOR = package_dir("ann_core") / "cases" / "learn_xor.yml"
CLI = [
    (["train", XOR, "--seed", "-1"], "--seed"),
    (["train", XOR, "--restarts", "-2"], "--restarts"),
    (["train", XOR, "-o", ""], "-o", "empty"),
    (["train", XOR, "-o", "{tmp}"], "-o", "folder"),
    (["train", XOR, "-o", "/proc/nope/x.net.yml"], "-o"),
    (["train", XOR, "--plot", "{tmp}/curve.txt"], "--plot", ".png"),
    (["show", package_dir("ann_core") / "networks" / "learn_xor.net.yml", "--png", "{tmp}/out.txt"], "--png", ".png"),
    (["show", package_dir("ann_core") / "networks" / "learn_xor.net.yml", "--png", "{tmp}"], "--png", "folder"),
    (["show", package_dir("ann_core") / "networks" / "avoidance.net.yml", "--input", "1 0 0"], "--input", "6"),
]


@pytest.mark.parametrize("argv,words", [(c[0], c[1:]) for c in CLI],
                         ids=[" ".join(map(str, c[0][:1] + c[0][2:])) for c in CLI])
def test_cli_outputs_and_arguments_are_checked_before_the_work(argv, words, tmp_path):
    argv = [str(a).replace("{tmp}", str(tmp_path)) for a in argv]
    r = run("-m", "ann_core", *argv, cwd=tmp_path)
    refused(r, *words)
    assert r.out == ""                         # nothing printed, nothing trained, before the error
    assert not list(tmp_path.rglob("*.net.yml")) and not list(tmp_path.rglob("*.png"))


# ---- 10. first steps ---------------------------------------------------------------------
def test_the_first_xor_run_a_newcomer_tries_succeeds(tmp_path):
    r = run("-m", "ann_core", "train", XOR, "-q", cwd=tmp_path, timeout=120)
    assert r.code == 0, r.out + r.err
    assert "restarting from seed 1" in r.out and "PASS" in r.out
    assert (tmp_path / "networks" / "learn_xor.net.yml").is_file()


def test_nodes_started_by_hand_meet_the_launcher_in_one_domain(monkeypatch):
    from epuck_common import node_main, ros_env
    monkeypatch.delenv("ROS_DOMAIN_ID", raising=False)
    ros_env.keep_dds_local(ros_env.DEFAULT_DOMAIN)
    import os
    assert os.environ["ROS_DOMAIN_ID"] == "42" and os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert node_main.DEFAULT_DOMAIN == ros_env.DEFAULT_DOMAIN
    assert "ROS_DOMAIN_ID=42" in (ROOT / "README.md").read_text()


def test_yaml_limits_are_stated():
    from safeio import yamlfile
    assert math.isfinite(yamlfile.MAX_NODES) and "aliases" in yamlfile.__doc__
    yaml.safe_load(WORLD)                     # the shipped files are well within every limit


def test_a_params_file_reaches_every_node(tmp_path):
    f = tmp_path / "params.yml"
    f.write_text("seek_node:\n  ros__parameters:\n    target_color: red\n"
                 "avoid_node:\n  ros__parameters:\n    threshold: 300\n")
    r = run("-m", "epuck_bringup", "--rtf", "0", "--duration", "1", "--params-file", f, timeout=60)
    assert r.code == 0, r.out[-2000:]
    assert "seeking red" in r.out and "raw IR > 300 is 1" in r.out


def test_a_params_file_of_bare_node_names_reaches_the_nodes_under_a_namespace(tmp_path):
    f = tmp_path / "params.yml"
    f.write_text("seek_node:\n  ros__parameters:\n    target_color: red\n")
    r = run("-m", "epuck_bringup", "--rtf", "0", "--duration", "1", "--namespace", "/robot1", "--params-file", f,
            timeout=60)
    assert r.code == 0, r.out[-2000:]
    assert "seeking red" in r.out


def test_a_bad_params_file_is_one_line_before_anything_starts(tmp_path):
    f = tmp_path / "params.yml"
    f.write_text("seek_node:\n  target_color: red\n")
    r = run("-m", "epuck_bringup", "--params-file", f)
    refused(r, "params.yml:1", "ros__parameters")
    assert "started" not in r.out


def test_a_node_stopping_on_bad_input_stops_the_run_with_its_line_and_exit_2(tmp_path):
    f = tmp_path / "params.yml"
    f.write_text("avoid_node:\n  ros__parameters:\n    threshold: abc\n")
    r = run("-m", "epuck_bringup", "--params-file", f, "--duration", "5", timeout=60)
    assert r.code == 2 and r.lines == ["error: avoid_node parameters: threshold: expected float, got str 'abc'"]
    assert "stopped on bad input" in r.out and "restarting" not in r.out
