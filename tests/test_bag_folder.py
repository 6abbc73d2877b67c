"""A recording as a rosbag2 bag folder (`--bag NAME`, no .mcap suffix): NAME/NAME_0.mcap and metadata.yaml.

metadata.yaml is read as rosbag2 reads it: MetadataIO::read_metadata takes the one key
``rosbag2_bagfile_information`` (rosbag2_storage/src/rosbag2_storage/metadata_io.cpp), and
``convert<BagMetadata>::decode`` (rosbag2_storage/include/rosbag2_storage/yaml.hpp) reads ``version``,
``storage_identifier``, ``duration.nanoseconds``, ``starting_time.nanoseconds_since_epoch``,
``message_count``, ``topics_with_message_count`` and ``relative_file_paths``; from version 3
``compression_format`` and ``compression_mode``, from 5 ``files`` (path, starting_time, duration,
message_count), from 6 ``custom_data`` (a string map), from 8 ``ros_distro``.
"""
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader

from fflight_ros.sim.report import SUMMARY_TOPICS, summarize

from runs import record

FFLIGHT = str(Path(sys.executable).parent / "fflight")


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    path = tmp_path_factory.mktemp("bags") / "hold"
    record("hold_light", str(path), {"duration_s": 2.0, "warmup_s": 0.0}, topics=SUMMARY_TOPICS)
    return path


def _statistics(mcap: Path):
    with open(mcap, "rb") as fh:
        summary = make_reader(fh).get_summary()
    by_id = {c.id: c.topic for c in summary.channels.values()}
    return summary.statistics, {by_id[i]: n for i, n in summary.statistics.channel_message_counts.items()}


def test_the_folder_holds_the_mcap_and_its_metadata(folder):
    """NAME/NAME_0.mcap and metadata.yaml, nothing else; every field rosbag2 decodes for version 9, of
    its type, the counts and times those of the MCAP's Statistics record."""
    assert sorted(p.name for p in folder.iterdir()) == ["hold_0.mcap", "metadata.yaml"]
    doc = yaml.safe_load((folder / "metadata.yaml").read_text())
    assert list(doc) == ["rosbag2_bagfile_information"]
    info = doc["rosbag2_bagfile_information"]
    stats, counts = _statistics(folder / "hold_0.mcap")
    assert info["version"] == 9 and info["storage_identifier"] == "mcap" and info["ros_distro"] == "kilted"
    assert info["relative_file_paths"] == ["hold_0.mcap"]
    assert info["message_count"] == stats.message_count
    assert info["starting_time"] == {"nanoseconds_since_epoch": stats.message_start_time}
    assert info["duration"] == {"nanoseconds": stats.message_end_time - stats.message_start_time}
    assert {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]} == counts
    for t in info["topics_with_message_count"]:
        assert {"name", "type", "serialization_format", "offered_qos_profiles",
                "type_description_hash"} <= set(t["topic_metadata"])
    assert info["compression_format"] == "" and info["compression_mode"] == ""
    (f,) = info["files"]
    assert f == {"path": "hold_0.mcap", "starting_time": info["starting_time"], "duration": info["duration"],
                 "message_count": stats.message_count}
    assert isinstance(info["custom_data"], dict)


def test_rosbags_opens_the_folder_with_the_mcaps_counts(folder):
    """rosbags' own rosbag2 reader opens the folder (through its metadata.yaml) and counts, per topic,
    what the MCAP's Statistics record counts."""
    from rosbags.rosbag2 import Reader
    _, counts = _statistics(folder / "hold_0.mcap")
    with Reader(folder) as reader:
        assert {c.topic: c.msgcount for c in reader.connections} == counts
        assert reader.message_count == sum(counts.values())


def test_report_takes_the_folder(folder):
    """`fflight report` of the folder is the report of its MCAP file."""
    assert summarize(folder) == summarize(folder / "hold_0.mcap")
    out = subprocess.run([FFLIGHT, "report", str(folder), "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


def test_a_folder_that_holds_something_is_refused(folder):
    """As `ros2 bag record`: no recording into a folder that is not empty; one line, exit status 2, the
    folder unchanged."""
    before = {p.name: p.stat().st_mtime_ns for p in folder.iterdir()}
    out = subprocess.run([FFLIGHT, "run", "hold_light", "--in-process", "--duration", "1", "--bag", str(folder)],
                         capture_output=True, text=True)
    assert out.returncode == 2 and out.stderr.strip() == f"fflight: error: {folder}: the bag folder exists and " \
        "is not empty"
    assert {p.name: p.stat().st_mtime_ns for p in folder.iterdir()} == before
