"""sim/mcap_writer.py's ChunkWriter writes the file mcap's own Writer writes (zstd chunks, every
index, CRCs), and the mcap reader reads it back whole."""
import errno
import io

import numpy as np
import pytest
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


def _ticks_written(ticks, channels: int, together: bool) -> bytes:
    """The file of ``ticks`` ([(channel, data) of the tick], [(channel, data) added alone after it]),
    20 ms apart, on ``channels`` channels: each tick with one add_messages or an add_message each."""
    out = io.BytesIO()
    w = ChunkWriter(out, chunk_size=4096)
    w.start(profile="ros2", library="fflight_ros")
    s = w.register_schema("pkg/msg/A", "ros2msg", b"float64 x\n")
    for c in range(channels):
        w.register_channel(f"/{c}", "cdr", s)
    seq = 1
    for k, (tick, alone) in enumerate(ticks):
        t = k * 20_000_000
        if together:
            w.add_messages([c for c, _ in tick], t, [d for _, d in tick], seq)
        else:
            for i, (c, d) in enumerate(tick):
                w.add_message(c, t, d, t, seq + i)
        seq += len(tick)
        for c, d in alone:
            w.add_message(c, t, d, t, seq)
            seq += 1
    w.finish()
    return out.getvalue()


def test_ticks_on_fixed_channels_added_together_are_the_messages_added_one_by_one():
    """add_messages of the same channels tick after tick (packed whole, indexed at the chunk's end),
    between messages added alone on other channels and on theirs, writes what add_message of each
    writes, over many chunks. The tick: channels 1-5 in the same order (one twice), lengths that vary
    a little (the strings); every third tick a message on channel 6 (the odometry), every seventh one
    on channel 2 again (a channel of the tick, alone)."""
    rng = np.random.default_rng(5)
    ticks = [([(c, rng.bytes(40 + 8 * c + int(rng.integers(0, 3)))) for c in (1, 2, 3, 4, 2, 5)],
              [(6, rng.bytes(100))] * (k % 3 == 0) + [(2, rng.bytes(30))] * (k % 7 == 0)) for k in range(3000)]
    ours = _ticks_written(ticks, 6, together=True)
    assert ours == _ticks_written(ticks, 6, together=False)
    assert make_reader(io.BytesIO(ours)).get_summary().statistics.chunk_count > 100


def test_messages_added_together_are_the_messages_added_one_by_one():
    """add_messages (one log time, many channels: the in-process run's tick) writes what add_message of
    each writes, chunk boundaries falling inside a call included."""
    rng = np.random.default_rng(3)
    ticks = [([(int(rng.integers(1, 4)), rng.bytes(int(rng.integers(0, 300)))) for _ in range(14)], [])
             for _ in range(400)]
    ours = _ticks_written(ticks, 3, together=True)
    assert ours == _ticks_written(ticks, 3, together=False)
    assert make_reader(io.BytesIO(ours)).get_summary().statistics.chunk_count > 100


class _SmallDisk(io.BytesIO):
    """A file on a disk with room for ``capacity`` bytes: a write past it writes what fits, then the
    next one fails as a full disk does (ENOSPC)."""

    def __init__(self, capacity: int):
        super().__init__()
        self.capacity = capacity

    def write(self, data) -> int:
        room = self.capacity - self.tell()
        if room <= 0:
            raise OSError(errno.ENOSPC, "No space left on device")
        return super().write(bytes(data)[:room])


def test_a_full_disk_loses_the_chunk_being_written_and_keeps_a_readable_file():
    """The chunk that does not fit is undone (the file cut back to the last whole chunk), and the
    summary of the chunks written still goes in: the file reads whole, with those messages alone."""
    ours = ChunkWriter(io.BytesIO(), chunk_size=4096)
    _calls(ours)
    full_size = ours.size
    disk = _SmallDisk(full_size // 2)
    writer = ChunkWriter(disk, chunk_size=4096)
    with pytest.raises(OSError) as exc:
        _calls(writer)
    assert exc.value.errno == errno.ENOSPC and writer.failed is exc.value
    kept = writer.size
    assert len(disk.getvalue()) == kept < full_size // 2
    disk.capacity = kept + 100_000            # the lost chunk's space back: room for the summary
    writer.finish()
    reader = make_reader(io.BytesIO(disk.getvalue()))
    stats = reader.get_summary().statistics
    got = list(reader.iter_messages())
    assert 0 < len(got) == stats.message_count < 3000
    assert stats.chunk_count == len(reader.get_summary().chunk_indexes)
    assert sum(stats.channel_message_counts.values()) == len(got)


def test_a_disk_without_room_for_the_summary_keeps_the_whole_chunks():
    """No room left even for the summary: finish fails too, and the file ends at the last whole chunk,
    every message of which a stream reader reads."""
    from mcap.exceptions import EndOfFile
    from mcap.records import Message
    from mcap.stream_reader import StreamReader
    whole = ChunkWriter(io.BytesIO(), chunk_size=4096)
    _calls(whole)
    disk = _SmallDisk(whole.size // 2)
    writer = ChunkWriter(disk, chunk_size=4096)
    with pytest.raises(OSError):
        _calls(writer)
    disk.capacity = writer.size
    with pytest.raises(OSError):
        writer.finish()
    assert len(disk.getvalue()) == writer.size
    n = 0
    with pytest.raises(EndOfFile):            # the stream ends after the last chunk's message indexes
        for record in StreamReader(io.BytesIO(disk.getvalue()), skip_magic=False).records:
            n += isinstance(record, Message)
    assert n == writer.statistics.message_count > 0
