"""sim/mcap_writer.py's ChunkWriter writes the file mcap's own Writer writes (zstd chunks, every
index, CRCs), and the mcap reader reads it back whole."""
import io

import numpy as np
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from fflight_ros.sim.mcap_writer import ChunkWriter


def _calls(writer) -> None:
    """Schemas, channels with metadata, metadata before and among the messages, three channels
    interleaved over many chunks, messages of every length 0-40, a log time going back."""
    rng = np.random.default_rng(7)
    writer.start(profile="ros2", library="fflight_ros")
    a = writer.register_schema("pkg/msg/A", "ros2msg", b"float64 x\n")
    b = writer.register_schema("pkg/msg/B", "ros2msg", b"string s\n")
    channels = [writer.register_channel("/a", "cdr", a, {"offered_qos_profiles": "- history: keep_last\n"}),
                writer.register_channel("/b", "cdr", b), writer.register_channel("/c", "cdr", a, {})]
    writer.add_metadata("fflight", {"seed": "1", "span_m": "59.7"})
    t = 0
    for i in range(3000):
        t += int(rng.integers(-5, 20_000_000))
        writer.add_message(channels[i % 3 if i % 7 else 1], t, rng.bytes(i % 41), t + 1, i)
        if i == 1700:
            writer.add_metadata("middle", {"k": "v"})
    writer.add_metadata("rosbag2", {"serialized_metadata": "x"})
    writer.finish()


def test_chunk_writer_writes_what_mcap_writes():
    ours, theirs = io.BytesIO(), io.BytesIO()
    _calls(ChunkWriter(ours, chunk_size=4096))
    _calls(Writer(theirs, chunk_size=4096, compression=CompressionType.ZSTD))
    assert ours.getvalue() == theirs.getvalue()
    reader = make_reader(io.BytesIO(ours.getvalue()))
    summary = reader.get_summary()
    assert summary.statistics.message_count == 3000 and summary.statistics.chunk_count > 10
    assert [m.name for m in reader.iter_metadata()] == ["fflight", "middle", "rosbag2"]
    assert sum(1 for _ in reader.iter_messages()) == 3000
