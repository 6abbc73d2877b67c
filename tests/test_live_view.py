"""The live view (nodes/live_view.py): `fflight launch --foxglove PORT` serves every topic over the Foxglove
WebSocket protocol, and a client that is not ours (``websockets`` speaking the protocol as foxglove-sdk
publishes it: subprotocol "foxglove.sdk.v1"; the server's JSON "advertise" lists the channels, the client's
JSON "subscribe" names the ones it wants, and each message comes as a binary frame: opcode 1, the
subscription id (uint32), the log time (uint64, little endian), the payload) gets the recording's bytes."""
import asyncio
import json
import socket
import struct
import subprocess
import sys
from pathlib import Path

from mcap.reader import make_reader

from fflight_ros.nodes.graph import RECORDED_TOPICS

from processes import messages

FFLIGHT = str(Path(sys.executable).parent / "fflight")
WATCHED = ("/follower/odom", "/follower/state")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


async def _watch(port: int, launch: subprocess.Popen) -> tuple[dict, dict]:
    """(advertised channels by topic, {topic: [(log time, payload)]} of WATCHED) until the launch ends."""
    import websockets
    for _ in range(600):            # the launcher starts the server once the nodes are spawned
        try:
            ws = await websockets.connect(f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1"], max_size=None)
            break
        except OSError:
            await asyncio.sleep(0.1)
    channels, got, subscribed = {}, {t: [] for t in WATCHED}, {}
    async with ws:
        while launch.poll() is None:
            try:
                frame = await asyncio.wait_for(ws.recv(), timeout=0.5)
            except (TimeoutError, websockets.ConnectionClosed):
                continue
            if isinstance(frame, str):
                op = json.loads(frame)
                if op["op"] == "advertise":
                    for c in op["channels"]:
                        channels[c["topic"]] = c
                        if c["topic"] in WATCHED:
                            subscribed[len(subscribed) + 1] = c["topic"]
                            await ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                                {"id": len(subscribed), "channelId": c["id"]}]}))
            elif frame[0] == 1:
                sub, log_time = struct.unpack_from("<IQ", frame, 1)
                got[subscribed[sub]].append((log_time, bytes(frame[13:])))
    return channels, got


def test_a_foxglove_client_gets_the_recordings_bytes(tmp_path):
    """A realtime launch with --foxglove: every recorded topic is advertised with the recording's schema
    (ros2msg) and cdr; /follower/odom and /follower/state arrive, each message at its sim time with the
    bytes the recorder wrote for that tick."""
    port, bag = _free_port(), tmp_path / "live.mcap"
    launch = subprocess.Popen([FFLIGHT, "launch", "es_nominal", "--mode", "realtime", "--duration", "8", "--quiet",
                               "--bag", str(bag), "--foxglove", str(port)], stderr=subprocess.PIPE, text=True)
    try:
        channels, got = asyncio.run(_watch(port, launch))
        assert launch.wait(timeout=120) == 0, launch.stderr.read()
    finally:
        if launch.poll() is None:
            launch.kill()
            launch.wait()
    with open(bag, "rb") as fh:
        summary = make_reader(fh).get_summary()
    recorded_schema = {c.topic: summary.schemas[c.schema_id] for c in summary.channels.values()}
    assert set(RECORDED_TOPICS) <= set(channels)
    for topic in RECORDED_TOPICS:
        c = channels[topic]
        assert (c["encoding"], c["schemaEncoding"]) == ("cdr", "ros2msg"), topic
        assert (c["schemaName"], c["schema"]) == (recorded_schema[topic].name,
                                                  recorded_schema[topic].data.decode()), topic
    recorded = messages(bag)
    for topic in WATCHED:
        assert len(got[topic]) >= 20, topic         # 8 s of a 50 Hz (state) and 5 Hz (odometry) topic
        by_time = dict(recorded[topic])
        for log_time, payload in got[topic]:
            if log_time in by_time:                 # the warm-up's ticks reach the view, not the recording
                assert payload == by_time[log_time], (topic, log_time)
        assert sum(t in by_time for t, _ in got[topic]) >= 20, topic
