"""The .msg files of msg_defs/ are valid ROS 2 definitions: they encode and decode with mcap_ros2,
and our struct codec writes the same bytes (nested fflight_msgs types included)."""
from pathlib import Path

import pytest
from mcap_ros2._dynamic import generate_dynamic, serialize_dynamic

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


def test_nested_type_is_expanded_in_place():
    """LinkFrame carries a whole AircraftState (its own header and tick: when the leader measured it)."""
    frame, state = message_type("LinkFrame"), message_type("AircraftState")
    nested = [n for n in frame.field_names if n.startswith("leader.")]
    assert nested[:3] == ["leader.header.stamp.sec", "leader.header.stamp.nanosec", "leader.header.frame_id"]
    assert [n.removeprefix("leader.") for n in nested[3:]] == list(state.field_names)
    assert "MSG: fflight_msgs/AircraftState" in schema_text("LinkFrame")
