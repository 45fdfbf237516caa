"""rosbag2 directories with MCAP storage, written and read with `rosbags` (no ROS import).

What `ros2 bag record -s mcap` writes: metadata.yaml and one .mcap file with each topic's
ros2msg schema, cdr messages, the publishers' offered QoS and the RIHS01 type hash; so a
full ROS install (`ros2 bag info`, `ros2 bag play`), Foxglove and the mcap tools read it.

A bag is written into `.NAME.partial/NAME` next to NAME and moved into place when it is
closed, so NAME is either a complete bag or absent (a crash leaves only the .partial folder).
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Iterable, Iterator, NamedTuple

from epuck_common import cdr
from epuck_common.tf_tree import Transform
from safeio import atomic
from safeio.errors import InputError

TF = "/tf"
TF_STATIC = "/tf_static"
TF_TYPE = "tf2_msgs/msg/TFMessage"


def typestore():
    """The message definitions of ROS 2 Jazzy, as rosbags ships them (one per process)."""
    return cdr.typestore()


def check_new_bag(path: str | Path, what: str = "bag") -> Path:
    """A bag folder that can be created: not there yet, in a folder we can write."""
    path = Path(path)
    if not str(path).strip():
        raise InputError("an empty folder name", file=what)
    if path.exists():
        raise InputError("exists already; give a new folder (a bag is never overwritten)", file=what,
                         path=str(path))
    return atomic.check_folder(path, what)


def qos(reliable: bool, transient_local: bool, depth: int = 10):
    """A rosbags QoS record (what the metadata lists as the topic's offered profile)."""
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
    infinite = QosTime(9223372036, 854775807)              # RMW_DURATION_INFINITE, as rosbag2 writes it
    return Qos(QosHistory.KEEP_LAST, depth,
               QosReliability.RELIABLE if reliable else QosReliability.BEST_EFFORT,
               QosDurability.TRANSIENT_LOCAL if transient_local else QosDurability.VOLATILE,
               infinite, infinite, QosLiveliness.AUTOMATIC, infinite, False)


class BagWriter:
    """One rosbag2 directory being written: topics added as they are discovered."""

    def __init__(self, path: str | Path) -> None:
        from rosbags.rosbag2 import StoragePlugin, Writer

        self.path = check_new_bag(path)
        self.partial = self.path.parent / f".{self.path.name}.partial"
        if self.partial.exists():
            shutil.rmtree(self.partial)                   # left by a run that crashed
        self.partial.mkdir(parents=True)
        self.store = typestore()
        # rosbags names the storage file after the folder: write in a folder of the final name
        self._writer = Writer(self.partial / self.path.name, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._connections: dict[str, object] = {}
        self.counts: dict[str, int] = {}

    def knows(self, msgtype: str) -> bool:
        return msgtype in self.store.types

    def add_topic(self, topic: str, msgtype: str, offered: Iterable = ()) -> bool:
        """Start recording `topic`; False if its type has no definition in the typestore."""
        if topic in self._connections:
            return True
        if not self.knows(msgtype):
            return False
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=self.store, serialization_format="cdr",
            offered_qos_profiles=list(offered))
        self.counts[topic] = 0
        return True

    def write(self, topic: str, t_ns: int, raw: bytes) -> None:
        self._writer.write(self._connections[topic], int(t_ns), raw)
        self.counts[topic] += 1

    def write_tf(self, t_ns: int, transforms: list[Transform], static: bool = False) -> None:
        topic = TF_STATIC if static else TF
        if topic not in self._connections:
            self.add_topic(topic, TF_TYPE, [qos(reliable=True, transient_local=static, depth=100)])
        self.write(topic, t_ns, self.store.serialize_cdr(tf_message(self.store, t_ns, transforms), TF_TYPE))

    def close(self) -> Path:
        """Finish the bag (index, metadata.yaml) and give it its name."""
        self._writer.close()
        os.replace(self.partial / self.path.name, self.path)
        self.partial.rmdir()
        return self.path

    def abort(self) -> None:
        self._writer.abort()
        shutil.rmtree(self.partial, ignore_errors=True)


def tf_message(store, t_ns: int, transforms: list[Transform]):
    """A tf2_msgs/TFMessage (rosbags' dataclasses) of planar transforms stamped t_ns."""
    T = store.types
    Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
    Vector3, Quaternion = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Quaternion"]
    sec, nanosec = divmod(int(t_ns), 1_000_000_000)
    out = []
    for tr in transforms:
        qx, qy, qz, qw = tr.quaternion
        out.append(T["geometry_msgs/msg/TransformStamped"](
            header=Header(stamp=Time(sec=sec, nanosec=nanosec), frame_id=tr.parent),
            child_frame_id=tr.child,
            transform=T["geometry_msgs/msg/Transform"](translation=Vector3(x=tr.x, y=tr.y, z=tr.z),
                                                       rotation=Quaternion(x=qx, y=qy, z=qz, w=qw))))
    return T[TF_TYPE](transforms=out)


class BagMessage(NamedTuple):
    topic: str
    msgtype: str
    t_ns: int              # the bag's timestamp (the recorder's clock when it arrived)
    raw: bytes


def open_bag(path: str | Path):
    """A rosbags reader of a rosbag2 folder, or InputError naming the folder."""
    from rosbags.rosbag2 import Reader
    from rosbags.rosbag2.errors import ReaderError

    path = Path(path)
    if not path.is_dir():
        raise InputError("no such bag folder" if not path.exists() else "is not a folder (a rosbag2 bag is a folder)",
                         file=str(path))
    if not (path / "metadata.yaml").is_file():
        raise InputError("no metadata.yaml: not a rosbag2 bag (or its recording did not finish)", file=str(path))
    try:
        reader = Reader(path)
        reader.open()
    except ReaderError as err:
        raise InputError(f"cannot read the bag: {err}", file=str(path)) from None
    except Exception as err:       # a damaged file: any error of the decoder is bad input
        raise InputError(f"cannot read the bag: {type(err).__name__}: {err}", file=str(path)) from None
    # metadata.yaml is read as it stands: a topic's name and type must be text for anything
    # after this to hold
    for i, conn in enumerate(reader.connections):
        for field, value in (("name", conn.topic), ("type", conn.msgtype)):
            if not isinstance(value, str) or not value:
                _close(reader)
                raise InputError(f"topic {i + 1}'s {field} is {value!r}, not a name", file=str(path / "metadata.yaml"),
                                 path=f"rosbag2_bagfile_information.topics_with_message_count.{i}.topic_metadata.{field}")
    return reader


def topic_types(path: str | Path) -> dict[str, str]:
    """{topic: message type} of a rosbag2 folder, or InputError naming it."""
    reader = open_bag(path)
    types = {c.topic: c.msgtype for c in reader.connections}
    _close(reader)
    return types


def _close(reader) -> None:
    try:
        reader.close()
    except Exception:              # a damaged bag's own close (rosbags trusts metadata.yaml's
        pass                       # `files`): whatever is wrong with it is raised where it is read


def read_bag(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[BagMessage]:
    """The bag's messages in timestamp order (ties in the order they were written)."""
    reader = open_bag(path)
    try:
        wanted = None if topics is None else set(topics)
        conns = [c for c in reader.connections if wanted is None or c.topic in wanted]
        try:
            for conn, t, raw in reader.messages(connections=conns):
                yield BagMessage(conn.topic, conn.msgtype, t, bytes(raw))
        except InputError:
            raise
        except Exception as err:
            raise InputError(f"cannot read the bag: {type(err).__name__}: {err}", file=str(path)) from None
    finally:
        _close(reader)
