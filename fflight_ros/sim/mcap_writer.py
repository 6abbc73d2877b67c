"""An MCAP writer for many small messages: the file mcap's own ``Writer`` writes, faster.

``mcap.writer.Writer.add_message`` builds a Message record object and serialises it field by field,
about 4.6 us a message: at seventeen messages a tick that is more than the simulation's own
arithmetic. :class:`ChunkWriter` packs a message's record header, or a whole tick's records, with
one ``struct`` call into the open chunk, builds a tick's message index entries with numpy when the
chunk is full, compresses the chunk on a thread of its own (zstd releases the interpreter's lock,
so on two cores the simulation goes on meanwhile), and leaves everything else (schemas, channels,
metadata, chunk and message index records, statistics, summary, footer) to the mcap library's
record classes, laid out as ``Writer`` lays them out with its defaults (zstd chunks, every index,
CRCs): tests/test_recording.py checks that both write the same bytes for the same calls.

A test hook: with ``FFLIGHT_TEST_HOLD_COMPRESSION`` naming a path, a chunk's compression waits while
that file exists, so a test can kill the recorder with a chunk in flight (tests/test_node_faults.py).
"""
from __future__ import annotations

import os
import struct
import time
import zlib
from collections import defaultdict
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import zstandard
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Channel,
    Chunk,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)
from mcap.writer import MCAP0_MAGIC

__all__ = ["ChunkWriter", "HOLD_COMPRESSION_ENV"]

#: the test hook's environment variable (module docstring)
HOLD_COMPRESSION_ENV = "FFLIGHT_TEST_HOLD_COMPRESSION"

#: a Message record's opcode, length, channel id, sequence, log time and publish time
_MESSAGE = struct.Struct("<BQHIQQ")
_MESSAGE_FIELDS_SIZE = 2 + 4 + 8 + 8


def _message_index(channel_id: int, entries) -> bytes:
    """A MessageIndex record (mcap.records.MessageIndex's bytes) of [log time, offset, ...] (a list, or
    a uint64 array) in one call."""
    n = len(entries)
    if isinstance(entries, np.ndarray):
        head = struct.pack("<BQHI", Opcode.MESSAGE_INDEX, 2 + 4 + 8 * n, channel_id, 8 * n)
        return head + entries.astype("<u8").tobytes()
    return struct.pack(f"<BQHI{n}Q", Opcode.MESSAGE_INDEX, 2 + 4 + 8 * n, channel_id, 8 * n, *entries)


