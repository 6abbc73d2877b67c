"""The .msg files of msg_defs/ are valid ROS 2 definitions: they encode and decode with mcap_ros2."""
from pathlib import Path

import pytest
from mcap_ros2._dynamic import generate_dynamic, serialize_dynamic

MSG_DIR = Path(__file__).resolve().parents[1] / "msg_defs" / "msg"
HEADER = "builtin_interfaces/Time stamp\nstring frame_id\n"
TIME = "int32 sec\nuint32 nanosec\n"
SEP = "=" * 80


def _schema(text: str) -> str:
    return f"{text}\n{SEP}\nMSG: std_msgs/Header\n{HEADER}\n{SEP}\nMSG: builtin_interfaces/Time\n{TIME}"


@pytest.mark.parametrize("path", sorted(MSG_DIR.glob("*.msg")), ids=lambda p: p.stem)
def test_round_trip(path):
    name = f"fflight_msgs/msg/{path.stem}"
    text = path.read_text()
    fields = [line.split("#")[0].split() for line in text.splitlines()]
    fields = [f for f in fields if f]
    assert fields[0] == ["std_msgs/Header", "header"] and fields[1] == ["uint64", "tick"]
    msg = {"header": {"stamp": {"sec": 12, "nanosec": 340000000}, "frame_id": "ned"}, "tick": 617}
    for ftype, fname in fields[2:]:
        msg[fname] = "leader" if ftype == "string" else 1.5
    data = serialize_dynamic(name, _schema(text))[name](msg)
    decoded = generate_dynamic(name, _schema(text))[name](data)
    for key, value in msg.items():
        if key != "header":
            assert getattr(decoded, key) == value
    assert decoded.header.stamp.nanosec == 340000000


@pytest.mark.parametrize("path", sorted(MSG_DIR.glob("*.msg")), ids=lambda p: p.stem)
def test_fast_codec_matches_mcap_ros2(path):
    from fflight_ros.sim.messages import message_type, schema_text
    mt = message_type(path.stem)
    name = mt.full_name
    values = [("follower" if ftype == "string" else (123456789 if ftype == "uint64" else -0.1 * i))
              for i, (ftype, _) in enumerate(mt.fields)]
    for frame in ("ned", "follower/base_link", ""):
        ours = mt.pack(7, 20000000, frame, values)
        msg = {"header": {"stamp": {"sec": 7, "nanosec": 20000000}, "frame_id": frame}}
        msg.update(dict(zip(mt.field_names, values)))
        theirs = serialize_dynamic(name, schema_text(path.stem))[name](msg)
        assert ours == theirs
        assert mt.unpack(ours) == (7, 20000000, frame, values)
