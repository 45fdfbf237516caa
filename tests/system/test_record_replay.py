"""Recording a run into a rosbag2 (MCAP) bag, reading it back, and replaying it."""
from __future__ import annotations

import json
import math
import os
import re
import signal
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
import yaml

from epuck_bringup import replay
from epuck_tools import bag, bag_frames
from epuck_common import epuck, tf_tree
from epuck_common.ros_env import fresh_domain
from launch_helpers import Launched

DURATION = 6.0                  # s of sim time in the recorded run
PERIOD_NS = 64_000_000          # the simulator's control period
SENSORS = ["/clock", *[f"/ps{i}" for i in range(8)], "/camera/image_raw", "/camera/camera_info", "/odom",
           "/sim/ground_truth", "/sim/collisions", "/sim/target_distance", "/sim/target_reached"]
TYPES = {"/ps0": "sensor_msgs/msg/Range", "/camera/image_raw": "sensor_msgs/msg/Image",
         "/camera/camera_info": "sensor_msgs/msg/CameraInfo", "/odom": "nav_msgs/msg/Odometry",
         "/sim/ground_truth": "nav_msgs/msg/Odometry", "/cmd_vel": "geometry_msgs/msg/Twist",
         "/avoid/wheels": "sensor_msgs/msg/JointState", "/seek/wheels": "sensor_msgs/msg/JointState",
         "/clock": "rosgraph_msgs/msg/Clock", "/tf": "tf2_msgs/msg/TFMessage",
         "/tf_static": "tf2_msgs/msg/TFMessage", "/sim/topdown": "sensor_msgs/msg/Image"}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> Path:
    """A lockstep run at full speed recorded by the launcher (--record)."""
    folder = tmp_path_factory.mktemp("rec") / "run"
    run = Launched("--rtf", "0", "--duration", str(DURATION), "--record", str(folder), domain=fresh_domain())
    assert run.wait_exit(timeout=120) == 0, "\n".join(run.lines[-30:])
    assert any(re.search(rf"recorded \d+ messages on \d+ topics into {re.escape(str(folder))}", line)
               for line in run.lines)
    return folder


def stamps_of(folder: Path, topic: str) -> list[int]:
    store = bag.typestore()
    out = []
    for m in bag.read_bag(folder, [topic]):
        msg = store.deserialize_cdr(m.raw, m.msgtype)
        s = msg.clock if topic == "/clock" else msg.header.stamp
        out.append(s.sec * 1_000_000_000 + s.nanosec)
    return out


