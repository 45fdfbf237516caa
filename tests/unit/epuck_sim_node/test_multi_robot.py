"""Several e-pucks in one world: world files, mutual sensing, collisions, namespaced topics,
lockstep over every robot, and the launcher with --robots."""
from __future__ import annotations

import json
import math
import textwrap

import numpy as np
import pytest

from epuck_common import epuck
from epuck_sim_node.simulation import Simulation
from epuck_sim_node.world import World
from epuck_sim_node.world_config import ROBOT_TARGETS, load_world, parse_world
from safeio.errors import InputError
from safeio.yamlfile import parse_yaml
from helpers import FACING


def world_of(text: str, seed: int = 0, **settings) -> World:
    return World(parse_world(parse_yaml(textwrap.dedent(text), "robots.yml")), seed=seed)


def test_a_world_lists_robots_with_names_poses_colours_and_targets():
    w = world_of(FACING)
    assert [r.name for r in w.robots] == ["left", "right"]
    assert [r.spec.target for r in w.robots] == ["green", "red"]
    assert w.robots[1].pose[:2] == pytest.approx((0.05, 0.0))
    # each robot's target is its own block
    # the left robot's target is green at (0.4, 0.4): corner (0.36, 0.36), its edge 0.037 nearer
    assert w.robots[0].target_distance() == pytest.approx(math.hypot(0.41, 0.36) - 0.037, abs=1e-6)
    assert w.robots[0].target_shape is not w.robots[1].target_shape


def test_a_world_without_robots_has_one_nameless_robot_as_before():
    w = World(load_world(None), seed=0)
    assert [r.name for r in w.robots] == [""] and not w.config.multi_robot


@pytest.mark.parametrize("text, path, words", [
    ("robots: []\n", "robots", "at least one robot"),
    ("robots:\n  - {name: a, pose: [0, 0]}\n  - {name: a, pose: [0.3, 0]}\n", "robots.1.name", "two robots are named 'a'"),
    ("robots:\n  - {name: 1st, pose: [0, 0]}\n", "robots.0.name", "not a ROS name"),
    ("robots:\n  - {name: a, pose: [0, 0]}\n  - {name: b, pose: [0.05, 0]}\n", "robots.1.pose", "overlaps robot 'a'"),
    ("robots:\n  - {name: a, pose: [0, 0], target: gren}\nblocks:\n  - {name: green, pose: [0.3, 0]}\n",
     "robots.0.target", "did you mean 'green'"),
    ("robot: {pose: [0, 0]}\nrobots:\n  - {name: a, pose: [0.2, 0]}\n", "robots", "leave out robot: and target:"),
    ("random: {robots: 7}\n", "random.robots", "at most 6 generated robots"),
])
def test_bad_robot_lists_are_one_line_naming_the_field(text, path, words):
    with pytest.raises(InputError) as err:
        parse_world(parse_yaml(text, "w.yml"))
    assert "w.yml:" in str(err.value) and f" {path}:" in str(err.value) and words in str(err.value)


def test_random_robots_each_get_a_target_of_their_own_colour():
    w = world_of("arena: {width: 1.5, height: 1.5}\nrandom: {blocks: 5, robots: 4, seed: 3}\n")
    assert [r.name for r in w.robots] == ["epuck1", "epuck2", "epuck3", "epuck4"]
    assert [r.spec.target for r in w.robots] == list(ROBOT_TARGETS[:4])
    targets = {r.target_shape for r in w.robots}
    assert len(targets) == 4 and None not in targets
    others = [b.color for b in w.config.blocks if b.name not in ROBOT_TARGETS]
    assert len(others) == 5 and not {tuple(c) for c in others} & {tuple(w.surfaces[t].color) for t in targets}
    # nobody overlaps: robots among themselves and with blocks
    for i, a in enumerate(w.robots):
        for b in w.robots[:i]:
            assert math.dist(a.pose[:2], b.pose[:2]) > 2 * epuck.BODY_RADIUS


