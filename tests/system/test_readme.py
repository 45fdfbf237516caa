"""The README (and the pages under docs/) is checked against what runs: its topic table against the ROS graph of a
running system, its parameter tables against the nodes' declarations, its launcher
options against the parser, its make targets against the Makefile, and every error line
it shows against the error the code gives.  So the README cannot drift again."""
from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
from rclpy.parameter import Parameter
from paths import ROOT, package_dir

# The README and the reference pages it links (docs/*.md), checked as one text.
README = "\n".join(f.read_text() for f in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))])
PACKAGE_OF = {"Range": "sensor_msgs", "Image": "sensor_msgs", "JointState": "sensor_msgs"}


def table(header_start: str) -> list[list[str]]:
    """The rows (cells) of the README table whose header row starts with header_start."""
    lines = README.splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith(header_start))
    rows = []
    for line in lines[i + 2:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]])
    assert rows, header_start
    return rows


def ticks(cell: str) -> list[str]:
    return re.findall(r"`([^`]+)`", cell)


def topics_of(cell: str) -> list[str]:
    names = ticks(cell)
    if ".." in cell and len(names) == 2:                  # `ps0` .. `ps7`
        stem = names[0].rstrip("0123456789")
        return [f"{stem}{i}" for i in range(int(names[0][len(stem):]), int(names[1][len(stem):]) + 1)]
    return names


def types_of(cell: str, n: int) -> list[str]:
    """`sensor_msgs/Range` -> sensor_msgs/msg/Range; `std_msgs/UInt32`, `Float64` share the package."""
    out, package = [], None
    for t in ticks(cell)[:n] if n > 1 else ticks(cell)[:1]:
        if "/" in t:
            package, name = t.split("/")
        else:
            name = t
        out.append(f"{package}/msg/{name}")
    return out * (n if len(out) == 1 else 1)


@pytest.fixture
def running_system(add_node, executor):
    """The simulator, the three controller nodes and the launcher's monitor, as the
    launcher runs them, in one process; and a probe to look at the graph."""
    from epuck_bringup.monitor import RunMonitor
    from epuck_bringup.system import SYSTEM, RunOptions
    run = RunOptions(rtf=4.0)
    for spec in SYSTEM:
        add_node(spec.load(), parameter_overrides=[Parameter(k, value=v) for k, v in spec.parameters(run).items()])
    add_node(RunMonitor, world="default", seed=0)
    probe = add_node("readme_probe")
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:                       # discovery
        executor.spin_once(timeout_sec=0.05)
        names = {n for n, _ in probe.get_node_names_and_namespaces()}
        if {"epuck_sim", "avoid_node", "seek_node", "wander_node", "arbiter_node", "epuck_run_monitor"} <= names and \
                probe.get_publishers_info_by_topic("/cmd_vel") and probe.get_subscriptions_info_by_topic("/sim/collisions"):
            break
    return probe


def node_names(cell: str) -> list[str]:
    """'epuck_sim -> avoid_node (...)' -> subscribers; the README's words for some nodes."""
    if "->" not in cell:
        return []
    after = cell.split("->", 1)[1].strip()
    if after.startswith("the launcher's monitor"):
        return ["epuck_run_monitor"]
    if after.startswith("every node"):
        return ["avoid_node", "seek_node", "wander_node", "arbiter_node"]
    return [re.match(r"\w+", after).group(0)]


def test_the_topic_table_is_the_running_graph(running_system):
    probe = running_system
    rows = table("| topic | type | publisher -> subscribers")
    checked = 0
    for topic_cell, type_cell, who, _qos in rows:
        topics = topics_of(topic_cell)
        types = types_of(type_cell, len(topics))
        publisher = re.match(r"\w+", who).group(0)
        subscribers = node_names(who)
        # "(`ps5 ps6 ...`)", "(collisions and target_reached)": the subscribed ones, when named
        said = set(re.findall(r"\w+", who.split("->", 1)[1].split("(", 1)[1])) if "->" in who and "(" in who else set()
        only = {t for t in topics if t.rsplit("/", 1)[-1] in said} or None
        for topic, msg_type in zip(topics, types):
            name = topic if topic.startswith("/") else "/" + topic
            pubs = probe.get_publishers_info_by_topic(name)
            assert any(p.node_name == publisher and p.topic_type == msg_type for p in pubs), (name, msg_type, pubs)
            subs = {s.node_name for s in probe.get_subscriptions_info_by_topic(name)}
            for node in subscribers:
                if only is None or topic in only:
                    assert node in subs, (name, node, subs)
            checked += 1
    assert checked >= 17


def test_the_node_list_is_the_running_graph(running_system):
    line = next(line for line in README.splitlines() if line.startswith("ros2 node list"))
    documented = {n.lstrip("/") for n in line.split("#", 1)[1].split()}
    running = {n for n, _ in running_system.get_node_names_and_namespaces()} - {"readme_probe"}
    assert documented == running


