"""The recordings' QoS as rosbag2 reads it, and as the graph's publishers offer it.

A recording's ``rosbag2`` metadata record holds ``ROS_DISTRO``, the one key rosbag2's MCAP plugin
reads from it (rosbag2_storage_mcap/src/mcap_storage.cpp, ``get_metadata``), and ``serialized_metadata``,
the BagMetadata map with ``version`` at its top, as rosbags writes it (rosbags/rosbag2/storage_mcap.py).
rosbag2 (Kilted) reads a recording's QoS by these rules:
* the BagMetadata map (rosbag2_storage/include/rosbag2_storage/yaml.hpp,
  ``convert<TopicMetadata>::decode``): from version 9 on, each topic's ``offered_qos_profiles``
  is a YAML sequence of profiles (before 9, a string holding one);
* each MCAP channel's ``offered_qos_profiles`` metadata: the same sequence as YAML text
  (rosbag2_storage/src/rosbag2_storage/qos.cpp, ``to_rclcpp_qos_vector``).
A profile (qos.cpp, ``convert<Rosbag2QoS>::decode``): ``history`` an integer or a policy name;
from version 9 on ``reliability``, ``durability`` and ``liveliness`` policy names, read by
rmw's ``rmw_qos_*_policy_from_str`` (rmw/src/qos_string_conversions.c), which turn anything
else, an integer among them, into UNKNOWN; ``depth`` an integer; ``deadline``, ``lifespan`` and
``liveliness_lease_duration`` maps of ``sec`` and ``nsec``; ``avoid_ros_namespace_conventions``
a boolean.
"""
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader

from fflight_ros.nodes.graph import GRAPH, RECORDED_TOPICS
from fflight_ros.sim.report import SUMMARY_TOPICS, recording_metadata
from fflight_ros.sim.topics import EVENTS_TOPIC, ROSOUT_TOPIC

from runs import record

FFLIGHT = str(Path(sys.executable).parent / "fflight")

#: rmw_qos_*_policy_from_str's names (anything else reads as UNKNOWN)
POLICY_NAMES = {
    "history": {"system_default", "keep_last", "keep_all"},
    "reliability": {"system_default", "reliable", "best_effort", "best_available"},
    "durability": {"system_default", "transient_local", "volatile", "best_available"},
    "liveliness": {"system_default", "automatic", "manual_by_topic", "best_available"},
}
DURATIONS = ("deadline", "lifespan", "liveliness_lease_duration")


def _profile(node: dict) -> tuple:
    """One profile decoded by rosbag2's rules for version 9: (history, depth, reliability, durability,
    deadline, lifespan, liveliness, lease, avoid), the policies as names, 'unknown' for what rmw does not
    name, the durations as (sec, nsec)."""
    def name(policy):
        value = node[policy]
        if policy == "history" and isinstance(value, int):
            return {0: "system_default", 1: "keep_last", 2: "keep_all"}.get(value, "unknown")
        assert isinstance(value, str), (policy, value)      # an integer here is UNKNOWN from version 9
        return value if value in POLICY_NAMES[policy] else "unknown"

    for key in DURATIONS:
        assert set(node[key]) == {"sec", "nsec"} and all(isinstance(v, int) for v in node[key].values())
    assert isinstance(node["depth"], int) and isinstance(node["avoid_ros_namespace_conventions"], bool)
    return (name("history"), node["depth"], name("reliability"), name("durability"),
            *((node[k]["sec"], node[k]["nsec"]) for k in DURATIONS[:2]), name("liveliness"),
            (node[DURATIONS[2]]["sec"], node[DURATIONS[2]]["nsec"]), node["avoid_ros_namespace_conventions"])


def recorded_qos(path) -> dict:
    """{topic: sorted decoded profiles} from the metadata record, asserting the channels say the same."""
    record = recording_metadata(path)["rosbag2"]
    assert record["ROS_DISTRO"] == "kilted"           # what mcap_storage.cpp's get_metadata reads of it
    info = yaml.safe_load(record["serialized_metadata"])
    assert info["version"] == 9 and info["ros_distro"] == "kilted"
    meta = {}
    for entry in info["topics_with_message_count"]:
        topic = entry["topic_metadata"]
        assert isinstance(topic["offered_qos_profiles"], list), topic["name"]
        meta[topic["name"]] = sorted(_profile(p) for p in topic["offered_qos_profiles"])
    with open(path, "rb") as fh:
        channels = make_reader(fh).get_summary().channels.values()
    for c in channels:
        text = c.metadata["offered_qos_profiles"]
        assert sorted(_profile(p) for p in yaml.safe_load(text)) == meta[c.topic], c.topic
    assert {c.topic for c in channels} == set(meta)
    return meta


