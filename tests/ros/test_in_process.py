"""End to end: the whole system in one process and across processes, and its faults."""
import math

import pytest

from epuck_eval.controllers import AnnController
from epuck_eval.episode import run_fast
from epuck_eval.evaluate import episode_seed, write_worlds
from epuck_bringup.inprocess import run_ros

from paths import package_dir

WORLDS = package_dir("epuck_sim_node") / "worlds"


def test_in_process_the_robot_reaches_the_target_without_collisions(ros_context, executor):
    out = run_ros(None, seed=0, budget_s=120.0, context=ros_context, executor=executor)
    assert out.reached_target and out.time_to_target_s < 120.0
    assert out.collisions == 0


def test_in_process_walls_only_120_s_without_collisions(ros_context, executor):
    out = run_ros(WORLDS / "walls_only.yml", seed=0, budget_s=120.0, until_target=False,
                  context=ros_context, executor=executor)
    assert out.sim_time_s == pytest.approx(120.0)
    assert out.collisions == 0
    assert out.path_length_m > 5.0                      # it really drove around


def test_fast_path_and_real_nodes_give_the_same_run(ros_context, executor, tmp_path):
    [world] = write_worlds(tmp_path, seed=3, episodes=1)
    seed = episode_seed(3, 0)
    fast = run_fast(world, seed, AnnController(), budget_s=40.0)
    ros = run_ros(world, seed, budget_s=40.0, context=ros_context, executor=executor)
    assert fast.trajectory == ros.trajectory
    assert fast.metrics() | {"wall_time_s": 0} == ros.metrics() | {"wall_time_s": 0}


def test_the_learned_controller_on_the_nodes_gives_the_fast_paths_run(ros_context, executor, tmp_path):
    """The learned controller (layer nodes with the learned networks, the arbiter's learned
    fusion, no wander node) drives the robot as its fast-path class does, to the last bit,
    run after run on one set of nodes (the fusion's memory starts afresh each run)."""
    from epuck_bringup.inprocess import Runner, world_target_color
    from epuck_eval.controllers import LearnedController
    worlds = write_worlds(tmp_path, seed=5, episodes=2)
    runner = Runner(ros_context, executor=executor, controller="learned")
    frames = 0
    try:
        for world, seed in ((worlds[0], 21), (worlds[1], 22), (worlds[1], 23)):
            color = world_target_color(world, seed)
            ros = runner.run(world, seed, budget_s=25.0, target_color=color)
            fast = run_fast(world, seed, LearnedController(target_color=color), budget_s=25.0)
            assert ros.trajectory == fast.trajectory, f"{world} seed {seed}"
            assert ros.collisions == fast.collisions and ros.reached_target == fast.reached_target
            frames += len(fast.trajectory)
        names = sorted(node.get_name() for node in runner.nodes)
    finally:
        runner.close()
    assert frames > 100
    assert names == ["arbiter_node", "avoid_node", "epuck_sim", "seek_node"]


def test_a_runner_keeps_its_nodes_and_gives_each_run_the_fast_paths_run(ros_context, executor, tmp_path):
    """Runs one after another on one set of nodes (world, seed and colour set as parameters,
    the simulator reset): each is the fast path's run, to the last bit.  A run that ends at
    its first frame (the robot starts at the target) leaves nothing for the layers to start
    afresh from, so the runner builds new nodes for the next one."""
    from epuck_eval.families import generate, to_yaml
    from epuck_bringup.inprocess import Runner, world_target_color
    worlds = write_worlds(tmp_path, seed=4, episodes=3)
    doc = generate("colors", 4, 0)                           # a target that is not green
    target = next(b for b in doc["blocks"] if b["name"] == doc["target"])
    at_target = dict(doc, robot={"pose": [target["pose"][0] + 0.09, target["pose"][1], math.pi]})
    (tmp_path / "colors.yml").write_text(to_yaml(doc))
    (tmp_path / "at_target.yml").write_text(to_yaml(at_target))
    runs = [(worlds[0], 11), (tmp_path / "colors.yml", 12), (None, 3), (tmp_path / "at_target.yml", 4),
            (worlds[1], 13), (worlds[2], 14)]
    runner = Runner(ros_context, executor=executor)
    built, reached_at = [], []
    try:
        for world, seed in runs:
            color = world_target_color(world, seed)
            ros = runner.run(world, seed, budget_s=20.0, target_color=color)
            built.append(runner.sim)
            reached_at.append(ros.time_to_target_s)
            fast = run_fast(world, seed, AnnController(target_color=color), budget_s=20.0)
            assert ros.trajectory == fast.trajectory, f"{world} seed {seed}"
            assert ros.collisions == fast.collisions and ros.reached_target == fast.reached_target
    finally:
        runner.close()
    assert world_target_color(tmp_path / "colors.yml", 12) != "green"
    assert len(ros.trajectory) > 1
    assert reached_at[3] == 0.0 and all(t is None or t > 0 for t in reached_at[:3] + reached_at[4:])
    assert built[0] is built[1] is built[2] is built[3]    # the same nodes, world after world
    assert built[4] is not built[3] and built[4] is built[5]   # new ones after the run at the target


def test_runners_keep_one_system_at_a_time(tmp_path):
    """Another arbiter configuration closes the system before: two in one context would
    share every topic, and each would drive the other's simulator."""
    from epuck_bringup.inprocess import Runners
    [world] = write_worlds(tmp_path, seed=5, episodes=1)
    seed = episode_seed(5, 0)
    with Runners() as runners:
        full = runners.get()
        full.run(world, seed, budget_s=10.0)
        plain = runners.get(reflex=False, seek_weight=0.1)
        assert plain is not full and full.nodes == []          # the first system is gone
        ros = plain.run(world, seed, budget_s=10.0)
        assert runners.get(reflex=False, seek_weight=0.1) is plain
    fast = run_fast(world, seed, AnnController(reflex=False, seek_weight=0.1), budget_s=10.0)
    assert ros.trajectory == fast.trajectory
