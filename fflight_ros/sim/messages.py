"""The fflight_msgs definitions (msg_defs/msg/*.msg) and their CDR encoding.

The .msg files are the one definition of what travels. This module reads them,
builds the rosbag2 ``ros2msg`` schema text (the type followed by every nested type),
and packs and unpacks messages with a precompiled ``struct`` layout. A message is a
std_msgs/Header, then integers, booleans, strings, float64s and other fflight_msgs
types; a nested type is laid out as its fields in order (CDR aligns each primitive on
its own size and adds nothing for a nested struct), so the layout stays small enough
to write by hand; it is checked byte for byte against mcap_ros2's
dynamic encoder in tests/test_messages.py, and it is ~15x faster, which the
recorder of a 50 Hz, eleven-topic run needs.
"""
from __future__ import annotations

import os
import struct
from functools import cache
from operator import itemgetter
from pathlib import Path
from typing import NamedTuple

from ..config import FflightError, share_dirs

__all__ = ["PACKAGE", "msg_dir", "definition", "schema_text", "schema", "MessageType", "message_type"]

PACKAGE = "fflight_msgs"
_SEP = "=" * 80
HEADER_DEF = "builtin_interfaces/Time stamp\nstring frame_id\n"
TIME_DEF = "int32 sec\nuint32 nanosec\n"
_CDR_LE = b"\x00\x01"
_SCALARS = {"float64": ("d", 8), "uint64": ("Q", 8), "int64": ("q", 8), "uint32": ("I", 4), "int32": ("i", 4),
            "bool": ("?", 1), "uint8": ("B", 1)}
#: std_msgs/Header as the primitives CDR lays out (when it is nested)
_HEADER_FIELDS = (("int32", "stamp.sec"), ("uint32", "stamp.nanosec"), ("string", "frame_id"))


def msg_dir() -> Path:
    """Folder of the .msg files: msg_defs/msg in a checkout, else share/fflight_msgs/msg of the prefix."""
    env = os.environ.get("FFLIGHT_MSG_DIR")
    if env:
        if not Path(env).is_dir():
            raise FflightError(f"FFLIGHT_MSG_DIR={env}: not a folder")
        return Path(env)
    checkout = Path(__file__).resolve().parents[2] / "msg_defs" / "msg"
    if checkout.is_dir():
        return checkout
    for c in (d / "msg" for d in share_dirs(PACKAGE)):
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
    except OSError as exc:
        raise FflightError(f"{path}: cannot read ({exc.strerror})") from None


def _fields(text: str):
    out = []
    for line in text.splitlines():
        words = line.split("#", 1)[0].split()
        if words:
            out.append((words[0], words[1]))
    return out


def _nested_name(ftype: str) -> str | None:
    """The fflight_msgs type a field type names (``AircraftState`` or ``fflight_msgs/AircraftState``)."""
    if ftype in _SCALARS or ftype == "string" or ftype == "std_msgs/Header":
        return None
    pkg, _, name = ftype.rpartition("/")
    if pkg not in ("", PACKAGE, f"{PACKAGE}/msg"):
        raise FflightError(f"field type {ftype}: only fflight_msgs types can be nested")
    return name


def _nested_types(name: str, seen=None) -> list[str]:
    """fflight_msgs types ``name`` contains, depth first, each once."""
    seen = [] if seen is None else seen
    for ftype, _ in _fields(definition(name)):
        nested = _nested_name(ftype)
        if nested is not None and nested not in seen:
            seen.append(nested)
            _nested_types(nested, seen)
    return seen


def _primitive_fields(name: str, prefix: str = "") -> list:
    """(type, dotted name) of every primitive of ``name`` after its own header, nested types expanded."""
    out = []
    for ftype, fname in _fields(definition(name))[1:]:
        if ftype == "std_msgs/Header":
            out += [(t, f"{prefix}{fname}.{n}") for t, n in _HEADER_FIELDS]
            continue
        nested = _nested_name(ftype)
        if nested is None:
            out.append((ftype, prefix + fname))
            continue
        first = _fields(definition(nested))[:1]
        if first == [("std_msgs/Header", "header")]:
            out += [(t, f"{prefix}{fname}.header.{n}") for t, n in _HEADER_FIELDS]
        out += _primitive_fields(nested, f"{prefix}{fname}.")
    return out


