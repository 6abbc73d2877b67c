"""The soak benchmark's checks (nodes/soak.py) see what they are for: a lost or reordered message on
any recorded topic, and memory that keeps growing after the first minutes. (The soak itself, hours of
flight, is a benchmark: `fflight bench --soak`, figures in docs/faults.md.)"""
from fflight_ros.nodes.soak import memory_growth, message_order
from fflight_ros.sim.recorder import McapRecorder
from fflight_ros.sim.topics import CLOCK_TOPIC, encode_clock, topic_type

DT_NS = 20_000_000


def test_message_order_counts_lost_and_reordered_messages(tmp_path):
    path = tmp_path / "soak.mcap"
    clock = [0, 1, 2, 4, 3, 5, 6, 8]              # tick 3 arrives after tick 4; 7 never
    odom = [0, 10, 30, 40]                         # the viewers' 20 is lost
    with McapRecorder(path, chunk_size=200) as rec:
        for topic in (CLOCK_TOPIC, "/leader/odom", "/follower/state"):
            rec.add_topic(topic, topic_type(topic))
        for k in clock:
            rec.write(CLOCK_TOPIC, k * DT_NS, encode_clock(k, DT_NS))
        for k in odom:
            rec.write("/leader/odom", k * DT_NS, b"\0" * 8)
        for k in range(50):
            rec.write("/follower/state", k * DT_NS, b"\0" * 8)
    got = message_order(path, DT_NS)
    assert got[CLOCK_TOPIC] == {"messages": 8, "lost": 1, "out_of_order": 1}
    assert got["/leader/odom"] == {"messages": 4, "lost": 1, "out_of_order": 0}
    assert got["/follower/state"] == {"messages": 50, "lost": 0, "out_of_order": 0}
    assert got["/follower/command"] == {"messages": 0, "lost": 0, "out_of_order": 0}


def test_memory_growth_counts_from_the_settled_sample():
    samples = [(0.0, 50_000), (300.0, 200_000), (600.0, 210_000), (3600.0, 212_000), (7200.0, 220_500)]
    got = memory_growth(samples, settle_s=600.0)
    assert got["rss_at_settle_kb"] == 210_000 and got["rss_max_kb"] == 220_500
    assert abs(got["growth_pct"] - 5.0) < 1e-12
    assert memory_growth(samples[:2], settle_s=600.0)["growth_pct"] is None