def parse_default(text: str):
    text = text.strip("`; ")
    if text in ("true", "false"):
        return text == "true"
    if text == '""':
        return ""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def own_parameters(node) -> set[str]:
    """The parameters a node declares itself (not rclpy's own)."""
    return {p for p in node._parameters if p not in ("use_sim_time", "start_type_description_service")}


def test_the_simulator_parameter_table_is_what_the_node_declares(add_node):
    from epuck_sim_node.sim_node import EpuckSimNode
    node = add_node(EpuckSimNode)
    rows = table("| parameter | default | meaning |")
    for name_cell, default, _ in rows:
        [name] = ticks(name_cell)
        assert node.get_parameter(name).value == parse_default(default), name
    assert own_parameters(node) == {ticks(r[0])[0] for r in rows}


def test_the_controller_parameter_table_is_what_the_nodes_declare(add_node):
    from epuck_bringup.system import SYSTEM
    specs = {s.name: s for s in SYSTEM}
    for node_cell, _subs, _pubs, params in table("| node | subscribes | publishes | parameters (default) |"):
        [name] = ticks(node_cell)
        node = add_node(specs[name].load())
        documented = dict(re.findall(r"`(\w+)` \(([^)]*)\)", params))
        for param, first in documented.items():
            value = node.get_parameter(param).value
            if first.startswith("the shipped"):
                assert value.endswith(ticks(first)[0]), (name, param, value)
            else:
                # the value, then maybe a unit or a comment: "0.5 s", "100: raw ...", "`green`; a name"
                assert value == parse_default(re.split(r"[:;,]| s\b", first)[0]), (name, param, value, first)
        assert own_parameters(node) == set(documented), (name, own_parameters(node) ^ set(documented))


def test_the_launcher_option_table_is_the_parser():
    from epuck_bringup.launcher import build_parser
    parser = build_parser()
    options = {o for a in parser._actions for o in a.option_strings} - {"-h", "--help"}
    documented = {t.split()[0] for r in table("| option | meaning |") for t in ticks(r[0])}   # `--x`, `--no-x`
    assert documented == options
    assert "trajectory.json" in next(a.help for a in parser._actions if "--report" in a.option_strings)


def test_every_make_target_the_readme_names_exists():
    makefile = (ROOT / "Makefile").read_text()
    targets = set(re.findall(r"^([\w-]+):", makefile, flags=re.M))
    named = set(re.findall(r"`make (\w+)`", README)) | set(re.findall(r"^make (\w+)", README, flags=re.M))
    assert named and named <= targets, named - targets


def reproduce(example: str, tmp: Path) -> str:
    """Produce the error that a README example shows, the way the README says it comes."""
    py = sys.executable
    if "w.yml:2: blocks.0.color" in example:
        (tmp / "w.yml").write_text("arena: {width: 1.0, height: 1.0}\nblocks: [{name: b, pose: [0, 0], color: grean}]\n")
        r = subprocess.run([py, "-m", "epuck_bringup", "--world", "w.yml"], cwd=tmp, capture_output=True, text=True)
        return r.stderr.strip()
    if "seek.net.yml" in example:
        r = subprocess.run([py, "-m", "avoid_node", "--ros-args", "-p", "network:=ann_core/ann_core/networks/seek.net.yml"],
                           cwd=ROOT, capture_output=True, text=True, timeout=60)
        return r.stderr.strip()
    if "links.hidden_output.pre" in example:
        ex = tmp / "ex"
        (ex / "scripts").mkdir(parents=True)
        (ex / "cases").mkdir()
        script = (package_dir("ann_core") / "scripts" / "avoidance.yml").read_text()
        i = script.index("  hidden_output:")
        j = script.index("pre: hidden", i)
        (ex / "scripts" / "avoidance.yml").write_text(script[:j] + "pre: hiden" + script[j + len("pre: hidden"):])
        (ex / "cases" / "avoidance.yml").write_text((package_dir("ann_core") / "cases" / "avoidance.yml").read_text())
        r = subprocess.run([py, "-m", "ann_core", "train", "cases/avoidance.yml"], cwd=ex, capture_output=True, text=True)
        return r.stderr.strip().replace(str(ex), "/home/you/ex")
    raise AssertionError(f"the README shows an error line no test reproduces: {example}")


def test_every_error_line_the_readme_shows_is_the_one_the_code_gives(tmp_path):
    examples = [m.rstrip("`") for m in re.findall(r"(error: [^`\n]+)", README)]
    examples = [e for e in examples if ":" in e[len("error: "):] and not e.startswith("error: <")]
    assert len(examples) >= 3
    for i, example in enumerate(examples):
        folder = tmp_path / str(i)
        folder.mkdir()
        assert reproduce(example, folder) == example


