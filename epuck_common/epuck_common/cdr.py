"""Subscriptions that take a message's serialized (CDR) bytes and read them with rosbags.

rclpy turns every message it takes into a Python object of the generated class, field by
field in C and then through each nested class's `__init__`: 9 us for a Range, 11 us for a
JointState, 37 us for an Odometry, measured here.  Taken raw (`raw=True`) and read with the
deserializer `rosbags` generates for the type, the same messages take 2.6, 6.4 and 8 us, and
the executor's own share of a take halves (bench/bench_system.py `executor_event_us`).  The
objects rosbags builds have the same field names (`msg.header.stamp.sec`, `msg.range`,
`msg.velocity`), with numpy arrays for numeric sequences (`Image.data` is a uint8 array).

    raw_subscription(node, Range, "ps0", on_range, qos.SENSOR_SUBSCRIBE)

Bytes that do not decode as the topic's type (a peer publishing another definition under
the same name) are a throttled warning naming the topic; the node keeps running.
"""
from __future__ import annotations

import struct
from functools import lru_cache
from typing import Any, Callable

WARN_EVERY = 2.0     # s between warnings about undecodable messages (rclpy throttles per call site)


@lru_cache(maxsize=1)
def typestore():
    """The message definitions of ROS 2 Jazzy, as rosbags ships them."""
    from rosbags.typesys import Stores, get_typestore
    return get_typestore(Stores.ROS2_JAZZY)


def type_name(msg_type: type) -> str:
    """'sensor_msgs/msg/Range' for rclpy's sensor_msgs.msg.Range."""
    return f"{msg_type.__module__.split('.')[0]}/msg/{msg_type.__name__}"


class Reader:
    """The rosbags deserializer of one message type: `reader(raw)` is the message object.

    rosbags' `Typestore.deserialize_cdr` refuses more than 3 bytes after the last field, and
    rclpy's serializer pads a message to a multiple of 8 bytes (a JointState of two
    velocities ends with 4 bytes of padding), so this calls the type's generated function
    itself and lets the padding be.  ValueError for bytes that are not a message of the type.
    """

    def __init__(self, msg_type: type | str) -> None:
        """`msg_type`: rclpy's class, or the type's name ('sensor_msgs/msg/Range')."""
        from rosbags.serde import SerdeError
        store = typestore()
        self._errors = (SerdeError, struct.error, UnicodeDecodeError, ValueError, IndexError)
        self.name = msg_type if isinstance(msg_type, str) else type_name(msg_type)
        try:
            msgdef = store.get_msgdef(self.name)
        except KeyError:
            raise ValueError(f"no definition of {self.name} among the Jazzy messages rosbags knows") from None
        self._store, self._cls = store, msgdef.cls
        self._le, self._be = msgdef.deserialize_cdr_le, msgdef.deserialize_cdr_be

    def __call__(self, raw: bytes) -> Any:
        view = memoryview(raw)
        if len(view) < 4 or view[0] != 0 or view[1] not in (0, 1):
            raise ValueError("not a CDR message (no plain CDR encapsulation header)")
        read = self._le if view[1] else self._be
        try:
            msg, _ = read(view[4:], 0, self._cls, self._store)
        except self._errors as err:
            raise ValueError(f"does not decode as {self.name}: {err}") from None
        return msg


@lru_cache(maxsize=None)
def reader(msg_type: type | str) -> Reader:
    """The Reader of a type (rclpy's class or its name), built once per process."""
    return Reader(msg_type)


def raw_subscription(node, msg_type: type, topic: str, callback: Callable[[Any], None], qos, **kwargs):
    """`node.create_subscription(msg_type, topic, ...)` taking the bytes and handing
    `callback` the message rosbags reads from them; `kwargs` as create_subscription's."""
    read = reader(msg_type)

    def on_raw(raw: bytes) -> None:
        try:
            msg = read(raw)
        except ValueError as err:
            node.get_logger().warn(f"ignoring a message on {topic}: {err}", throttle_duration_sec=WARN_EVERY)
            return
        callback(msg)
    return node.create_subscription(msg_type, topic, on_raw, qos, raw=True, **kwargs)
