"""The .msg files of msg_defs/ are valid ROS 2 definitions: they encode and decode with mcap_ros2,
and our struct codec writes the same bytes (nested fflight_msgs types included)."""
from pathlib import Path

import numpy as np
import pytest
from mcap_ros2._dynamic import generate_dynamic, serialize_dynamic

from fflight_ros.config import FflightError
from fflight_ros.sim.messages import message_type, schema_text

MSG_DIR = Path(__file__).resolve().parents[1] / "msg_defs" / "msg"
MSGS = sorted(MSG_DIR.glob("*.msg"))


def _sample(ftype: str, i: int, text: str = "follower"):
    return {"string": text, "uint64": 123456789 + i, "bool": i % 2 == 1, "int32": -i,
            "uint32": i}.get(ftype, -0.1 * i)


def _nested(names, values) -> dict:
    """{'a.b': v} -> {'a': {'b': v}} (mcap_ros2 takes nested messages as nested dicts)."""
    out: dict = {}
    for name, value in zip(names, values):
        *path, last = name.split(".")
        d = out
        for p in path:
            d = d.setdefault(p, {})
        d[last] = value
    return out


def _get(msg, dotted: str):
    for part in dotted.split("."):
        msg = getattr(msg, part)
    return msg


@pytest.mark.parametrize("path", MSGS, ids=lambda p: p.stem)
def test_round_trip(path):
    """mcap_ros2 reads what it writes from our schema text; every field comes back."""
    mt = message_type(path.stem)
    assert mt.fields[0] == ("uint64", "tick")
    values = [_sample(t, i) for i, (t, _) in enumerate(mt.fields)]
    msg = {"header": {"stamp": {"sec": 12, "nanosec": 340000000}, "frame_id": "ned"}}
    msg.update(_nested(mt.field_names, values))
    data = serialize_dynamic(mt.full_name, schema_text(path.stem))[mt.full_name](msg)
    decoded = generate_dynamic(mt.full_name, schema_text(path.stem))[mt.full_name](data)
    for name, value in zip(mt.field_names, values):
        assert _get(decoded, name) == value
    assert decoded.header.stamp.nanosec == 340000000


@pytest.mark.parametrize("path", MSGS, ids=lambda p: p.stem)
def test_fast_codec_matches_mcap_ros2(path):
    """Same bytes as mcap_ros2 for every string length modulo 8 (alignment after a string depends on it)."""
    mt = message_type(path.stem)
    name = mt.full_name
    for j, frame in enumerate(("ned", "follower/base_link", "", "ab", "abcdefg", "a", "abcde", "abcdef")):
        values = [_sample(t, i, "x" * ((i + j) % 9)) for i, (t, _) in enumerate(mt.fields)]
        ours = mt.pack(7, 20000000, frame, values)
        msg = {"header": {"stamp": {"sec": 7, "nanosec": 20000000}, "frame_id": frame}}
        msg.update(_nested(mt.field_names, values))
        theirs = serialize_dynamic(name, schema_text(path.stem))[name](msg)
        # ours is padded to a multiple of 4 bytes, as DDS sends a payload; mcap_ros2 does not pad
        assert ours[:len(theirs)] == theirs and len(ours) % 4 == 0 and set(ours[len(theirs):]) <= {0}
        assert mt.unpack(ours) == mt.unpack(theirs) == (7, 20000000, frame, values)


