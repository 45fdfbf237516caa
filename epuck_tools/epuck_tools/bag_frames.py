"""A recorded run as frames to play again, and the comparison of two command streams.

No ROS import: this reads a bag with rosbags.  A *frame* is everything the simulator sent
for one sensor time stamp: /clock and the sensor messages (the IR ranges, the camera,
odometry, ...), as the recorded bytes.  A frame sent twice (a paused or lockstep simulator
repeats it) is played once.  The recorded *answer* to a frame is the cmd_vel that
followed it.  TwistStamped carries the frame's stamp: matched exactly.  A plain Twist has
only the time the recorder received it, the last /clock it had seen; the simulator may send
the next frame's /clock before the recorder has the command (3 to 22 commands in 94 came one
frame late in runs at full lockstep speed on two cores, and a loaded machine makes it two
now and then), so a plain Twist stamped t answers one of the frames from LATE_FRAMES before
t up to t, and not one before the frame the command ahead of it answered (commands come in
the order of their frames; a frame sent again is answered again).
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from pathlib import Path

from epuck_common import topics
from epuck_tools import bag
from safeio.errors import InputError

# A plain Twist answers a frame at most this many frames before the recorder's time of it.
LATE_FRAMES = 2

# Topics the controllers publish (compared, never played) and topics that are not sensor data.
OUTPUTS = (topics.CMD_VEL, topics.AVOID_SUGGESTION, topics.SEEK_SUGGESTION, topics.WANDER_SUGGESTION)
NOT_PLAYED = (bag.TF, bag.TF_STATIC, "/rosout", "/parameter_events")
TWIST_TYPES = ("geometry_msgs/msg/Twist", "geometry_msgs/msg/TwistStamped")


@dataclass
class Frame:
    t_ns: int
    clock: bytes | None = None                              # the /clock message
    messages: list[tuple[str, str, bytes]] = field(default_factory=list)   # (topic, type, raw)


@dataclass
class Recording:
    path: Path
    namespace: str                                          # "" or "/robot1"
    cmd_vel_type: str
    frames: list[Frame]
    commands: list[tuple[int, tuple[float, float]]]         # (stamp or receipt time, recorded (v, w))
    topic_types: dict[str, str]                             # played topics


# Long on purpose: one pass over the bag, message by message, filling the frames and the
# commands together (a second pass would read the bag twice).
def load(path: str | Path) -> Recording:
    """Read a bag into frames and recorded commands (InputError if it has no run in it)."""
    from epuck_tools.topic_tap import message_class    # heavy: loads rclpy
    path = Path(path)
    types = bag.topic_types(path)
    cmd = [t for t in types if t == "/" + topics.CMD_VEL or t.endswith("/" + topics.CMD_VEL)]
    if len(cmd) != 1:
        raise InputError(f"expected one cmd_vel topic, found {len(cmd)} ({', '.join(cmd) or 'none'})",
                         file=str(path))
    cmd_topic = cmd[0]
    if types[cmd_topic] not in TWIST_TYPES:
        raise InputError(f"{cmd_topic} is {types[cmd_topic]}, not Twist or TwistStamped", file=str(path))
    ns = cmd_topic[: -len("/" + topics.CMD_VEL)]
    outputs = {f"{ns}/{t}" for t in OUTPUTS}
    played = {t: m for t, m in types.items() if t not in outputs and t not in NOT_PLAYED}
    needed = [f"{ns}/{topics.IR['ps0']}", f"{ns}/{topics.CAMERA_IMAGE}", topics.CLOCK]
    missing = [t for t in needed if t not in played]
    if missing:
        raise InputError(f"no {', '.join(missing)} in the bag: nothing to play into the controllers",
                         file=str(path))

    for topic, msgtype in played.items():   # they are published again: ROS names, known types
        problem = topic_name_problem(topic)
        if problem:
            raise InputError(f"topic {topic!r} is not a ROS topic name: {problem}",
                             file=str(path / "metadata.yaml"))
        try:
            message_class(msgtype)
        except (ValueError, ImportError, AttributeError):
            raise InputError(f"topic {topic}: {msgtype!r} is not a message type of this install",
                             file=str(path / "metadata.yaml")) from None

    store = bag.typestore()
    frames: dict[int, Frame] = {}
    seen: set[tuple[str, int]] = set()
    commands: list[tuple[int, tuple[float, float]]] = []
    stamped = types[cmd_topic].endswith("TwistStamped")
    for m in bag.read_bag(path, list(played) + [cmd_topic]):
        try:
            msg = store.deserialize_cdr(m.raw, m.msgtype)
        except Exception as err:     # rosbags' SerdeError and whatever a damaged buffer trips
            raise InputError(f"a damaged {m.topic} message ({m.msgtype}) recorded at {m.t_ns * 1e-9:.3f} s: "
                             f"{type(err).__name__}: {err}", file=str(path)) from None
        if m.topic == cmd_topic:
            twist = msg.twist if stamped else msg
            key = _ns(msg.header.stamp) if stamped else m.t_ns
            commands.append((key, (twist.linear.x, twist.angular.z)))   # answers to a resent frame too
            continue
        stamp = msg.clock if m.topic == topics.CLOCK else getattr(getattr(msg, "header", None), "stamp", None)
        if stamp is None:
            continue                                        # no time stamp: not frame data
        t = _ns(stamp)
        if (m.topic, t) in seen:
            continue                                        # the same frame sent again
        seen.add((m.topic, t))
        frame = frames.setdefault(t, Frame(t))
        if m.topic == topics.CLOCK:
            frame.clock = m.raw
        else:
            frame.messages.append((m.topic, m.msgtype, m.raw))
    ordered = [frames[t] for t in sorted(frames) if frames[t].clock is not None and frames[t].messages]
    if not ordered:
        raise InputError("no sensor frames with a /clock in the bag", file=str(path))
    return Recording(path, ns, types[cmd_topic], ordered, commands, played)


def topic_name_problem(name: str) -> str:
    """Why `name` is not a fully qualified ROS topic name ("" when it is one), in rclpy's words."""
    from rclpy.exceptions import InvalidTopicNameException
    from rclpy.validate_full_topic_name import validate_full_topic_name
    try:
        validate_full_topic_name(name)
    except InvalidTopicNameException as err:
        return str(err).splitlines()[0].rstrip(":")
    return ""


