"""The soak benchmark's checks (nodes/soak.py) see what they are for: a lost or reordered message on
any recorded topic, and memory that keeps growing after the first minutes. (The soak itself, hours of
flight, is a benchmark: `fflight bench --soak`, figures in docs/faults.md.)"""
from fflight_ros.nodes.soak import expected_ticks, memory_growth, message_order
from fflight_ros.sim.recorder import McapRecorder
from fflight_ros.sim.standard import TF_STATIC_TOPIC
from fflight_ros.sim.topics import CLOCK_TOPIC, encode_clock, topic_type

DT_NS = 20_000_000


def test_message_order_counts_lost_and_reordered_messages(tmp_path):
    """A run recorded from tick 0 to tick 49: a reordered and a lost /clock, a lost viewer message, a
    duplicate; a topic that starts late, one that stops early, one with no message at all; /tf_static's one
    message at the first tick. Every miss is counted, at either end as in between."""
    path = tmp_path / "soak.mcap"
    clock = [0, 1, 2, 4, 3, 5, 6, *range(8, 50)]  # tick 3 arrives after tick 4; 7 never
    odom = [0, 10, 30, 40, 40]                     # the viewers' 20 is lost, 40 comes twice
    with McapRecorder(path, chunk_size=200) as rec:
        for topic in (CLOCK_TOPIC, "/leader/odom", "/follower/state", "/leader/state", "/follower/demand",
                      TF_STATIC_TOPIC):
            rec.add_topic(topic, topic_type(topic))
        for k in clock:
            rec.write(CLOCK_TOPIC, k * DT_NS, encode_clock(k, DT_NS))
        for k in odom:
            rec.write("/leader/odom", k * DT_NS, b"\0" * 8)
        for k in range(50):
            rec.write("/follower/state", k * DT_NS, b"\0" * 8)
        for k in range(5, 50):                      # starts late
            rec.write("/leader/state", k * DT_NS, b"\0" * 8)
        for k in range(45):                         # stops early
            rec.write("/follower/demand", k * DT_NS, b"\0" * 8)
        rec.write(TF_STATIC_TOPIC, 0, b"\0" * 8)
    got = message_order(path, DT_NS, 0, 49)
    assert got[CLOCK_TOPIC] == {"messages": 49, "lost": 1, "out_of_order": 1, "unexpected": 0}
    assert got["/leader/odom"] == {"messages": 5, "lost": 1, "out_of_order": 1, "unexpected": 1}
    assert got["/follower/state"] == {"messages": 50, "lost": 0, "out_of_order": 0, "unexpected": 0}
    assert got["/leader/state"] == {"messages": 45, "lost": 5, "out_of_order": 0, "unexpected": 0}
    assert got["/follower/demand"] == {"messages": 45, "lost": 5, "out_of_order": 0, "unexpected": 0}
    assert got["/follower/command"] == {"messages": 0, "lost": 50, "out_of_order": 0, "unexpected": 0}
    assert got["/follower/odom"]["lost"] == 5 and got[TF_STATIC_TOPIC]["lost"] == 0


def test_expected_ticks_of_a_run_recorded_after_its_warm_up():
    """From tick 13 to tick 57: every tick, the viewers' multiples of ten, /tf_static at tick 13 only."""
    assert list(expected_ticks("/follower/state", 13, 57)) == list(range(13, 58))
    assert list(expected_ticks("/leader/odom", 13, 57)) == [20, 30, 40, 50]
    assert list(expected_ticks(TF_STATIC_TOPIC, 13, 57)) == [13]


def test_memory_growth_counts_from_the_settled_sample():
    samples = [(0.0, 50_000), (300.0, 200_000), (600.0, 210_000), (3600.0, 212_000), (7200.0, 220_500)]
    got = memory_growth(samples, settle_s=600.0)
    assert got["rss_at_settle_kb"] == 210_000 and got["rss_max_kb"] == 220_500
    assert abs(got["growth_pct"] - 5.0) < 1e-12
    assert memory_growth(samples[:2], settle_s=600.0)["growth_pct"] is None