def test_ann_core_check_says_what_a_world_file_is_and_where_to_check_it(tmp_path):
    world = package_dir("epuck_sim_node") / "worlds" / "default.yml"
    r = subprocess.run([sys.executable, "-m", "ann_core", "check", str(world)], capture_output=True, text=True)
    assert r.returncode == 2 and "not a script, case or network file" in r.stderr
    assert "epuck_sim_node.check" in r.stderr and "unknown key" not in r.stderr
    r = subprocess.run([sys.executable, "-m", "epuck_sim_node.check", str(world)], capture_output=True, text=True)
    assert r.returncode == 0 and "ok, world: 1 x 1 m arena, 4 blocks, 0 walls, target green" in r.stdout


def test_the_simulator_topic_table_names_the_types_it_publishes(running_system):
    probe = running_system
    for topic_cell, type_cell, _ in table("| topic | type | notes |"):
        topics = [t.split()[0] for t in topics_of(topic_cell.replace(" (subscribed)", ""))]
        for topic, msg_type in zip(topics, types_of(type_cell, len(topics))):
            name = topic if topic.startswith("/") else "/" + topic
            endpoints = probe.get_publishers_info_by_topic(name) + probe.get_subscriptions_info_by_topic(name)
            assert any(e.node_name == "epuck_sim" and e.topic_type == msg_type for e in endpoints), (name, msg_type)


def documented_options(command: str) -> set[str]:
    """Every --option on the README's lines that run `command`."""
    lines = [line.split("#", 1)[0] for line in README.splitlines() if f"-m {command} " in line]
    assert lines, command
    return set(re.findall(r"(?<![\w-])(--?[a-z][\w-]*)", " ".join(lines))) - {"-m"}


def test_the_command_lines_the_readme_shows_are_the_parsers():
    from ann_core.cli import build_parser as ann_parser
    from epuck_eval.evaluate import build_parser as evaluate_parser

    def options(parser) -> set[str]:
        found = set()
        for action in parser._actions:
            found |= set(action.option_strings)
            if isinstance(getattr(action, "choices", None), dict):        # subcommands
                for sub in action.choices.values():
                    found |= options(sub)
        return found
    assert documented_options("ann_core") <= options(ann_parser())
    assert documented_options("epuck_eval.evaluate") <= options(evaluate_parser())
    from epuck_viz.live_view import build_parser as live_view_parser
    from epuck_tools.record import build_parser as record_parser
    from epuck_bringup.replay import build_parser as replay_parser
    assert documented_options("epuck_tools.record") <= options(record_parser())
    assert documented_options("epuck_bringup.replay") <= options(replay_parser())
    assert documented_options("epuck_viz.live_view") <= options(live_view_parser())
    from epuck_eval.compare import build_parser as compare_parser
    assert documented_options("epuck_eval.compare") <= options(compare_parser())
    ann_lines = [line for line in README.splitlines() if line.startswith(".venv/bin/python -m ann_core ")]
    commands = {line.split()[3] for line in ann_lines}
    assert commands == {"train", "test", "check", "show"}


def test_the_message_facts_in_the_simulator_table_are_the_messages(running_system, wait_until):
    """Frame ids, radiation type, field of view, ranges, encoding, size, focal length: as
    the notes column of the simulator's topic table says, in the messages it publishes."""
    from sensor_msgs.msg import CameraInfo, Image, Range

    from epuck_common import qos
    probe = running_system
    notes = {ticks(r[0])[0]: r[2] for r in table("| topic | type | notes |")}
    got: dict[str, object] = {}
    for topic, msg_type in (("ps3", Range), ("camera/image_raw", Image), ("camera/camera_info", CameraInfo)):
        probe.create_subscription(msg_type, "/" + topic, lambda m, t=topic: got.setdefault(t, m), qos.SENSOR_SUBSCRIBE)
    wait_until(lambda: len(got) == 3, timeout=10.0)

    ps = notes["ps0"]
    fov = float(re.search(r"field of view ([\d.]+) rad", ps).group(1))
    low = float(re.search(r"min ([\d.]+)", ps).group(1))
    high = float(re.search(r"max ([\d.]+) m", ps).group(1))
    r = got["ps3"]
    assert "INFRARED" in ps and r.radiation_type == Range.INFRARED and r.header.frame_id == "ps3"
    assert (r.field_of_view, r.min_range, r.max_range) == pytest.approx((fov, low, high))
    img = got["camera/image_raw"]
    encoding, w, h = re.search(r"(\w+), (\d+) x (\d+), frame `(\w+)`", notes["camera/image_raw"]).groups()[:3]
    frame = ticks(notes["camera/image_raw"])[0]
    assert (img.encoding, img.width, img.height, img.header.frame_id) == (encoding, int(w), int(h), frame)
    focal = float(re.search(r"focal length ([\d.]+) px", notes["camera/camera_info"]).group(1))
    assert round(got["camera/camera_info"].k[0], 1) == focal


def test_the_frame_rate_the_readme_gives_is_the_control_period():
    from epuck_common import epuck
    hz = float(re.search(r"ros2 topic hz /camera/image_raw\s+# ([\d.]+) Hz", README).group(1))
    assert hz == round(1 / epuck.CONTROL_PERIOD, 1)