def _ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


@dataclass(frozen=True)
class CommandComparison:
    frames: int                     # frames played
    compared: int                   # frames with a recorded and a replayed command
    agree: int                      # ... equal within the tolerance
    max_dv: float                   # m/s
    max_dw: float                   # rad/s
    missing: int                    # recorded commands whose frame the replay did not answer
    disagreements: list[tuple[float, tuple[float, float], tuple[float, float]]]   # (t s, recorded, replayed)

    @property
    def ok(self) -> bool:
        return self.compared > 0 and self.agree == self.compared and self.missing == 0


def compare_commands(recorded: list[tuple[int, tuple[float, float]]], replayed: dict[int, tuple[float, float]],
            played: list[int], tolerance: float, exact: bool = True) -> CommandComparison:
    """Each recorded command against the replayed answer to its frame; `tolerance` in m/s
    and rad/s.  exact=False (plain Twist, see above): of the frames the command can answer
    (LATE_FRAMES before its time up to it, none before the previous command's), the one
    whose answer is nearest."""
    frames = sorted(played)
    max_dv = max_dw = 0.0
    bad, compared, missing = [], 0, 0
    previous = 0                                            # index of the frame the last command answered
    for t, (v0, w0) in recorded:
        j = bisect.bisect_right(frames, t) - 1              # the latest frame at or before t
        if j < 0 or (exact and frames[j] != t):
            continue                                        # not about a played frame
        first = j if exact else max(j - LATE_FRAMES, min(previous, j))
        answers = [(i, replayed[frames[i]]) for i in range(first, j + 1) if frames[i] in replayed]
        if not answers:
            missing += 1
            continue
        i, (v1, w1) = min(answers, key=lambda a: max(abs(a[1][0] - v0), abs(a[1][1] - w0)))
        previous, k = i, frames[i]
        dv, dw = abs(v1 - v0), abs(w1 - w0)
        compared += 1
        max_dv, max_dw = max(max_dv, dv), max(max_dw, dw)
        if not (dv <= tolerance and dw <= tolerance):           # NaN never agrees
            bad.append((k * 1e-9, (v0, w0), (v1, w1)))
    return CommandComparison(len(frames), compared, compared - len(bad), max_dv, max_dw, missing, bad)
