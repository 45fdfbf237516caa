"""Several e-pucks in one world: world files, mutual sensing, collisions, namespaced topics,
lockstep over every robot, and the launcher with --robots."""
from __future__ import annotations

import json


from epuck_common.ros_env import fresh_domain
from launch_helpers import Launched


def test_the_launcher_runs_two_robots_each_to_its_own_target(tmp_path):
    run = Launched("--robots", "2", "--rtf", "0", "--until-target", "--duration", "120", "--report", str(tmp_path),
                   domain=fresh_domain())
    assert run.wait_exit(timeout=240) == 0, "\n".join(run.lines[-30:])
    assert (tmp_path / "robots_2_seed_0.yml").is_file()            # the generated world, kept with the report
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert [r["name"] for r in metrics["robots"]] == ["epuck1", "epuck2"]
    assert all(r["reached_target"] for r in metrics["robots"])
    assert {"time_to_target_s", "collisions", "path_length_m", "sim_time_s"} <= set(metrics["robots"][0])
    trajectory = json.loads((tmp_path / "trajectory.json").read_text())
    assert [len(r["rows"]) > 10 for r in trajectory["robots"]] == [True, True]
    assert any("-r __ns:=/epuck2" in line and "target_color:='red'" in line for line in run.lines)
    assert (tmp_path / "trajectory.png").stat().st_size > 20_000


def test_a_recording_of_two_robots_has_each_robots_transform_tree(tmp_path):
    from epuck_tools import bag
    folder, scratch = tmp_path / "bag", tmp_path / "tmp"
    scratch.mkdir()
    run = Launched("--robots", "2", "--rtf", "0", "--duration", "3", "--record", str(folder), domain=fresh_domain(),
                   env={"TMPDIR": str(scratch)})
    assert run.wait_exit(timeout=120) == 0, "\n".join(run.lines[-30:])
    assert not any(scratch.iterdir())                       # the generated world went with the run
    assert not any("starting anyway" in line for line in run.lines)      # it waited for what it records
    store = bag.typestore()
    static = [store.deserialize_cdr(m.raw, m.msgtype) for m in bag.read_bag(folder, ["/tf_static"])]
    children = {t.child_frame_id for msg in static for t in msg.transforms}
    assert {f"epuck{k}/{f}" for k in (1, 2) for f in ("ps0", "ps7", "camera")} <= children
    pairs = set()
    for m in bag.read_bag(folder, ["/tf"]):
        pairs |= {(t.header.frame_id, t.child_frame_id) for t in store.deserialize_cdr(m.raw, m.msgtype).transforms}
    assert pairs == {("world", "epuck1/odom"), ("epuck1/odom", "epuck1/base_link"),
                     ("world", "epuck2/odom"), ("epuck2/odom", "epuck2/base_link")}
    topics = {c.topic for c in bag.open_bag(folder).connections}
    assert {"/epuck1/ps0", "/epuck2/cmd_vel", "/epuck2/camera/image_raw", "/clock"} <= topics