def schema_text(name: str) -> str:
    """rosbag2 ros2msg schema: the type's .msg, its nested fflight_msgs types, std_msgs/Header, Time."""
    nested = "".join(f"{_SEP}\nMSG: {PACKAGE}/{n}\n{definition(n)}\n" for n in _nested_types(name))
    return (f"{definition(name)}\n{nested}{_SEP}\nMSG: std_msgs/Header\n{HEADER_DEF}"
            f"{_SEP}\nMSG: builtin_interfaces/Time\n{TIME_DEF}")


#: ROS types recorded beside fflight_msgs: full name -> ros2msg schema text
_EXTERNAL = {
    "rosgraph_msgs/msg/Clock": f"builtin_interfaces/Time clock\n{_SEP}\nMSG: builtin_interfaces/Time\n{TIME_DEF}",
    "rcl_interfaces/msg/Log": ("uint8 DEBUG=10\nuint8 INFO=20\nuint8 WARN=30\nuint8 ERROR=40\nuint8 FATAL=50\n"
                               "builtin_interfaces/Time stamp\nuint8 level\nstring name\nstring msg\nstring file\n"
                               f"string function\nuint32 line\n{_SEP}\nMSG: builtin_interfaces/Time\n{TIME_DEF}"),
}


def schema(type_name: str) -> tuple[str, str]:
    """(full type name, ros2msg schema text) of an fflight_msgs type name or a full ROS type name."""
    if type_name in _EXTERNAL:
        return type_name, _EXTERNAL[type_name]
    if "/msg/" in type_name and not type_name.startswith(PACKAGE + "/"):
        from .standard import standard_schema  # nav_msgs, visualization_msgs: their Kilted definitions
        return type_name, standard_schema(type_name)
    return message_type(type_name).full_name, schema_text(type_name)


def _pad4(data: bytes) -> bytes:
    """The payload padded with zeros to a multiple of 4 bytes, as the DDS middleware sends it, so a
    message recorded in-process holds the same bytes as one recorded off the wire."""
    pad = -len(data) % 4
    return data + b"\0" * pad if pad else data


class Fields(NamedTuple):
    """A message read by :meth:`MessageType.unpack_fields`: its header, and its fields by name."""

    sec: int
    nanosec: int
    frame_id: str
    fields: dict


#: the kinds of a tick packer's steps: consecutive values, a variable string, constants
_RUN, _STRING, _FIXED = 0, 1, 2