def test_robots_see_each_other_with_ir_and_camera():
    w = world_of(FACING)
    for i in range(2):
        near = w.ir_hits(i)[0]
        # the front sensors see the other robot's body where a ray meets its disc
        x, y, th = w.robots[i].pose
        other = np.array(w.robots[1 - i].pose[:2])
        for k in (0, 7):
            s = epuck.IR_SENSORS[k]
            origin = np.array([x + math.cos(th) * s.x - math.sin(th) * s.y, y + math.sin(th) * s.x + math.cos(th) * s.y])
            r = np.array([math.cos(th + s.heading), math.sin(th + s.heading)])
            q = other - origin
            b = r @ q
            expected = b - math.sqrt(b * b - q @ q + epuck.BODY_RADIUS ** 2)
            assert 0 < expected < epuck.IR_MAX_RANGE and near[k] == pytest.approx(expected, abs=1e-3)
        assert np.isinf(near[3]) and np.isinf(near[4])             # nothing behind
    image = w.camera_image(0).astype(float) / 255
    centre = image[epuck.CAMERA_HEIGHT // 2, epuck.CAMERA_WIDTH // 2]
    body = np.array([0.3, 0.3, 0.6])
    assert np.abs(centre / centre.max() - body / body.max()).max() < 0.15   # the other robot's body colour
    alone = world_of(FACING.replace("  - {name: right, pose: [0.05, 0.0, 3.14159265], color: [0.3, 0.3, 0.6], target: red}\n", ""))
    assert np.isinf(alone.ir_hits(0)[0][0])


def test_two_robots_driving_into_each_other_count_one_collision_each():
    sim = Simulation(parse_world(parse_yaml(FACING.replace("[-0.05,", "[-0.1,").replace("[0.05,", "[0.1,"), "w.yml")))
    for _ in range(30):
        sim.frames()
        sim.command(0.1, 0.0, robot=0)
        sim.command(0.1, 0.0, robot=1)
        sim.step()
    assert [r.collisions for r in sim.world.robots] == [1, 1]
    assert sim.world.robots[1].pose[0] - sim.world.robots[0].pose[0] >= 2 * epuck.BODY_RADIUS - 0.003


def test_lockstep_waits_for_every_robot():
    from epuck_sim_node.stepper import Action, StepperConfig
    sim = Simulation(parse_world(parse_yaml(FACING, "w.yml")), stepper=StepperConfig(lockstep=True))
    sim.stepper.frame_sent(0.0)
    assert sim.command(0.1, 0.0, robot=1) is False              # one of two answered: not yet
    assert sim.stepper.next_action(0.05) is Action.WAIT
    assert sim.command(0.1, 0.0, robot=0) is True               # both: step
    assert sim.stepper.next_action(0.05) is Action.STEP


def test_a_multi_robot_episode_runs_each_robot_to_its_own_target():
    from epuck_eval.controllers import make
    from epuck_eval.episode import run_fast_robots
    import pathlib
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        file = pathlib.Path(tmp) / "two.yml"
        file.write_text(FACING.replace("[-0.05,", "[-0.3,").replace("[0.05,", "[0.3,"))
        seen = []
        outs = run_fast_robots(file, 0, lambda color: seen.append(color) or make("ann", color), budget_s=90)
    assert seen == ["green", "red"]                       # each robot seeks its own target's colour
    assert [o.reached_target for o in outs] == [True, True]
    assert outs[0].time_to_target_s != outs[1].time_to_target_s
    # a robot whose episode is over stands still: its trajectory ends where it reached
    assert outs[0].trajectory[-1][0] == pytest.approx(outs[0].time_to_target_s)


def test_evaluate_with_two_robots_reports_each_robot(tmp_path, capsys):
    from epuck_eval import evaluate
    assert evaluate.main(["--robots", "2", "--episodes", "2", "--budget", "60", "--json", str(tmp_path / "e.json")]) == 0
    report = json.loads((tmp_path / "e.json").read_text())
    assert [e["robot"] for e in report["results"]] == ["epuck1", "epuck2", "epuck1", "epuck2"]
    assert 0.0 <= report["success_rate"] <= 1.0 and "epuck2" in capsys.readouterr().out
    assert evaluate.main(["--robots", "9"]) == 2


def test_a_world_takes_32_robots_and_refuses_33():
    """pymunk has 32 collision category bits: one a robot, so 32 robots and no more."""
    def text(n):
        robots = "\n".join(f"  - {{name: r{k}, pose: [{-1.4 + 0.4 * (k % 8)}, {-1.4 + 0.4 * (k // 8)}, 0]}}"
                           for k in range(n))
        return f"arena: {{width: 3.6, height: 3.6}}\nrobots:\n{robots}\n"
    world = World(parse_world(parse_yaml(text(32), "32.yml")), 0)
    assert len(world.robots) == 32 and world.robots[31].category == 1 << 31
    with pytest.raises(InputError, match=r"33.yml:2: robots: at most 32 entries, got 33"):
        parse_world(parse_yaml(text(33), "33.yml"))
