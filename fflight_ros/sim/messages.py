"""The fflight_msgs definitions (msg_defs/msg/*.msg) and their CDR encoding.

The .msg files are the one definition of what travels. This module reads them,
builds the rosbag2 ``ros2msg`` schema text (the type followed by every nested type),
and packs and unpacks messages with a precompiled ``struct`` layout. The messages
are flat (a std_msgs/Header, then integers, strings and float64s), so the layout
is small enough to write by hand; it is checked byte for byte against mcap_ros2's
dynamic encoder in tests/test_messages.py, and it is ~15x faster, which the
recorder of a 50 Hz, eleven-topic run needs.
"""
from __future__ import annotations

import os
import struct
import sys
from functools import cache
from pathlib import Path

from ..config import FflightError

__all__ = ["PACKAGE", "msg_dir", "definition", "schema_text", "schema", "MessageType", "message_type"]

PACKAGE = "fflight_msgs"
_SEP = "=" * 80
HEADER_DEF = "builtin_interfaces/Time stamp\nstring frame_id\n"
TIME_DEF = "int32 sec\nuint32 nanosec\n"
_CDR_LE = b"\x00\x01"
_SCALARS = {"float64": ("d", 8), "uint64": ("Q", 8), "int64": ("q", 8), "uint32": ("I", 4), "int32": ("i", 4)}


def msg_dir() -> Path:
    """Folder of the .msg files: msg_defs/msg in a checkout, else share/fflight_msgs/msg of the prefix."""
    env = os.environ.get("FFLIGHT_MSG_DIR")
    candidates = [Path(env)] if env else []
    candidates += [Path(__file__).resolve().parents[2] / "msg_defs" / "msg",
                   Path(sys.prefix) / "share" / PACKAGE / "msg"]
    for c in candidates:
        if c.is_dir():
            return c
    raise FflightError("message definitions not found (msg_defs/msg); set FFLIGHT_MSG_DIR")


@cache
def definition(name: str) -> str:
    """Text of ``fflight_msgs/msg/<name>.msg``."""
    path = msg_dir() / f"{name}.msg"
    try:
        return path.read_text()
    except FileNotFoundError:
        raise FflightError(f"no message definition {path}") from None


def _fields(text: str):
    out = []
    for line in text.splitlines():
        words = line.split("#", 1)[0].split()
        if words:
            out.append((words[0], words[1]))
    return out


def schema_text(name: str) -> str:
    """rosbag2 ros2msg schema: the type's .msg, then std_msgs/Header and builtin_interfaces/Time."""
    return (f"{definition(name)}\n{_SEP}\nMSG: std_msgs/Header\n{HEADER_DEF}"
            f"{_SEP}\nMSG: builtin_interfaces/Time\n{TIME_DEF}")


#: ROS types recorded beside fflight_msgs: full name -> ros2msg schema text
_EXTERNAL = {
    "rosgraph_msgs/msg/Clock": f"builtin_interfaces/Time clock\n{_SEP}\nMSG: builtin_interfaces/Time\n{TIME_DEF}",
}


def schema(type_name: str) -> tuple[str, str]:
    """(full type name, ros2msg schema text) of an fflight_msgs type name or a full ROS type name."""
    if type_name in _EXTERNAL:
        return type_name, _EXTERNAL[type_name]
    return message_type(type_name).full_name, schema_text(type_name)


class MessageType:
    """Packs and unpacks one flat fflight_msgs type (CDR little endian, with its 4-byte encapsulation).

    ``pack(sec, nanosec, frame_id, values)`` takes the body fields after the header in
    .msg order; ``unpack(data)`` returns (sec, nanosec, frame_id, values).
    """

    def __init__(self, name: str):
        self.name = name
        self.full_name = f"{PACKAGE}/msg/{name}"
        fields = _fields(definition(name))
        if not fields or fields[0] != ("std_msgs/Header", "header"):
            raise FflightError(f"{name}.msg must start with 'std_msgs/Header header'")
        self.fields = fields[1:]
        for ftype, fname in self.fields:
            if ftype not in _SCALARS and ftype != "string":
                raise FflightError(f"{name}.msg: field '{fname}' of type {ftype} is not flat")
        self.field_names = tuple(f for _, f in self.fields)
        self._string_idx = tuple(i for i, (t, _) in enumerate(self.fields) if t == "string")
        self._string_set = frozenset(self._string_idx)
        self._layouts: dict = {}

    def pack(self, sec: int, nanosec: int, frame_id: str, values) -> bytes:
        frame = frame_id.encode()
        if not self._string_idx:
            return self._layout((len(frame),)).pack(_CDR_LE, sec, nanosec, len(frame) + 1, frame, *values)
        strings = [values[i].encode() for i in self._string_idx]
        layout = self._layout((len(frame), *map(len, strings)))
        args = list(values)
        for i, data in zip(self._string_idx, strings):
            args[i] = data
        flat = []
        for i, v in enumerate(args):
            if i in self._string_set:
                flat += (len(v) + 1, v)
            else:
                flat.append(v)
        return layout.pack(_CDR_LE, sec, nanosec, len(frame) + 1, frame, *flat)

    def _layout(self, lengths) -> struct.Struct:
        """One struct.Struct per combination of string lengths: alignment depends on them."""
        st = self._layouts.get(lengths)
        if st is not None:
            return st
        # alignment counts from the first byte after the 4-byte encapsulation header
        fmt = ["<2s2x", "iII", f"{lengths[0] + 1}s"]  # encapsulation: CDR little endian, options 0
        off = 12 + lengths[0] + 1
        k = 1
        for ftype, _ in self.fields:
            if ftype == "string":
                n = lengths[k] + 1
                k += 1
                pad = (-off) % 4
                fmt.append(f"{pad}xI{n}s")
                off += pad + 4 + n
            else:
                code, size = _SCALARS[ftype]
                pad = (-off) % size
                fmt.append(f"{pad}x{code}")
                off += pad + size
        st = struct.Struct("".join(fmt))
        self._layouts[lengths] = st
        return st

    def unpack(self, data: bytes):
        """(sec, nanosec, frame_id, values) from CDR bytes written by :meth:`pack` (or rclpy)."""
        if len(data) < 16 or data[:2] != _CDR_LE:
            raise FflightError(f"{self.name}: not a little-endian CDR message")
        # string lengths decide the layout: walk to each string's length word, then unpack at once
        lengths = [struct.unpack_from("<I", data, 12)[0] - 1]
        off = 12 + lengths[0] + 1
        last = self._string_idx[-1] if self._string_idx else -1
        for ftype, _ in self.fields[:last + 1]:
            if ftype == "string":
                off += (-off) % 4
                n = struct.unpack_from("<I", data, 4 + off)[0]
                lengths.append(n - 1)
                off += 4 + n
            else:
                size = _SCALARS[ftype][1]
                off += (-off) % size + size
        # unpack_from: DDS may pad a payload to a multiple of 4 bytes
        items = self._layout(tuple(lengths)).unpack_from(data)
        values, k = [], 5
        for ftype, _ in self.fields:
            if ftype == "string":
                values.append(items[k + 1][:-1].decode())
                k += 2
            else:
                values.append(items[k])
                k += 1
        return items[1], items[2], items[4][:-1].decode(), values


@cache
def message_type(name: str) -> MessageType:
    """The (cached) MessageType of ``fflight_msgs/msg/<name>``."""
    return MessageType(name)