class ChunkWriter:
    """MCAP to a binary stream, zstd-compressed chunks of about ``chunk_size`` uncompressed bytes.

    ``start(profile, library)``, ``register_schema``, ``register_channel``, ``add_message``,
    ``add_metadata``, ``flush`` and ``finish`` as mcap's ``Writer`` has them. ``stream`` is a new
    unbuffered binary file (or BytesIO): the file grows a whole record or chunk (with its message
    indexes) at a time, a few milliseconds after the chunk filled (its compression). A write that fails
    (OSError: the disk is full) is undone, the file truncated to the last whole chunk, and raised by
    the call that wrote it (the next one after the compression, or flush, metadata, finish); no chunk
    follows a lost one, but metadata and ``finish`` still try (they are small, and the lost chunk
    freed its space), so the part written stays a readable MCAP with its summary. ``statistics`` and
    the summary count the chunks written.
    """

    def __init__(self, stream, chunk_size: int = 1 << 20):
        self._stream = stream
        self._chunk_size = chunk_size
        self._schemas: dict[int, Schema] = {}
        self._channels: dict[int, Channel] = {}
        self._chunk_indexes: list[ChunkIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self.statistics = Statistics(message_count=0, schema_count=0, channel_count=0, attachment_count=0,
                                     metadata_count=0, chunk_count=0, message_start_time=0, message_end_time=0,
                                     channel_message_counts=defaultdict(int))
        #: the file's length: where the next record goes
        self.size = 0
        #: the OSError that lost a chunk (None: every write went through)
        self.failed: OSError | None = None
        self._compressor = zstandard.ZstdCompressor()
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="mcap-zstd")
        self._pending = None            # (future of the compression, the chunk's bookkeeping) in flight
        self._hold = os.environ.get(HOLD_COMPRESSION_ENV)   # the test hook's file (module docstring)
        self._layouts: dict = {}        # (channels, message lengths) -> add_messages' layout
        self._new_chunk()

    def _new_chunk(self) -> None:
        self._records = bytearray()     # the open chunk's records
        self._index: dict[int, list] = {}   # channel id -> [log time, offset in the chunk, log time, ...]
        self._messages = 0
        self._start = self._end = 0
        # the calls of one set of channels written whole (see add_messages), their index entries made
        # when the chunk is finished: the channels, and each call's log time, offset and layout's offsets
        self._batch: tuple | None = None
        self._batch_set: frozenset = frozenset()
        self._times: list = []
        self._bases: list = []
        self._offsets: list = []

    def _emit(self, *parts: bytes) -> None:
        """Write ``parts`` to the file whole, or not at all (the file truncated back, the error raised)."""
        try:
            for part in parts:
                view = memoryview(part)
                while view:
                    view = view[self._stream.write(view):]
        except OSError as exc:
            self.failed = exc
            self._stream.truncate(self.size)
            self._stream.seek(self.size)
            raise
        self.size += sum(map(len, parts))

    @staticmethod
    def _record(record) -> bytes:
        builder = RecordBuilder()
        record.write(builder)
        return builder.end()

    def start(self, profile: str, library: str) -> None:
        self._emit(MCAP0_MAGIC, self._record(Header(profile=profile, library=library)))

    def _add_to_chunk(self, record) -> None:
        self._records += self._record(record)
        if len(self._records) > self._chunk_size:
            self._finish_chunk()

    def register_schema(self, name: str, encoding: str, data: bytes) -> int:
        schema = Schema(id=len(self._schemas) + 1, name=name, encoding=encoding, data=data)
        self._schemas[schema.id] = schema
        self.statistics.schema_count += 1
        self._add_to_chunk(schema)
        return schema.id

    def register_channel(self, topic: str, message_encoding: str, schema_id: int, metadata=None) -> int:
        channel = Channel(id=len(self._channels) + 1, topic=topic, message_encoding=message_encoding,
                          metadata=metadata or {}, schema_id=schema_id)
        self._channels[channel.id] = channel
        self.statistics.channel_count += 1
        self._add_to_chunk(channel)
        return channel.id

    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int, sequence: int = 0) -> None:
        if self._pending is not None and self._pending[0].done():
            self._write_pending()
        self._add_each((channel_id,), log_time, (data,), sequence, publish_time)

    def add_messages(self, channel_ids, log_time: int, datas, first_sequence: int,
                     publish_time: int | None = None) -> None:
        """Messages of one log time (and publish time: the log time by default) in this order, sequence
        numbers counting from ``first_sequence``: a tick's messages in one call. Calls on the same
        channels in the same order (an in-process run's ticks) that fit in the open chunk pack their
        records with one ``struct`` call and leave their index entries to the chunk's end."""
        publish_time = log_time if publish_time is None else publish_time
        if self._pending is not None and self._pending[0].done():
            self._write_pending()
        channels, m = tuple(channel_ids), len(datas)
        if m < 2:
            self._add_each(channels, log_time, datas, first_sequence, publish_time)
            return
        layout = self._layouts.get((channels, tuple(map(len, datas))))
        if layout is None:
            layout = self._layout(channels, datas)
        pack, args, offsets, size = layout
        records = self._records
        if len(records) + size > self._chunk_size or self._batch not in (None, channels):
            self._add_each(channels, log_time, datas, first_sequence, publish_time)
            return
        if self._messages == 0 or log_time < self._start:
            self._start = log_time
        if log_time > self._end:
            self._end = log_time
        if self._batch is None:         # the index lists its channels in the order they first appear
            for channel_id in channels:
                self._index.setdefault(channel_id, [])
            self._batch, self._batch_set = channels, frozenset(channels)
        self._times.append(log_time)
        self._bases.append(len(records))
        self._offsets.append(offsets)
        self._messages += m
        # each record's (opcode, length, channel, sequence, log time, publish time, data): the last four set
        args[3::7] = range(first_sequence, first_sequence + m)
        args[4::7] = [log_time] * m
        args[5::7] = [publish_time] * m
        args[6::7] = datas
        records += pack(*args)

    def _layout(self, channels: tuple, datas) -> tuple:
        """(Struct.pack of the records of messages on ``channels`` of these lengths, its arguments with
        each record's opcode, length and channel in place, the records' offsets from the first, their
        size) for :meth:`add_messages`, made once per set of lengths."""
        lengths = tuple(map(len, datas))
        pack = struct.Struct("<" + "".join(f"BQHIQQ{n}s" for n in lengths)).pack
        args = []
        for channel_id, n in zip(channels, lengths):
            args += (Opcode.MESSAGE, _MESSAGE_FIELDS_SIZE + n, channel_id, 0, 0, 0, b"")
        offsets = tuple(sum(_MESSAGE.size + n for n in lengths[:i]) for i in range(len(lengths)))
        layout = self._layouts[(channels, lengths)] = (pack, args, offsets, sum(lengths) + _MESSAGE.size * len(lengths))
        return layout

    def _add_each(self, channel_ids, log_time: int, datas, first_sequence: int, publish_time: int) -> None:
        """:meth:`add_messages` one message at a time, the chunk finished after the message that fills it."""
        if self._batch_set and not self._batch_set.isdisjoint(channel_ids):
            self._index_batch()         # their entries first: each channel's stay in the order written
        pack, opcode = _MESSAGE.pack, Opcode.MESSAGE
        records, index, limit = self._records, self._index, self._chunk_size
        sequence, opened = first_sequence, True
        for channel_id, data in zip(channel_ids, datas):
            if opened:      # the call's first message in this chunk: the one log time bounds the chunk
                if self._messages == 0 or log_time < self._start:
                    self._start = log_time
                if log_time > self._end:
                    self._end = log_time
                opened = False
            entries = index.get(channel_id)
            if entries is None:
                entries = index[channel_id] = []
            entries.append(log_time)
            entries.append(len(records))
            self._messages += 1
            records += pack(opcode, _MESSAGE_FIELDS_SIZE + len(data), channel_id, sequence, log_time, publish_time)
            records += data
            sequence += 1
            if len(records) > limit:
                self._finish_chunk()
                records, index, opened = self._records, self._index, True

    def _batch_entries(self) -> dict:
        """{channel id: its entries (log time, offset, ...) of the calls written whole}, uint64 arrays."""
        times = np.array(self._times, dtype=np.uint64)
        offsets = np.array(self._bases, dtype=np.uint64)[:, None] + np.array(self._offsets, dtype=np.uint64)
        out = {}
        for channel_id in dict.fromkeys(self._batch):
            columns = [i for i, c in enumerate(self._batch) if c == channel_id]
            pairs = np.empty((len(times), 2 * len(columns)), dtype=np.uint64)
            pairs[:, 0::2] = times[:, None]
            pairs[:, 1::2] = offsets[:, columns]
            out[channel_id] = pairs.ravel()
        return out

    def _index_batch(self) -> None:
        """The calls written whole into the index's lists (a call writing one of their channels one at a
        time follows them); the next whole call starts a new batch."""
        if self._times:
            for channel_id, entries in self._batch_entries().items():
                self._index[channel_id] += entries.tolist()
        self._batch, self._batch_set = None, frozenset()
        self._times, self._bases, self._offsets = [], [], []

    def add_metadata(self, name: str, data: dict) -> None:
        """A metadata record, written to the file at once (after the chunks finished before it, before
        the open chunk, as ``Writer`` does)."""
        self._write_pending()
        record = self._record(Metadata(name=name, metadata=data))
        offset = self.size
        self._emit(record)
        self.statistics.metadata_count += 1
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=len(record), name=name))

    def flush(self) -> None:
        """The open chunk to the file now (if it holds a message)."""
        self._finish_chunk()
        self._write_pending()

    def _finish_chunk(self) -> None:
        """Close the open chunk (nothing without a message): its compression starts on the writer's
        thread (zstd lets the interpreter go meanwhile), and the chunk before it, if still in flight, is
        written first. The chunk reaches the file at the next message added after its compression ends,
        or at the next metadata, flush or finish, whichever comes first."""
        if self._messages == 0:
            return
        if self.failed is not None:     # a chunk is lost: no later one, so the file holds no gap in time
            raise self.failed
        index = self._index
        if self._times:
            for channel_id, entries in self._batch_entries().items():
                index[channel_id] = (np.concatenate((np.array(index[channel_id], dtype=np.uint64), entries))
                                     if index[channel_id] else entries)
        records, n, first, last = self._records, self._messages, self._start, self._end
        self._new_chunk()               # written or lost, the next message opens a new chunk
        self._write_pending()
        self._pending = (self._pool.submit(self._compress, records), index, n, first, last)

    def _compress(self, records: bytearray) -> tuple:
        """The chunk's zstd frame (``zstandard.compress``'s bytes) and CRC, off the interpreter's lock."""
        while self._hold and os.path.exists(self._hold):
            time.sleep(0.005)
        compressed = self._compressor.multi_compress_to_buffer([records])[0].tobytes()
        return compressed, zlib.crc32(records), len(records)

    def _write_pending(self) -> None:
        """The chunk in flight to the file, with its message indexes; the statistics count it once it
        is written. A write that fails loses it (and raises)."""
        if self._pending is None:
            return
        future, index, n, first, last = self._pending
        self._pending = None
        compressed, crc, size = future.result()
        chunk = self._record(Chunk(compression="zstd", data=compressed, message_start_time=first,
                                   message_end_time=last, uncompressed_crc=crc, uncompressed_size=size))
        start = self.size
        offsets, indexes, at = {}, [], start + len(chunk)
        for channel_id, entries in index.items():
            offsets[channel_id] = at
            indexes.append(_message_index(channel_id, entries))
            at += len(indexes[-1])
        index_data = b"".join(indexes)
        self._emit(chunk, index_data)
        stats = self.statistics
        stats.chunk_count += 1
        stats.message_start_time = first if stats.message_count == 0 else min(first, stats.message_start_time)
        stats.message_end_time = max(last, stats.message_end_time)
        stats.message_count += n
        for channel_id, entries in index.items():
            stats.channel_message_counts[channel_id] += len(entries) // 2
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=first, message_end_time=last, chunk_start_offset=start,
            chunk_length=len(chunk), message_index_offsets=offsets, message_index_length=len(index_data),
            compression="zstd", compressed_size=len(compressed), uncompressed_size=size))

    def finish(self) -> None:
        """The open chunk, the data end, the summary (schemas, channels, statistics, chunk and metadata
        indexes, their offsets) and the footer; the stream stays open. After a lost chunk: the summary
        of the chunks written (an OSError again if even that does not fit)."""
        if self.failed is None:
            self._finish_chunk()
            self._write_pending()
        self._pool.shutdown()
        data_end = self._record(DataEnd(data_section_crc=0))
        summary_start = self.size + len(data_end)
        summary, offsets = RecordBuilder(), []
        groups = ((Opcode.SCHEMA, self._schemas.values()), (Opcode.CHANNEL, self._channels.values()),
                  (Opcode.STATISTICS, (self.statistics,)), (Opcode.CHUNK_INDEX, self._chunk_indexes),
                  (Opcode.ATTACHMENT_INDEX, ()), (Opcode.METADATA_INDEX, self._metadata_indexes))
        for opcode, records in groups:
            group_start = summary.count
            for record in records:
                record.write(summary)
            offsets.append(SummaryOffset(group_opcode=opcode, group_start=summary_start + group_start,
                                         group_length=summary.count - group_start))
        summary_offset_start = summary_start + summary.count
        for offset in offsets:
            offset.write(summary)
        data = summary.end()
        crc = zlib.crc32(struct.pack("<BQQQ", Opcode.FOOTER, 8 + 8 + 4, summary_start, summary_offset_start),
                         zlib.crc32(data))
        footer = self._record(Footer(summary_start=summary_start, summary_offset_start=summary_offset_start,
                                     summary_crc=crc))
        self._emit(data_end, data, footer, MCAP0_MAGIC)
