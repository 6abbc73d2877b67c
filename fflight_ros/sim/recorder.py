"""MCAP recording in the rosbag2 layout (profile ros2, ros2msg schemas, cdr, rosbag2 metadata record).

The in-process runner and the distributed recorder write the same files: one schema
per message type (the .msg text with its nested types), one channel per topic with
its offered QoS in the channel metadata, messages stamped with sim time, and at the
end the ``rosbag2`` metadata record with the per-topic counts.
"""
from __future__ import annotations

import os
from pathlib import Path

import yaml
from rosbags.rosbag2.metadata import dump_qos_v9

from ..config import FflightError
from .mcap_writer import ChunkWriter
from .messages import schema
from .qos import offered_qos

__all__ = ["McapRecorder"]


def _yaml_qos(profiles) -> str:
    """The channel metadata's ``offered_qos_profiles``: the YAML text of the metadata record's list."""
    return yaml.safe_dump(dump_qos_v9(list(profiles)), sort_keys=False)


class McapRecorder:
    """Write topics of fflight_msgs types to an MCAP file.

    ``add_topic(topic, type_name[, qos])`` before the first message (``qos``: the publishers' offered
    profiles, rosbags ``Qos``; default: one publisher of the topic's QoS, sim.qos); ``write(topic, t_ns, data)``
    with CDR bytes; ``close()`` writes the rosbag2 metadata and the summary.
    """

    def __init__(self, path: str | os.PathLike, chunk_size: int = 1 << 20):
        self.path = Path(path)
        if not self.path.parent.is_dir():
            raise FflightError(f"{self.path.parent}: no such folder for the recording")
        try:
            self._file = open(self.path, "wb")
        except OSError as exc:
            raise FflightError(f"{self.path}: cannot write ({exc.strerror})") from None
        try:
            self._writer = ChunkWriter(self._file, chunk_size=chunk_size)
            self._writer.start(profile="ros2", library="fflight_ros")
        except BaseException:       # interrupted before the file is an MCAP: leave none
            self._file.close()
            self.path.unlink(missing_ok=True)
            raise
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._types: dict[str, str] = {}
        self._qos: dict[str, list] = {}
        self._counts: dict[str, int] = {}
        self._first = None
        self._last = 0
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
        self._counts[topic] = 0

    def write(self, topic: str, t_ns: int, data: bytes) -> None:
        """One message, log and publish time ``t_ns`` (sim time) [ns]."""
        self._seq += 1
        self._writer.add_message(self._channels[topic], t_ns, data, t_ns, self._seq)
        self._counts[topic] += 1
        if self._first is None:
            self._first = t_ns
        self._last = t_ns

    def add_metadata(self, name: str, data: dict) -> None:
        """A metadata record (string values), e.g. the run's scenario, seed and span."""
        self._writer.add_metadata(name, {k: str(v) for k, v in data.items()})

    @property
    def counts(self) -> dict:
        return dict(self._counts)

    def close(self) -> None:
        """Finish the file: rosbag2 metadata record, summary, footer."""
        if self._file.closed:
            return
        first = self._first or 0
        info = {"rosbag2_bagfile_information": {
            "version": 9, "storage_identifier": "mcap",
            "duration": {"nanoseconds": self._last - first},
            "starting_time": {"nanoseconds_since_epoch": first},
            "message_count": sum(self._counts.values()),
            "topics_with_message_count": [
                {"topic_metadata": {"name": t, "type": self._types[t], "serialization_format": "cdr",
                                    "offered_qos_profiles": dump_qos_v9(self._qos[t]),
                                    "type_description_hash": ""},
                 "message_count": n} for t, n in self._counts.items()],
            "compression_format": "", "compression_mode": "",
            "relative_file_paths": [self.path.name],
            "files": [{"path": self.path.name, "starting_time": {"nanoseconds_since_epoch": first},
                       "duration": {"nanoseconds": self._last - first},
                       "message_count": sum(self._counts.values())}],
            "custom_data": {}, "ros_distro": "kilted"}}
        self._writer.add_metadata("rosbag2", {"serialized_metadata": yaml.safe_dump(info, sort_keys=False)})
        self._writer.finish()
        self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