@pytest.mark.parametrize("path", MSGS, ids=lambda p: p.stem)
def test_columns_equal_unpacking_each(path):
    """unpack_columns (how a report reads a topic) gives what unpack gives message by message, over
    mixed layouts: string lengths 0-8 (several sharing one message size), NaNs, payloads padded to
    4 bytes (ours) and not (mcap_ros2's)."""
    mt = message_type(path.stem)
    name = mt.full_name
    encode = serialize_dynamic(name, schema_text(path.stem))[name]
    datas = []
    for j in range(60):
        values = [_sample(t, i + j, "x" * ((i + j // 3) % 9)) for i, (t, _) in enumerate(mt.fields)]
        if j % 7 == 0:
            values = [float("nan") if t == "float64" else v for (t, _), v in zip(mt.fields, values)]
        if j % 4 == 3:
            msg = {"header": {"stamp": {"sec": j, "nanosec": 0}, "frame_id": "ned"}}
            msg.update(_nested(mt.field_names, values))
            datas.append(encode(msg))
        else:
            datas.append(mt.pack(j, 0, "ned", values))
    columns = mt.unpack_columns(datas)
    each = [mt.unpack(d)[3] for d in datas]
    for k, (ftype, field) in enumerate(mt.fields):
        expected = [v[k] for v in each]
        if ftype == "string":
            assert list(columns[field]) == expected, field
        else:
            np.testing.assert_array_equal(columns[field], np.array(expected, dtype=float), err_msg=field)
    with pytest.raises(FflightError, match="not a little-endian CDR"):
        mt.unpack_columns([datas[0], b"\x00\x00" + datas[0][2:]])             # one not CDR little endian
    assert all(len(c) == 0 for c in mt.unpack_columns([]).values()) and set(mt.unpack_columns([])) == set(columns)


def test_nested_type_is_expanded_in_place():
    """LinkFrame carries a whole AircraftState (its own header and tick: when the leader measured it)."""
    frame, state = message_type("LinkFrame"), message_type("AircraftState")
    nested = [n for n in frame.field_names if n.startswith("leader.")]
    assert nested[:3] == ["leader.header.stamp.sec", "leader.header.stamp.nanosec", "leader.header.frame_id"]
    assert [n.removeprefix("leader.") for n in nested[3:]] == list(state.field_names)
    assert "MSG: fflight_msgs/AircraftState" in schema_text("LinkFrame")


@pytest.mark.parametrize("path", MSGS, ids=lambda p: p.stem)
def test_reader_places_fields_by_name(path):
    """reader (the nodes' read) gives each named group's values as unpack does, a group of one name
    as the value itself, for every frame length modulo 8 and strings of every length modulo 9."""
    mt = message_type(path.stem)
    strings = [n for t, n in mt.fields if t == "string"]
    for j, frame in enumerate(("ned", "", "ab", "abcdefg", "a", "abcde", "abcdef", "follower/base_link")):
        samples = (_sample(t, i + j, "x" * ((i + j) % 9)) for i, (t, _) in enumerate(mt.fields))
        values = dict(zip(mt.field_names, samples))
        expected = mt.pack(3, 5, frame, list(values.values()))
        names = list(reversed(mt.field_names))
        groups = [(mt.field_names[-1],), tuple(names[:3]), *([tuple(strings)] if strings else [])]
        read = mt.reader(*groups)(expected)
        assert read[0] == values[mt.field_names[-1]]
        assert read[1] == tuple(values[n] for n in names[:3])
        if strings:
            assert read[2] == (tuple(values[n] for n in strings) if len(strings) > 1 else values[strings[0]])
    with pytest.raises(FflightError, match="no field 'nope'"):
        mt.reader(("nope",))
    with pytest.raises(FflightError, match="not a little-endian CDR"):
        mt.reader(("tick",))(b"\x00\x00" + expected[2:])


@pytest.mark.parametrize("path", MSGS, ids=lambda p: p.stem)
def test_tick_packer_writes_what_pack_writes(path):
    """tick_packer (the in-process recording's write) gives pack's bytes, for every frame length modulo
    8 and string lengths modulo 9, with no constant, the strings before the data constant (the one-call
    layout), or every third field constant (runs between them, strings variable); and refuses values
    out of field order."""
    mt = message_type(path.stem)
    if mt.field_names[0] != "tick":
        with pytest.raises(FflightError, match="not the tick and then"):
            mt.tick_packer("ned", mt.field_names)
        return
    leading = 1
    while leading < len(mt.field_names) and mt.fields[leading][0] == "string":
        leading += 1
    choices = ((), mt.field_names[1:leading], mt.field_names[1::3])
    for j, frame in enumerate(("ned", "", "ab", "abcdefg", "a", "abcde", "abcdef", "follower/base_link")):
        for fixed in choices:
            names = [n for n in mt.field_names[1:] if n not in fixed]
            pack, constant = None, {}
            for shift in range(9):      # one packer, every string length modulo 9 (layouts made and reused)
                samples = (_sample(t, i + j, "x" * ((i + j + shift) % 9)) for i, (t, _) in enumerate(mt.fields))
                values = {**dict(zip(mt.field_names, samples)), **constant}   # constants keep their values
                if pack is None:
                    constant = {n: values[n] for n in fixed}
                    pack = mt.tick_packer(frame, names, constant)
                expected = mt.pack(3, 5, frame, list(values.values()))
                assert pack(3, 5, values["tick"], [values[n] for n in names]) == expected, (fixed, shift)
    with pytest.raises(FflightError, match="not the tick and then"):
        mt.tick_packer("ned", (*mt.field_names[2:], mt.field_names[1]))


def test_every_topic_decodes_to_what_was_encoded():
    """topics.decode inverts topics.encode for every data topic of a flown tick (the objects the nodes
    exchange), and encoding the decoded object gives the same bytes."""
    from fflight_ros.sim.runner import Formation
    from fflight_ros.sim.scenario import load_scenario
    from fflight_ros.sim.setup import Models
    from fflight_ros.sim.topics import TOPICS, decode, encode, tick_messages
    models = Models()
    f = Formation(models, load_scenario("es_nominal", models.dir))
    for _ in range(3):
        out = f.tick()
    for topic, data in tick_messages(out.tick, f.dt_ns, out, tuple(TOPICS)):
        k, obj = decode(topic, data)
        assert k == out.tick
        if topic == "/follower/wake_loads":     # the message holds the increments, not the loads
            continue
        assert encode(topic, k, f.dt_ns, obj) == data, topic
