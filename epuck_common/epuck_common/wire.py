"""A message kept in its serialized (CDR) form, its fixed-size fields rewritten in place.

rclpy's `Publisher.publish` converts a Python message to C and serializes it on every call
(4-10 us for the simulator's messages, most of a frame's publishing), and it also takes
the serialized bytes ready-made (about 1.3 us).  The simulator's messages keep their shape
from frame to frame (the same frame ids, the same image size) and change only in numbers,
so each is serialized once by rclpy and then only those numbers are overwritten:

    tpl = WireMessage(Range(...), {"stamp": ("header.stamp", "iI"), "range": ("range", "f")})
    set_range = tpl.slot("range")
    set_range(0.042)                     # struct.pack_into at the field's offset
    pub.publish(tpl.bytes())             # what rclpy would have serialized (but for padding)

Where a field lies is found, not computed: the message is serialized with a sentinel in
that field and the sentinel's bytes are looked up (exactly one match, or ValueError).  So
the layout is rclpy's own (alignment, strings before the field, byte order from the
encapsulation header), and a test reads every frame back with `deserialize_message`.
(Padding bytes are copied from that first serialization as they are: rclpy does not clear
them either, so two serializations of one message can differ there and nowhere else.)
"""
from __future__ import annotations

import struct
from typing import Callable

from rclpy.serialization import serialize_message

# CDR encapsulation header (2 bytes of kind, 2 of options): kind 0x0001 is little endian.
_LITTLE_ENDIAN_KINDS = {b"\x00\x01", b"\x00\x03"}      # CDR_LE, PL_CDR_LE

# Per struct code: a sentinel whose packed bytes do not occur by chance in a small message.
_SENTINELS = {"i": 0x5E7A_C0DE, "I": 0x9E3A_B1F5, "f": 1234.5677490234375, "d": 98765.43210987654}


def _get(msg, path: str):
    for name in path.split("."):
        msg = msg[int(name)] if name.isdigit() else getattr(msg, name)
    return msg


def _set(msg, path: str, value) -> None:
    *parents, leaf = path.split(".")
    msg = _get(msg, ".".join(parents)) if parents else msg
    if leaf.isdigit():
        msg[int(leaf)] = value
    else:
        setattr(msg, leaf, value)


class WireMessage:
    """`msg` serialized once; `fields` names the parts to rewrite: name -> (path, codes).

    codes are struct codes, one per value written together from `path` on: "f" a float32,
    "d" a float64, "I"/"i" a uint32/int32, "iI" a builtin_interfaces/Time (sec, nanosec),
    "dd" two float64 side by side (say position.x, position.y), "?" a bool, or
    "<n>s" a uint8[] of exactly n bytes (an image's data; the message must already hold n;
    its slot takes bytes or any C-contiguous array of n bytes).
    A field of several codes is located by its first value; the rest follow it in CDR
    order (each member aligned to its size, as in `Time` and `Point`, or the elements of a
    sequence: "velocity.0" with "ddd" is a JointState's three velocities).
    """

    def __init__(self, msg, fields: dict[str, tuple[str, str]]) -> None:
        self.msg_type = type(msg)
        base = serialize_message(msg)
        order = "<" if base[:2] in _LITTLE_ENDIAN_KINDS else ">"
        self._buf = bytearray(base)
        self._offsets: dict[str, tuple[struct.Struct, int]] = {}
        for name, (path, codes) in fields.items():
            fmt = struct.Struct(order + codes)
            self._offsets[name] = (fmt, self._locate(msg, path, codes, order))

    def _locate(self, msg, path: str, codes: str, order: str) -> int:
        leaf = path + ".sec" if codes == "iI" else path
        original = _get(msg, leaf)
        if codes == "?":
            # A bool has no room for a sentinel: the byte that is 0 with False and 1 with
            # True, in two rounds (padding bytes are not cleared by the serializer and may
            # hold anything, by chance a 0 and a 1).
            where = None
            for _ in range(2):
                a, b = (self._serialized_with(msg, leaf, v, original) for v in (False, True))
                hits = {k for k in range(min(len(a), len(b))) if a[k] == 0 and b[k] == 1}
                where = hits if where is None else where & hits
            diff = sorted(where)
            if len(diff) != 1:
                raise ValueError(f"{self.msg_type.__name__}.{path}: cannot locate the field in its serialized form")
            return diff[0]
        probe, pattern = self._sentinel(original, path, codes, order)
        marked = self._serialized_with(msg, leaf, probe, original)
        at = marked.find(pattern)
        if at < 0 or marked.find(pattern, at + 1) >= 0:
            raise ValueError(f"{self.msg_type.__name__}.{path}: cannot locate the field in its serialized form")
        return at

    @staticmethod
    def _serialized_with(msg, path: str, value, original) -> bytes:
        _set(msg, path, value)
        try:
            return serialize_message(msg)
        finally:
            _set(msg, path, original)

    @staticmethod
    def _sentinel(value, path: str, codes: str, order: str):
        """(the value to put in the field's first member, its serialized bytes)."""
        if codes.endswith("s"):
            n = int(codes[:-1])
            if len(value) != n:
                raise ValueError(f"{path}: holds {len(value)} bytes, the slot wants {n}")
            # A pattern no image of a flat world has: bytes counting up with a stride of 7.
            probe = bytes((7 * k + 3) % 256 for k in range(n))
            return probe, probe
        code = codes[0]
        if code not in _SENTINELS:
            raise ValueError(f"{path}: no sentinel for struct code {code!r}")
        return _SENTINELS[code], struct.pack(order + code, _SENTINELS[code])

    def __contains__(self, name: str) -> bool:
        return name in self._offsets

    def slot(self, name: str) -> Callable[..., None]:
        """A writer for field `name`: slot(*values) packs them at its offset."""
        fmt, offset = self._offsets[name]
        buf, pack_into = self._buf, fmt.pack_into
        if fmt.format.endswith("s"):
            n = fmt.size

            def write_bytes(value) -> None:
                """Any C-contiguous buffer of exactly n bytes (bytes, a numpy array): one copy."""
                data = memoryview(value).cast("B")
                if len(data) != n:
                    raise ValueError(f"{name}: {len(data)} bytes for a field of {n}")
                buf[offset:offset + n] = data
            return write_bytes

        def write(*values) -> None:
            pack_into(buf, offset, *values)
        return write

    def bytes(self) -> bytes:
        """The message as it stands, serialized: what `publish` takes."""
        return bytes(self._buf)


def shared_slot(messages: list[WireMessage], name: str) -> Callable[..., None]:
    """A writer of one value into field `name` of several messages (a frame's stamp in
    every message of the frame): packed once, copied into each."""
    formats = {m._offsets[name][0].format for m in messages}
    if len(formats) != 1:
        raise ValueError(f"{name}: the messages disagree on its format ({sorted(formats)})")
    pack = messages[0]._offsets[name][0].pack
    places = [(m._buf, m._offsets[name][1]) for m in messages]

    def write(*values) -> None:
        data = pack(*values)
        n = len(data)
        for buf, at in places:
            buf[at:at + n] = data
    return write
