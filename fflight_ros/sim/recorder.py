"""MCAP recording in the rosbag2 layout (profile ros2, ros2msg schemas, cdr, rosbag2 metadata record).

The in-process runner and the distributed recorder write the same files: one schema
per message type (the .msg text with its nested types), one channel per topic with
its offered QoS in the channel metadata, messages stamped with sim time, and at the
end the ``rosbag2`` metadata record: ``ROS_DISTRO``, the one key rosbag2's MCAP plugin reads
from it and writes into it (rosbag2_storage_mcap/src/mcap_storage.cpp, ``get_metadata`` and
``update_metadata``; the rest it takes from the summary's Statistics, channels and schemas), and
``serialized_metadata``, the BagMetadata map with the per-topic counts as rosbags writes it.
"""
from __future__ import annotations

import os
from pathlib import Path

import yaml
from rosbags.rosbag2.metadata import dump_qos_v9

from ..config import FflightError, RecordingFailed
from .bag import bag_file, is_folder, write_metadata
from .mcap_writer import ChunkWriter
from .messages import schema
from .qos import offered_qos

__all__ = ["McapRecorder", "CHUNK_SIZE_BYTES"]

#: the rosbag2 distribution the recordings' metadata follows (QoS version 9)
ROS_DISTRO = "kilted"
#: uncompressed size of a recording's chunks: what a killed recorder or a full disk can lose
CHUNK_SIZE_BYTES = 1 << 20


def _mount_point(path: Path) -> Path:
    """The mount point of the filesystem ``path`` is on (what a full disk is named by)."""
    path = path.resolve().parent
    while not os.path.ismount(path):
        path = path.parent
    return path


def _yaml_qos(profiles) -> str:
    """The channel metadata's ``offered_qos_profiles``: the YAML text of the metadata record's list."""
    return yaml.safe_dump(dump_qos_v9(list(profiles)), sort_keys=False)