def test_the_bag_has_every_topic_with_its_type_and_no_partial_folder_is_left(recorded):
    meta = yaml.safe_load((recorded / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["storage_identifier"] == "mcap"
    listed = {t["topic_metadata"]["name"]: t for t in meta["topics_with_message_count"]}
    for topic, msgtype in TYPES.items():
        assert listed[topic]["topic_metadata"]["type"] == msgtype, topic
        assert listed[topic]["topic_metadata"]["type_description_hash"] == bag.typestore().hash_rihs01(msgtype)
        assert listed[topic]["topic_metadata"]["serialization_format"] == "cdr"
    counts = Counter(m.topic for m in bag.read_bag(recorded))
    assert counts == {t: listed[t]["message_count"] for t in listed}
    assert sum(counts.values()) == meta["message_count"]
    assert sorted(p.name for p in recorded.parent.iterdir()) == ["run"]       # no .run.partial


def test_no_frame_is_lost_at_full_lockstep_speed(recorded):
    truth = stamps_of(recorded, "/sim/ground_truth")
    distinct = sorted(set(truth))
    assert distinct[0] == 0 and distinct[-1] >= (DURATION - 0.1) * 1e9
    # every control period from 0 to the end: no frame missing
    assert distinct == list(range(0, distinct[-1] + 1, PERIOD_NS))
    counts = Counter(m.topic for m in bag.read_bag(recorded))
    # each topic has every frame (the run is stopped mid-frame: the last may be cut off)
    for topic in SENSORS:
        if topic.startswith("/sim/") and topic != "/sim/ground_truth":      # std_msgs: no stamp
            assert abs(counts[topic] - len(truth)) <= 1, topic
            continue
        got = set(stamps_of(recorded, topic))
        assert set(distinct[:-1]) <= got <= set(distinct) | {distinct[-1] + PERIOD_NS}, topic
    # lockstep: one command per frame, but for frame 0 (answered while the simulator was
    # paused, perhaps before the recorder had found cmd_vel) and the last (its answer may come
    # after the stop); the simulator steps only on an answer, so none can be missing between
    assert len(distinct) - 2 <= counts["/cmd_vel"] <= len(truth)


def test_the_tf_tree_matches_the_ground_truth_every_frame(recorded):
    store = bag.typestore()
    static = [store.deserialize_cdr(m.raw, m.msgtype) for m in bag.read_bag(recorded, ["/tf_static"])]
    assert len(static) == 1
    children = {t.child_frame_id: t for t in static[0].transforms}
    assert set(children) == {*epuck.IR_NAMES, "camera"}
    assert all(t.header.frame_id == "base_link" for t in static[0].transforms)
    truth = {}
    for m in bag.read_bag(recorded, ["/sim/ground_truth"]):
        msg = store.deserialize_cdr(m.raw, m.msgtype)
        p = msg.pose.pose
        truth[msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec] = (
            p.position.x, p.position.y, 2 * math.atan2(p.orientation.z, p.orientation.w))
    tf = [store.deserialize_cdr(m.raw, m.msgtype) for m in bag.read_bag(recorded, ["/tf"])]
    assert len(tf) == len(truth)                              # one per frame
    for msg in tf:
        (wo, ob) = msg.transforms
        assert (wo.header.frame_id, wo.child_frame_id, ob.header.frame_id, ob.child_frame_id) == \
            ("world", "odom", "odom", "base_link")
        pose = [tf_tree.compose((t.transform.translation.x, t.transform.translation.y,
                                 2 * math.atan2(t.transform.rotation.z, t.transform.rotation.w)), (0, 0, 0))
                for t in (wo, ob)]
        x, y, yaw = tf_tree.compose(pose[0], pose[1])
        tx, ty, tyaw = truth[wo.header.stamp.sec * 10**9 + wo.header.stamp.nanosec]
        assert (x, y) == pytest.approx((tx, ty), abs=1e-9)
        assert math.cos(yaw - tyaw) == pytest.approx(1.0, abs=1e-9)


def test_the_mcap_reader_reads_it_with_ros2msg_schemas(recorded):
    from mcap.reader import make_reader
    [file] = list(recorded.glob("*.mcap"))
    with open(file, "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        schemas = {s.name: s for s in summary.schemas.values()}
        assert {s.encoding for s in schemas.values()} == {"ros2msg"}
        assert b"float32 range" in schemas["sensor_msgs/msg/Range"].data
        assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
        counted = Counter(ch.topic for _, ch, _ in ((s, c, m) for s, c, m in reader.iter_messages()))
    assert counted == Counter(m.topic for m in bag.read_bag(recorded))


def test_the_recorded_type_hashes_are_those_on_the_wire(add_node, wait_until, tmp_path):
    from epuck_tools.recorder_node import Recorder
    from epuck_sim_node.sim_node import EpuckSimNode
    sim = add_node(EpuckSimNode)
    rec = add_node(Recorder, path=tmp_path / "hashes", topic_names=["ps0", "camera/image_raw", "odom"],
                   sim_time=False)
    wait_until(lambda: rec.ready(["ps0", "camera/image_raw", "odom"]) and rec.bag.counts["/odom"] > 0, timeout=20)
    wire = {t: str(sim.get_publishers_info_by_topic(t)[0].topic_type_hash) for t in ("/ps0", "/camera/image_raw", "/odom")}
    rec.close()
    meta = yaml.safe_load((tmp_path / "hashes" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    recorded_hashes = {t["topic_metadata"]["name"]: t["topic_metadata"]["type_description_hash"]
                       for t in meta["topics_with_message_count"]}
    assert {t: recorded_hashes[t] for t in wire} == wire


# ---------------------------------------------------------------- replay

def test_replay_agrees_with_the_recording(recorded, tmp_path, capsys):
    rc = replay.main([str(recorded), "--json", str(tmp_path / "r.json"), "--plot", str(tmp_path / "r.png")])
    out = capsys.readouterr().out
    report = json.loads((tmp_path / "r.json").read_text())
    assert rc == 0, out
    frames_played = len(set(stamps_of(recorded, "/sim/ground_truth")))
    assert report["frames"] == frames_played
    assert report["compared"] >= frames_played - 2 and report["agree"] == report["compared"]
    assert report["max_dv"] == 0.0 and report["max_dw"] == 0.0
    assert (tmp_path / "r.png").stat().st_size > 10_000


def test_replay_with_another_avoidance_network_reports_where_it_differs(recorded, tmp_path, capsys):
    src = yaml.safe_load(open(replay.__file__.replace("epuck_bringup/epuck_bringup/replay.py", "ann_core/ann_core/networks/avoidance.net.yml")))
    w = src["links"]["input_hidden"]["weights"]
    # other weights from the IR inputs (the bias weights, in the last column, stay): the same
    # commands in open space, others once a sensor sees something
    src["links"]["input_hidden"]["weights"] = [[-v for v in row[:-1]] + row[-1:] for row in w]
    other = tmp_path / "other.net.yml"
    other.write_text(yaml.safe_dump(src))
    rc = replay.main([str(recorded), "--avoid-network", str(other), "--json", str(tmp_path / "r.json")])
    report = json.loads((tmp_path / "r.json").read_text())
    assert rc == 1
    assert 0 < report["agree"] < report["compared"]
    assert report["disagreements"] and "frame t = " in capsys.readouterr().out


def test_a_plain_twist_two_frames_late_is_matched_but_not_to_a_frame_before_the_last_answered():
    frames_ns = [0, 64, 128, 192, 256]
    replayed = {0: (0.1, 0.0), 64: (0.1, 0.5), 128: (0.2, 0.0), 192: (0.3, 0.1), 256: (0.3, 0.0)}
    # frame 64's answer reached the recorder after frame 192's clock: two frames late, matched
    c = bag_frames.compare_commands([(0, (0.1, 0.0)), (192, (0.1, 0.5)), (192, (0.2, 0.0)), (256, (0.3, 0.1))],
                         replayed, frames_ns, 1e-9, exact=False)
    assert (c.compared, c.agree, c.missing) == (4, 4, 0)
    # once frame 128 is answered, a command at 192 that only frame 64's answer would fit is a
    # disagreement (commands come in the order of their frames)
    c = bag_frames.compare_commands([(0, (0.1, 0.0)), (128, (0.2, 0.0)), (192, (0.1, 0.5))], replayed, frames_ns, 1e-9,
                         exact=False)
    assert (c.compared, c.agree) == (3, 2) and c.disagreements[0][1] == (0.1, 0.5)
    # three frames late is beyond LATE_FRAMES: a disagreement too
    c = bag_frames.compare_commands([(0, (0.1, 0.0)), (256, (0.1, 0.5))], replayed, frames_ns, 1e-9, exact=False)
    assert (c.compared, c.agree) == (2, 1) and bag_frames.LATE_FRAMES == 2


def test_plain_twist_commands_are_matched_to_their_frame_or_the_one_before():
    frames_ns = [0, 64, 128, 192]
    replayed = {0: (0.1, 0.0), 64: (0.1, 0.5), 128: (0.2, 0.0), 192: (0.3, 0.1)}
    # the answer to frame 64 arrived after frame 128's clock; a resent frame 0 answered twice
    recorded = [(0, (0.1, 0.0)), (0, (0.1, 0.0)), (128, (0.1, 0.5)), (128, (0.2, 0.0)), (192, (0.3, 0.2))]
    c = bag_frames.compare_commands(recorded, replayed, frames_ns, 1e-9, exact=False)
    assert (c.compared, c.agree, c.missing) == (5, 4, 0)
    [(t, rec, new)] = c.disagreements
    assert (t, rec, new) == (pytest.approx(192e-9), (0.3, 0.2), (0.3, 0.1))
    assert c.max_dw == pytest.approx(0.1)
    exact = bag_frames.compare_commands(recorded, replayed, frames_ns, 1e-9, exact=True)
    assert (exact.compared, exact.agree) == (5, 3)          # stamped: no slack


def _metadata_changed(recorded: Path, target: Path, change) -> None:
    """A copy of the recorded bag whose metadata.yaml has `change(topic_metadata list)` applied."""
    import shutil
    shutil.copytree(recorded, target)
    meta = yaml.safe_load((target / "metadata.yaml").read_text())
    change([t["topic_metadata"] for t in meta["rosbag2_bagfile_information"]["topics_with_message_count"]])
    (target / "metadata.yaml").write_text(yaml.safe_dump(meta))


def _of(topic: str):
    return lambda metas: next(m for m in metas if m["name"] == topic)


@pytest.mark.parametrize("make", ["missing", "file", "no_metadata", "garbage_mcap", "no_cmd_vel", "damaged_message",
                                  "topic_name_a_number", "not_a_topic_name", "unknown_type"])
def test_replay_of_a_bad_bag_is_one_line_and_exit_2(make, recorded, tmp_path, capsys):
    target = tmp_path / "bad"
    words = ""
    if make == "file":
        target.write_text("not a bag\n")
    elif make == "no_metadata":
        target.mkdir()
        (target / "bad.mcap").write_bytes(b"\x89MCAP0\r\n")
    elif make == "garbage_mcap":
        target.mkdir()
        (target / "metadata.yaml").write_text((recorded / "metadata.yaml").read_text().replace(
            "run.mcap", "bad.mcap"))
        (target / "bad.mcap").write_bytes(b"\x89MCAP0\r\n" + os.urandom(4000))
    elif make == "no_cmd_vel":
        recorder = bag.BagWriter(target)
        recorder.add_topic("/ps0", "sensor_msgs/msg/Range")
        recorder.close()
    elif make == "damaged_message":
        # every topic replay needs, and one Range whose string length runs past its end
        recorder = bag.BagWriter(target)
        for topic in ("/cmd_vel", "/ps0", "/camera/image_raw", "/clock"):
            recorder.add_topic(topic, TYPES[topic])
        recorder.write("/ps0", 64_000_000, bytes([0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xFF, 0xFF, 0, 0]))
        recorder.close()
        words = "a damaged /ps0 message (sensor_msgs/msg/Range) recorded at 0.064 s"
    elif make == "topic_name_a_number":
        _metadata_changed(recorded, target, lambda metas: _of("/odom")(metas).update(name=7))
        words = "metadata.yaml"
    elif make == "not_a_topic_name":
        _metadata_changed(recorded, target, lambda metas: _of("/odom")(metas).update(name="odom.yml"))
        words = "'odom.yml' is not a ROS topic name"
    elif make == "unknown_type":
        _metadata_changed(recorded, target, lambda metas: _of("/odom")(metas).update(type="no_msgs/msg/Odometry"))
        words = "'no_msgs/msg/Odometry' is not a message type of this install"
    rc = replay.main([str(target)])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.startswith(f"error: {target}") and err.count("\n") == 1 and "Traceback" not in err
    assert words in err, err


@pytest.mark.parametrize("damage", [f"cut {k}" for k in range(4)] + [f"flip {k}" for k in range(6)])
def test_a_damaged_recording_replays_or_is_one_line(damage, recorded, tmp_path, capsys):
    """The recorded bag cut short or with bytes changed (a fixed pseudo-random choice per
    case): replay either plays what it can read or refuses in one line; never a traceback."""
    import random
    import shutil
    rng = random.Random(damage)
    target = tmp_path / "damaged"
    shutil.copytree(recorded, target)
    mcap = next(target.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    if damage.startswith("cut"):
        data = data[: rng.randrange(len(data))]
    else:
        for _ in range(rng.choice([1, 5, 50])):
            data[rng.randrange(len(data))] = rng.randrange(256)
    mcap.write_bytes(bytes(data))
    rc = replay.main([str(target)])
    err = capsys.readouterr().err
    assert rc in (0, 1, 2) and "Traceback" not in err
    if rc == 2:
        assert err.startswith(f"error: {target}") and err.count("\n") == 1, err


def test_recording_into_an_existing_folder_is_refused_before_anything_starts(tmp_path):
    env = dict(os.environ)
    for argv in (["-m", "epuck_tools.record", str(tmp_path)],
                 ["-m", "epuck_bringup", "--record", str(tmp_path), "--duration", "1"]):
        p = subprocess.run([sys.executable, *argv], capture_output=True, text=True, timeout=60, env=env)
        assert p.returncode == 2, p.stderr
        assert p.stderr.count("\n") == 1 and "exists already" in p.stderr and "Traceback" not in p.stderr


def test_standalone_record_joins_a_running_system_and_ctrl_c_finishes_the_bag(tmp_path):
    """Ctrl-C as soon as it has found its topics: the bag is complete (metadata, index)."""
    system = Launched("--rtf", "1.0")
    folder = tmp_path / "joined"
    try:
        system.wait_for("every node is up", timeout=60)
        rec = subprocess.Popen([sys.executable, "-m", "epuck_tools.record", str(folder), "ps0", "cmd_vel"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ))
        seen = []
        for line in rec.stdout:                   # its log: a line per topic it starts recording
            seen.append(line)
            if sum("recording /" in s for s in seen) == 3:
                break
        rec.send_signal(signal.SIGINT)
        out, _ = rec.communicate(timeout=30)
        assert rec.returncode == 0, "".join(seen) + out
    finally:
        system.stop()
    topics = Counter(m.topic for m in bag.read_bag(folder))
    assert set(topics) <= {"/ps0", "/cmd_vel", "/clock"} and {"/ps0", "/cmd_vel", "/clock"} <= set(
        t["topic_metadata"]["name"] for t in yaml.safe_load((folder / "metadata.yaml").read_text())
        ["rosbag2_bagfile_information"]["topics_with_message_count"])


def test_standalone_record_stops_after_its_duration_with_the_topics_it_was_given(tmp_path):
    system = Launched("--rtf", "4.0")
    folder = tmp_path / "timed"
    try:
        system.wait_for("every node is up", timeout=60)
        p = subprocess.run([sys.executable, "-m", "epuck_tools.record", str(folder), "ps0", "/sim/ground_truth",
                            "odom", "--duration", "2"], capture_output=True, text=True, timeout=60, env=dict(os.environ))
        assert p.returncode == 0, p.stderr
    finally:
        system.stop()
    counts = Counter(m.topic for m in bag.read_bag(folder))
    assert set(counts) == {"/ps0", "/sim/ground_truth", "/odom", "/clock", "/tf", "/tf_static"}
    meta = yaml.safe_load((folder / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["duration"]["nanoseconds"] >= 2.0e9                   # sim time, first to last message
    span = stamps_of(folder, "/ps0")
    assert span[-1] - span[0] >= 1.9e9 and counts["/ps0"] >= 29       # 2 s at 15.6 frames/s, every frame


def test_after_its_duration_the_recorder_still_takes_the_frames_that_were_on_their_way(add_node, tmp_path, monkeypatch):
    """The clock passes the end (0.2 s) while the frame at 0.192 s is still on its way: that
    frame's range is written; the next frame's, and a stampless /clock, are not; the
    recorder stops DRAIN_S of wall time after the end."""
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Range

    from epuck_tools import recorder_node as recorder
    from epuck_common.conversions import stamp

    wall = [100.0]
    monkeypatch.setattr(recorder.time, "monotonic", lambda: wall[0])
    rec = add_node(recorder.Recorder, path=tmp_path / "drain", topic_names=["ps0"], duration=0.2)
    rec.bag.add_topic("/ps0", "sensor_msgs/msg/Range", [bag.qos(True, False, 10)])
    rec.bag.add_topic("/clock", "rosgraph_msgs/msg/Clock", [bag.qos(True, False, 1)])

    def clock(ms):
        rec._on_message("/clock", "rosgraph_msgs/msg/Clock", bytes(serialize_message(Clock(clock=stamp(ms * 10**6)))))

    def ps0(ms):
        msg = Range(range=0.05)
        msg.header.stamp = stamp(ms * 10**6)
        rec._on_message("/ps0", "sensor_msgs/msg/Range", bytes(serialize_message(msg)))
    for ms in (0, 64, 128):
        clock(ms)
        ps0(ms)
    clock(192)
    clock(256)                         # the end is passed (0.256 - 0 >= 0.2) ...
    assert rec.end_ns == 200_000_000 and not rec.finished
    ps0(192)                           # ... with the frame before it still on its way: kept
    ps0(256)                           # after the end: not kept
    clock(320)
    wall[0] += recorder.DRAIN_S
    assert rec.finished
    rec.close()
    assert stamps_of(tmp_path / "drain", "/ps0") == [0, 64_000_000, 128_000_000, 192_000_000]
    assert stamps_of(tmp_path / "drain", "/clock") == [0, 64_000_000, 128_000_000, 192_000_000, 256_000_000]
