"""A small client of the Foxglove WebSocket protocol (v1), as Foxglove itself speaks it:
serverInfo and advertise in JSON, subscribe, then binary message data (opcode 1:
subscription id u32, log time u64, payload).  Protobuf channels are decoded with the
schema the server advertised (a FileDescriptorSet), cdr channels with rosbags.  The tests
and docs/pictures.py look at the live view through it; it is also a way to script against
a running system from anywhere a WebSocket reaches, without ROS."""
from __future__ import annotations

import base64
import json
import struct
import time

from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

SUBPROTOCOL = "foxglove.sdk.v1"
MESSAGE_DATA = 0x01


class FoxgloveClient:
    def __init__(self, url: str, timeout: float = 10.0) -> None:
        self._connection = connect(url, subprotocols=[SUBPROTOCOL], open_timeout=timeout)
        self.ws = self._connection.__enter__()
        self.server_info: dict | None = None
        self.channels: dict[str, dict] = {}            # topic -> advertised channel
        self.messages: dict[str, list[bytes]] = {}     # topic -> payloads received
        self.log_times: dict[str, list[int]] = {}      # topic -> their log times (ns)
        self._by_sub: dict[int, str] = {}
        self.closed = False

    def close(self) -> None:
        self._connection.__exit__(None, None, None)

    def pump(self, timeout: float) -> None:
        """Take what the server sent within `timeout` s (one WebSocket message at most)."""
        self._pump(timeout)

    def _pump(self, timeout: float) -> None:
        if self.closed:
            return
        try:
            m = self.ws.recv(timeout=timeout)
        except TimeoutError:
            return
        except ConnectionClosed:
            self.closed = True                         # the server stopped (the run ended)
            return
        if isinstance(m, str):
            d = json.loads(m)
            if d["op"] == "serverInfo":
                self.server_info = d
            elif d["op"] == "advertise":
                for ch in d["channels"]:
                    self.channels[ch["topic"]] = ch
        elif m[0] == MESSAGE_DATA:
            sub, log_time = struct.unpack_from("<IQ", m, 1)
            self.messages.setdefault(self._by_sub[sub], []).append(bytes(m[13:]))
            self.log_times.setdefault(self._by_sub[sub], []).append(log_time)

    def wait(self, condition, timeout: float = 20.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                return True
            self._pump(0.2)
        raise AssertionError(f"not within {timeout} s; channels: {sorted(self.channels)}, "
                             f"received: { {t: len(v) for t, v in self.messages.items()} }")

    def subscribe(self, *topics: str) -> None:
        self.wait(lambda: all(t in self.channels for t in topics))
        subs = []
        for t in topics:
            sid = len(self._by_sub) + 1
            self._by_sub[sid] = t
            subs.append({"id": sid, "channelId": self.channels[t]["id"]})
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))

    def decode_protobuf(self, topic: str, payload: bytes):
        ch = self.channels[topic]
        assert ch["encoding"] == "protobuf" and ch["schemaEncoding"] == "protobuf"
        return decode_protobuf(ch["schemaName"], base64.b64decode(ch["schema"]), payload)


def decode_protobuf(schema_name: str, descriptor_set: bytes, payload: bytes):
    """A protobuf message from its serialized FileDescriptorSet, as Foxglove decodes it."""
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
    pool = descriptor_pool.DescriptorPool()
    for f in descriptor_pb2.FileDescriptorSet.FromString(descriptor_set).file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema_name)).FromString(payload)