class McapRecorder:
    """Write topics of fflight_msgs types to an MCAP file.

    ``add_topic(topic, type_name[, qos])`` before the first message (``qos``: the publishers' offered
    profiles, rosbags ``Qos``; default: one publisher of the topic's QoS, sim.qos); ``write(topic, t_ns, data)``
    with CDR bytes; ``close()`` writes the rosbag2 metadata and the summary. A write the disk has no
    room for raises RecordingFailed, naming the disk; the file then holds the chunks written before it,
    and ``close()`` still gives it its summary where that fits.
    """

    def __init__(self, path: str | os.PathLike, chunk_size: int = CHUNK_SIZE_BYTES):
        path = Path(path)
        if not path.parent.is_dir():
            raise FflightError(f"{path.parent}: no such folder for the recording")
        #: a bag folder (sim/bag.py) when ``path`` does not end in .mcap, else None
        self.folder = path if is_folder(path) else None
        self.path = bag_file(path) if self.folder else path
        try:
            if self.folder:     # as `ros2 bag record`, never into a folder that holds something
                self.folder.mkdir(exist_ok=True)
                if any(self.folder.iterdir()):
                    raise FflightError(f"{self.folder}: the bag folder exists and is not empty")
            self._file = open(self.path, "wb", buffering=0)     # whole chunks reach the file at once
        except OSError as exc:
            raise FflightError(f"{self.path}: cannot write ({exc.strerror})") from None
        try:
            self._writer = ChunkWriter(self._file, chunk_size=chunk_size)
            self._writer.start(profile="ros2", library="fflight_ros")
        except BaseException:       # interrupted before the file is an MCAP: leave none
            self._file.close()
            self.path.unlink(missing_ok=True)
            if self.folder:
                self.folder.rmdir()
            raise
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._types: dict[str, str] = {}
        self._qos: dict[str, list] = {}
        self._many: dict[tuple, tuple] = {}     # write_many's topics -> their channel ids
        self._seq = 0

    def add_topic(self, topic: str, type_name: str, qos=None) -> None:
        """Register ``topic`` carrying ``fflight_msgs/msg/<type_name>`` (or a full type name, e.g. the clock's)."""
        full, text = schema(type_name)
        if full not in self._schemas:
            self._schemas[full] = self._writer.register_schema(full, "ros2msg", text.encode())
        qos = list(qos if qos is not None else offered_qos(topic))
        self._channels[topic] = self._writer.register_channel(
            topic, "cdr", self._schemas[full], {"offered_qos_profiles": _yaml_qos(qos)})
        self._types[topic] = full
        self._qos[topic] = qos

    @property
    def failed(self) -> bool:
        """A write failed (RecordingFailed was raised): the file ends at its last whole chunk."""
        return self._writer.failed is not None

    def write(self, topic: str, t_ns: int, data: bytes) -> None:
        """One message, log and publish time ``t_ns`` (sim time) [ns]."""
        self._seq += 1
        try:
            self._writer.add_message(self._channels[topic], t_ns, data, t_ns, self._seq)
        except OSError as exc:
            raise self._failed(exc) from None

    def write_many(self, topics, t_ns: int, datas) -> None:
        """Messages of one sim time ``t_ns`` [ns] in this order, as :meth:`write` of each would write them."""
        topics = topics if type(topics) is tuple else tuple(topics)
        channels = self._many.get(topics)
        if channels is None:
            channels = self._many[topics] = tuple(self._channels[t] for t in topics)
        first = self._seq + 1
        self._seq += len(datas)
        try:
            self._writer.add_messages(channels, t_ns, datas, first)
        except OSError as exc:
            raise self._failed(exc) from None

    def add_metadata(self, name: str, data: dict) -> None:
        """A metadata record (string values), e.g. the run's scenario, seed and span."""
        try:
            self._writer.add_metadata(name, {k: str(v) for k, v in data.items()})
        except OSError as exc:
            raise self._failed(exc) from None

    def _failed(self, exc: OSError) -> RecordingFailed:
        stats = self._writer.statistics
        held = (f"it holds {stats.message_count} messages up to {stats.message_end_time / 1e9:.2f} s sim time"
                if stats.message_count else "it holds no message")
        return RecordingFailed(f"recording {self.path}: {exc.strerror} on the disk of {_mount_point(self.path)}; "
                               f"{held}")

    def close(self) -> None:
        """Finish the file: its last chunk, the rosbag2 metadata record (counting the messages the file
        holds), summary, footer. After a failed write: as much of that as the disk takes, no error."""
        if self._file.closed:
            return
        try:
            if self._writer.failed is None:
                self._writer.flush()
            info = self._bag_metadata()
            self._writer.add_metadata("rosbag2", {"ROS_DISTRO": ROS_DISTRO,
                                                  "serialized_metadata": yaml.safe_dump(info, sort_keys=False)})
            self._writer.finish()
            if self.folder:
                write_metadata(self.folder, info)
        except OSError:
            pass                    # the disk full: the file ends at its last whole record (RecordingFailed said so)
        finally:
            self._file.close()

    def _bag_metadata(self) -> dict:
        """The BagMetadata map (rosbag2 Kilted, version 9) of the messages written: ``version`` at its top,
        as rosbags writes it into the ``rosbag2`` record (rosbags/rosbag2/storage_mcap.py, ``close``); a bag
        folder's metadata.yaml wraps it in ``rosbag2_bagfile_information`` (sim/bag.py)."""
        stats = self._writer.statistics
        first = stats.message_start_time
        duration = stats.message_end_time - first
        counts = {t: stats.channel_message_counts.get(c, 0) for t, c in self._channels.items()}
        info = {
            "version": 9, "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": first},
            "message_count": stats.message_count,
            "topics_with_message_count": [
                {"topic_metadata": {"name": t, "type": self._types[t], "serialization_format": "cdr",
                                    "offered_qos_profiles": dump_qos_v9(self._qos[t]),
                                    "type_description_hash": ""},
                 "message_count": n} for t, n in counts.items()],
            "compression_format": "", "compression_mode": "",
            "relative_file_paths": [self.path.name],
            "files": [{"path": self.path.name, "starting_time": {"nanoseconds_since_epoch": first},
                       "duration": {"nanoseconds": duration},
                       "message_count": stats.message_count}],
            "custom_data": {}, "ros_distro": ROS_DISTRO}
        return info

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