def _live(profile) -> tuple:
    """An rclpy QoSProfile as the graph reports it, in the form of _profile."""
    def rmw_time(d):
        return divmod(d.nanoseconds, 10**9)
    return (profile.history.name.lower(), profile.depth, profile.reliability.name.lower(),
            profile.durability.name.lower(), rmw_time(profile.deadline), rmw_time(profile.lifespan),
            profile.liveliness.name.lower(), rmw_time(profile.liveliness_lease_duration),
            profile.avoid_ros_namespace_conventions)


def test_in_process_recording_reads_as_rosbag2_reads_it(tmp_path):
    """Every topic of an in-process recording: a version 9 QoS list with named, known policies, the
    channel's copy equal to the metadata record's, reliable and volatile (the data topics' offer)."""
    path = tmp_path / "hold.mcap"
    record("hold_light", str(path), {"duration_s": 2.0, "warmup_s": 0.0}, topics=SUMMARY_TOPICS)
    qos = recorded_qos(path)
    assert set(qos) == {"/clock", *SUMMARY_TOPICS}
    for topic, profiles in qos.items():
        assert len(profiles) == 1 and profiles[0][2:4] == ("reliable", "volatile"), topic


def test_distributed_recording_states_what_the_publishers_offer(tmp_path):
    """A launched graph: each recorded topic's QoS in the recording equals, profile for profile, what
    its publishers offer as the graph reports them (``get_publishers_info_by_topic``), the events'
    one transient-local offer per node, the log's (/rosout) one per logger with rcl's 10 s lifespan."""
    import rclpy
    from rclpy.node import Node

    bag = tmp_path / "graph.mcap"
    launch = subprocess.Popen([FFLIGHT, "launch", "es_nominal", "--duration", "60", "--bag", str(bag), "--quiet"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    context = rclpy.Context()
    rclpy.init(context=context)
    probe = Node("qos_probe", context=context)
    topics = (*RECORDED_TOPICS, EVENTS_TOPIC, ROSOUT_TOPIC)
    # the log: every node's logger, the launcher's and this probe's
    want = {t: len(GRAPH) if t == EVENTS_TOPIC else len(GRAPH) + 2 if t == ROSOUT_TOPIC else 1 for t in topics}
    live = {}
    try:
        deadline = time.monotonic() + 120.0
        while time.monotonic() < deadline and launch.poll() is None:
            live = {t: sorted(_live(i.qos_profile) for i in probe.get_publishers_info_by_topic(t)) for t in topics}
            if all(len(live[t]) == want[t] for t in topics):
                break
            time.sleep(0.2)
        _, err = launch.communicate(timeout=300)
    finally:
        if launch.poll() is None:
            launch.send_signal(signal.SIGINT)
            launch.wait(timeout=30)
        probe.destroy_node()
        rclpy.try_shutdown(context=context)
    assert launch.returncode == 0, err[-2000:]
    assert {t: len(p) for t, p in live.items()} == want
    recorded = recorded_qos(bag)
    for topic in topics:
        assert recorded[topic] == live[topic], topic
    assert recorded[EVENTS_TOPIC][0][3] == "transient_local" and recorded["/clock"][0][3] == "volatile"
    assert recorded[ROSOUT_TOPIC][0][3] == "transient_local" and recorded[ROSOUT_TOPIC][0][5] == (10, 0)


@pytest.mark.parametrize("bad", [1, "RELIABLE"])
def test_a_policy_rmw_does_not_name_reads_as_unknown(bad):
    """The rule the recordings must pass: an integer or an unknown name is not a policy (version 9)."""
    node = {"history": "keep_last", "depth": 10, "reliability": bad, "durability": "volatile",
            "deadline": {"sec": 0, "nsec": 0}, "lifespan": {"sec": 0, "nsec": 0}, "liveliness": "automatic",
            "liveliness_lease_duration": {"sec": 0, "nsec": 0}, "avoid_ros_namespace_conventions": False}
    if isinstance(bad, int):
        with pytest.raises(AssertionError):
            _profile(node)
    else:
        assert _profile(node)[2] == "unknown"