class MessageType:
    """Packs and unpacks one fflight_msgs type (CDR little endian, with its 4-byte encapsulation).

    ``pack_fields(sec, nanosec, frame_id, fields)`` takes the primitives after the header by name, a
    nested type's expanded in place (``field_names`` are dotted: ``leader.north_m``), and
    ``unpack_fields(data)`` returns (sec, nanosec, frame_id, fields). ``pack`` and ``unpack`` are
    their bulk forms on values in ``field_names`` order; :meth:`reader` and :meth:`tick_packer` bind a set
    of fields by name once, for the nodes' per-tick reads and writes.
    """

    def __init__(self, name: str):
        self.name = name
        self.full_name = f"{PACKAGE}/msg/{name}"
        fields = _fields(definition(name))
        if not fields or fields[0] != ("std_msgs/Header", "header"):
            raise FflightError(f"{name}.msg must start with 'std_msgs/Header header'")
        self.fields = _primitive_fields(name)
        self.field_names = tuple(f for _, f in self.fields)
        self._string_idx = tuple(i for i, (t, _) in enumerate(self.fields) if t == "string")
        # where each field's value sits among the unpacked items (after the encapsulation, stamp and
        # frame id; a string's bytes follow its length word)
        self._picks = tuple(5 + i + sum(1 for j in self._string_idx if j <= i) for i in range(len(self.fields)))
        self._runs = self._scalar_runs()
        self._layouts: dict = {}

    def reader(self, *groups):
        """A function of CDR bytes giving, for each group of field names, those fields' values: a tuple,
        or the value itself for a group of one name. The fields are found by name once, here, and a
        message's layout by its string lengths (the fast read of the nodes' inputs)."""
        unknown = [n for g in groups for n in g if n not in self.field_names]
        if unknown or not all(groups):
            raise FflightError(f"{self.name} has no field '{unknown[0]}'" if unknown else
                               f"{self.name}: a group of fields to read names none")
        # an item's place in the unpacked tuple does not depend on the string lengths, only its offset
        getters = tuple(self._getter([self.field_names.index(n) for n in g]) for g in groups)
        unpackers: dict = {}
        by_frame_only = not self._string_idx

        def read(data: bytes) -> list:
            key = data[12:16] if by_frame_only else self._lengths(data)
            unpack = unpackers.get(key)
            if unpack is None or data[:2] != _CDR_LE:
                self._check(data)
                unpack = unpackers[key] = self._layout(self._lengths(data)).unpack_from
            items = unpack(data)
            return [g(items) for g in getters]
        return read

    def _getter(self, fields):
        """Function of the unpacked items giving the values of the fields at ``fields`` (indices)."""
        get = itemgetter(*(self._picks[i] for i in fields))
        strings = [j for j, i in enumerate(fields) if i in self._string_idx]
        if not strings:
            return get
        if len(fields) == 1:
            return lambda items: get(items)[:-1].decode()

        def get_decoded(items):
            values = list(get(items))
            for j in strings:
                values[j] = values[j][:-1].decode()
            return tuple(values)
        return get_decoded

    def tick_packer(self, frame_id: str, names, constants=None):
        """``pack(sec, nanosec, tick, values)``: the bytes :meth:`pack` gives for the fields ("tick",
        *names) with (tick, *values) and ``constants`` ({field: value}: the same in every message,
        e.g. an aircraft's name), for a type whose fields besides the constants are the tick and then
        ``names``, in that order (the nodes' and the in-process recording's write). Every field is
        placed once, here, and the layout and its padding bound once per set of string lengths.
        Where the tick and the constants lead and no string is among ``names``, the values go to the
        Struct in one call with no tuple between; otherwise in runs of consecutive fields, each
        variable string as its length and bytes."""
        constants = dict(constants or {})
        names = tuple(names)
        if tuple(n for n in self.field_names if n not in constants) != ("tick", *names):
            raise FflightError(f"{self.name}: not the tick and then {', '.join(names)} besides the constants")
        frame = frame_id.encode()
        frame_length = len(frame) + 1
        plan, lengths = [], [len(frame)]    # (_RUN, first, end) | (_STRING, at, 0) | (_FIXED, items, 0)
        at = 0                              # place in (tick, *values)
        for ftype, name in self.fields:
            if name in constants:
                if ftype == "string":
                    data = str(constants[name]).encode()
                    items = (len(data) + 1, data)
                    lengths.append(len(data))
                else:
                    items = (constants[name],)
                if plan and plan[-1][0] == _FIXED:
                    items = plan.pop()[1] + items
                plan.append((_FIXED, items, 0))
                continue
            if ftype == "string":
                plan.append((_STRING, at, 0))
                lengths.append(None)
            elif plan and plan[-1][0] == _RUN:
                plan[-1] = (_RUN, plan[-1][1], at + 1)
            else:
                plan.append((_RUN, at, at + 1))
            at += 1
        kinds = [kind for kind, _, _ in plan]
        if kinds == [_RUN] or (kinds[:2] == [_RUN, _FIXED] and plan[0][2] == 1 and kinds[2:] in ([], [_RUN])):
            # the tick, the constants, the values: one call
            packed = self._padded(tuple(lengths))
            lead = plan[1][1] if kinds[1:2] == [_FIXED] else ()

            def pack(sec: int, nanosec: int, tick: int, values) -> bytes:
                return packed(_CDR_LE, sec, nanosec, frame_length, frame, tick, *lead, *values)
            return pack
        packed_for = self._padded_by_strings(lengths)
        # the tick is the first field, an argument of its own: the rest index ``values``
        plan = tuple((kind, max(a - 1, 0), b - 1) if kind == _RUN else (kind, a - 1, 0) if kind == _STRING
                     else (kind, a, b) for kind, a, b in plan if (kind, a, b) != (_RUN, 0, 1))

        def pack_runs(sec: int, nanosec: int, tick: int, values) -> bytes:
            args = [_CDR_LE, sec, nanosec, frame_length, frame, tick]
            key = []
            for kind, a, b in plan:
                if kind == _RUN:
                    args += values[a:b]
                elif kind == _STRING:
                    data = values[a].encode()
                    args += (len(data) + 1, data)
                    key.append(len(data))
                else:
                    args += a
            return packed_for(tuple(key))(*args)
        return pack_runs

    def _padded_by_strings(self, lengths):
        """``packed_for(key)``: :meth:`_padded` of the layout of ``lengths`` (None where a variable string
        goes) with the variable strings' lengths ``key`` filled in, each made once."""
        slots = [i for i, n in enumerate(lengths) if n is None]
        layouts: dict = {}

        def packed_for(key: tuple):
            packed = layouts.get(key)
            if packed is None:
                full = list(lengths)
                for slot, n in zip(slots, key):
                    full[slot] = n
                packed = layouts[key] = self._padded(tuple(full))
            return packed
        return packed_for

    def _padded(self, lengths):
        """``Struct.pack`` of the layout for these string lengths, padded to 4 bytes as :func:`_pad4` pads."""
        layout = self._layout(lengths)
        return struct.Struct(f"{layout.format}{-layout.size % 4}x").pack

    def pack_fields(self, sec: int, nanosec: int, frame_id: str, fields) -> bytes:
        """CDR bytes from a mapping of field name (``field_names``) to value."""
        return self.pack(sec, nanosec, frame_id, [fields[f] for f in self.field_names])

    def unpack_fields(self, data: bytes) -> Fields:
        """The header and the {field name: value} of CDR bytes."""
        sec, nanosec, frame_id, values = self.unpack(data)
        return Fields(sec, nanosec, frame_id, dict(zip(self.field_names, values)))

    def pack(self, sec: int, nanosec: int, frame_id: str, values) -> bytes:
        frame = frame_id.encode()
        if not self._string_idx:
            return _pad4(self._layout((len(frame),)).pack(_CDR_LE, sec, nanosec, len(frame) + 1, frame, *values))
        strings = [values[i].encode() for i in self._string_idx]
        flat = list(values)
        # each string travels as (length + 1, bytes): insert from the last so indices stay valid
        for i, data in zip(reversed(self._string_idx), reversed(strings)):
            flat[i:i + 1] = (len(data) + 1, data)
        return _pad4(self._layout((len(frame), *map(len, strings))).pack(_CDR_LE, sec, nanosec, len(frame) + 1,
                                                                         frame, *flat))

    def _scalar_runs(self) -> tuple:
        """For each string field: how far [bytes] its length word lies past the end of the previous
        string, for each start offset modulo 8 (the scalars between them, aligned to their size)."""
        runs, sizes = [], []
        for ftype, _ in self.fields:
            if ftype != "string":
                sizes.append(_SCALARS[ftype][1])
                continue
            sizes.append(4)             # the length word itself is aligned to 4
            run = []
            for start in range(8):
                off = start
                for size in sizes:
                    off += (-off) % size + size
                run.append(off - start - 4)
            runs.append(tuple(run))
            sizes = []
        return tuple(runs)

    def _layout(self, lengths) -> struct.Struct:
        """One struct.Struct per combination of string lengths: alignment depends on them."""
        return self._built(lengths)[0]

    def _built(self, lengths) -> tuple[struct.Struct, tuple]:
        """The cached (Struct, field offsets) of :meth:`_build_layout`."""
        built = self._layouts.get(lengths)
        if built is None:
            built = self._layouts[lengths] = self._build_layout(lengths)
        return built

    def _build_layout(self, lengths) -> tuple[struct.Struct, tuple]:
        """(Struct, byte offset of every field in the message) for these string lengths."""
        # alignment counts from the first byte after the 4-byte encapsulation header
        fmt = ["<2s2x", "iII", f"{lengths[0] + 1}s"]  # encapsulation: CDR little endian, options 0
        off = 12 + lengths[0] + 1
        offsets = []
        k = 1
        for ftype, _ in self.fields:
            if ftype == "string":
                n = lengths[k] + 1
                k += 1
                pad = (-off) % 4
                fmt.append(f"{pad}xI{n}s")
                offsets.append(4 + off + pad)
                off += pad + 4 + n
            else:
                code, size = _SCALARS[ftype]
                pad = (-off) % size
                fmt.append(f"{pad}x{code}")
                offsets.append(4 + off + pad)
                off += pad + size
        return struct.Struct("".join(fmt)), tuple(offsets)

    def _lengths(self, data) -> tuple:
        """The string lengths of one message (frame id first): what its layout depends on."""
        lengths = [struct.unpack_from("<I", data, 12)[0] - 1]
        off = 12 + lengths[0] + 1
        for run in self._runs:
            off += run[off % 8]
            n = struct.unpack_from("<I", data, 4 + off)[0]
            lengths.append(n - 1)
            off += 4 + n
        return tuple(lengths)

    def unpack_columns(self, datas) -> dict:
        """{field: ndarray} of many messages at once (numbers as float64, strings as objects), as
        :meth:`unpack` of each would give; FflightError if one is not little-endian CDR.

        The messages of one layout (one size and one set of string lengths) are read by one
        structured view; one topic's messages have a few (a 1500 s run's state topic: 75 000
        messages, one layout).
        """
        import numpy as np
        n = len(datas)
        columns = {name: np.empty(n, dtype=object if ftype == "string" else float) for ftype, name in self.fields}
        sizes = np.fromiter(map(len, datas), dtype=np.int64, count=n)
        for size in np.unique(sizes):
            pending = np.flatnonzero(sizes == size)
            while len(pending):        # one layout a pass: the first pending message's
                first = datas[pending[0]]
                if size < 16 or first[:2] != _CDR_LE:
                    raise FflightError(f"{self.name}: not a little-endian CDR message")
                lengths = self._lengths(first)
                rows = np.frombuffer(b"".join(datas[i] for i in pending), self._view(lengths, int(size)))
                same = ((rows["encapsulation"] == int.from_bytes(_CDR_LE, "little"))
                        & (rows["frame_length"] == lengths[0] + 1))
                for j, i in enumerate(self._string_idx):
                    same &= rows[f"{self.fields[i][1]}.length"] == lengths[1 + j] + 1
                self._fill(columns, rows[same], pending[same])
                pending = pending[~same]
        return columns

    def _view(self, lengths, size: int):
        """numpy dtype reading every field of a ``size``-byte message with these string lengths."""
        import numpy as np
        _, offsets = self._built(lengths)
        names, formats, where = ["encapsulation", "frame_length"], ["<u2", "<u4"], [0, 12]
        strings = iter(lengths[1:])
        for (ftype, name), off in zip(self.fields, offsets):
            if ftype == "string":
                n = next(strings)
                names += [f"{name}.length"] + ([name] if n else [])
                formats += ["<u4"] + ([f"S{n}"] if n else [])
                where += [off] + ([off + 4] if n else [])
            else:
                names.append(name)
                formats.append("<" + _SCALARS[ftype][0].replace("?", "b1"))
                where.append(off)
        return np.dtype({"names": names, "formats": formats, "offsets": where, "itemsize": size})

    def _fill(self, columns: dict, rows, idx) -> None:
        """Put the structured ``rows`` (the messages at ``idx``) into ``columns``."""
        import numpy as np
        for ftype, name in self.fields:
            if ftype != "string":
                columns[name][idx] = rows[name]
            elif name in rows.dtype.names:
                values, which = np.unique(rows[name], return_inverse=True)
                columns[name][idx] = np.array([v.decode() for v in values], dtype=object)[which]
            else:
                columns[name][idx] = ""

    def _check(self, data: bytes) -> None:
        """FflightError unless ``data`` is little-endian CDR long enough for a header."""
        if len(data) < 16 or data[:2] != _CDR_LE:
            raise FflightError(f"{self.name}: not a little-endian CDR message")

    def unpack(self, data: bytes):
        """(sec, nanosec, frame_id, values) from CDR bytes written by :meth:`pack` (or rclpy)."""
        self._check(data)
        # string lengths decide the layout: walk to each string's length word, then unpack at once;
        # unpack_from: DDS may pad a payload to a multiple of 4 bytes
        items = self._layout(self._lengths(data)).unpack_from(data)
        if not self._string_idx:
            values = list(items[5:])
        else:
            values = [items[i] for i in self._picks]
            for i in self._string_idx:
                values[i] = values[i][:-1].decode()
        return items[1], items[2], items[4][:-1].decode(), values


@cache
def message_type(name: str) -> MessageType:
    """The (cached) MessageType of ``fflight_msgs/msg/<name>``."""
    return MessageType(name)
