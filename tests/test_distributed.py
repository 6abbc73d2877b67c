"""System tests: the node processes on this session's private ROS domain (localhost only), checked
through their MCAP recordings against the in-process runner.

One scenario (es_nominal for 20 s, formation-hold and the ES supervisor in its approach, over
a faulty air-to-air link: latency, jitter, dropouts, bursts, corruption, and a blackout long
enough to stop the ES and retreat, then recover) runs in-process, distributed with one process
per node, and composed; every recorded topic must hold the same bytes tick for tick.
"""
import contextlib
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader

from fflight_ros.nodes.graph import GRAPH, RECORDED_TOPICS, TICK_TOPICS

from processes import alive, children, messages, wait_for_ticks
from runs import count, record

FFLIGHT = str(Path(sys.executable).parent / "fflight")
DURATION_S = 20.0
TICKS = 1000
#: es_nominal's lines plus every kind of link fault within the 20 s
FAULTY = (Path(__file__).resolve().parents[1] / "config" / "scenarios" / "es_nominal.yaml").read_text() + """
link: {latency_ticks: 10, jitter_ticks: 3, dropout_probability: 0.2, burst_rate_per_s: 0.1, burst_duration_s: 0.3,
       corruption_probability: 0.02, blackouts: [{start_s: 8.0, duration_s: 2.0}]}
"""


@pytest.fixture(scope="module")
def faulty(tmp_path_factory):
    path = tmp_path_factory.mktemp("scenario") / "es_nominal_faulty_link.yaml"
    path.write_text(FAULTY)
    return path



def _launch(tmp_path, scenario, name, *extra, timeout=600):
    bag = tmp_path / f"{name}.mcap"
    p = subprocess.run([FFLIGHT, "launch", str(scenario), "--duration", str(DURATION_S), "--bag", str(bag),
                        "--quiet", *extra], capture_output=True, text=True, timeout=timeout)
    return p, bag


@pytest.fixture(scope="module")
def in_process(models, tmp_path_factory, faulty):
    path = tmp_path_factory.mktemp("inproc") / "es_nominal.mcap"
    record(str(faulty), str(path), {"duration_s": DURATION_S}, models)
    return messages(path)


def test_the_faults_happen(in_process):
    """The shared run exercises the receiver: rejections, extrapolation, a lost link, the retreat."""
    from fflight_ros.sim.topics import decode
    diag = [decode("/follower/link_diagnostics", d)[1] for _, d in in_process["/follower/link_diagnostics"]]
    modes = {decode("/follower/es_status", d)[1].mode for _, d in in_process["/follower/es_status"]}
    assert {"ok", "extrapolating", "lost", "recovering"} <= {x.status for x in diag}
    assert diag[-1].rejected_nonfinite + diag[-1].rejected_range > 0 and diag[-1].rejected_stale > 0
    assert "link_lost" in modes


@pytest.fixture(scope="module")
def distributed(tmp_path_factory, faulty):
    p, bag = _launch(tmp_path_factory.mktemp("dist"), faulty, "processes")
    assert p.returncode == 0, p.stderr[-2000:]
    return p, bag


def test_distributed_lockstep_equals_in_process(in_process, distributed):
    _, bag = distributed
    got = messages(bag)
    for topic in RECORDED_TOPICS:
        assert len(got[topic]) == count(topic, TICKS), topic   # no message lost: one per tick (the markers' 5 Hz)
        assert got[topic] == in_process[topic], topic       # same bytes, same stamps


def test_composed_equals_in_process(in_process, tmp_path, faulty):
    p, bag = _launch(tmp_path, faulty, "composed", "--composed")
    assert p.returncode == 0, p.stderr[-2000:]
    got = messages(bag)
    for topic in RECORDED_TOPICS:
        assert got[topic] == in_process[topic], topic


def test_recording_opens_in_independent_readers(distributed):
    """rosbags and mcap + mcap_ros2 read every message; rosbag2 metadata, QoS, every node said ready."""
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    _, bag = distributed
    with open(bag, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert {c.topic for c in summary.channels.values()} >= set(RECORDED_TOPICS)
        assert all("offered_qos_profiles" in c.metadata for c in summary.channels.values())
        assert all(s.encoding == "ros2msg" for s in summary.schemas.values())
        assert "rosbag2" in {m.name for m in reader.iter_metadata()}
        ready = set()
        n = 0
        for _, channel, _, decoded in reader.iter_decoded_messages():
            n += 1
            if channel.topic == "/fflight/events" and decoded.event == "ready":
                ready.add(decoded.node)
    assert ready == set(GRAPH)
    store = get_typestore(Stores.LATEST)
    with Reader(bag) as r:
        types = {}
        for c in r.connections:
            types.update(get_types_from_msg(c.msgdef.data, c.msgtype))
        store.register(types)
        count = sum(1 for c, _, raw in r.messages() if store.deserialize_cdr(raw, c.msgtype) is not None)
        assert count == n == r.message_count


def test_launch_prints_the_report(distributed):
    p, _ = distributed
    assert re.search(r"recorded .* \(1000 ticks, real-time factor [0-9.]+x\)", p.stdout)
    assert "follower_thrust_mean_kN" in p.stdout


def test_realtime_mode_is_paced_by_the_wall_clock(tmp_path):
    bag = tmp_path / "rt.mcap"
    p = subprocess.run([FFLIGHT, "launch", "es_nominal", "--duration", "3", "--mode", "realtime", "--bag", str(bag),
                        "--quiet"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    rtf = float(re.search(r"real-time factor ([0-9.]+)x", p.stdout).group(1))
    assert 0.9 <= rtf <= 1.02
    assert len(messages(bag)["/follower/command"]) == 150


@contextlib.contextmanager
def _replaying(bag, subscriptions, *replay_args):
    """(executor, player): a probe node with raw ``subscriptions`` {topic: callback} on a private
    Context, and `fflight replay BAG REPLAY_ARGS` running; the player killed if still running, and the
    probe torn down, on leaving."""
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node

    from fflight_ros.nodes.base import msg_class
    from fflight_ros.nodes.player import REPLAY_QOS
    from fflight_ros.sim.topics import topic_type
    context = rclpy.Context()
    rclpy.init(context=context)
    node = Node("replay_probe", context=context)
    ex = EventsExecutor(context=context)
    ex.add_node(node)
    for topic, callback in subscriptions.items():
        node.create_subscription(msg_class(topic_type(topic)), topic, callback, REPLAY_QOS, raw=True)
    player = subprocess.Popen([FFLIGHT, "replay", str(bag), *replay_args], stderr=subprocess.PIPE, text=True)
    try:
        yield ex, player
    finally:
        if player.poll() is None:
            player.kill()
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_replay_republishes_every_message(distributed):
    """`fflight replay` into a raw subscriber on every data topic and /clock: the same bytes in the same
    order (the recording's /rosout and /fflight/events are the run's logs, not the graph's data)."""
    _, bag = distributed
    recorded = {t: m for t, m in messages(bag).items() if t in RECORDED_TOPICS}
    got = {t: [] for t in RECORDED_TOPICS}
    with _replaying(bag, {t: got[t].append for t in RECORDED_TOPICS}, "--rate", "10",
                    "--wait-subscribers", "1") as (ex, player):
        # wait while messages keep coming (a slow or loaded machine delivers them late, not never):
        # 120 s for the player to start, then 30 s without a message means the rest are lost
        expected, n, quiet_since = sum(map(len, recorded.values())), 0, time.monotonic()
        while n < expected and time.monotonic() - quiet_since < (30.0 if n else 120.0):
            ex.spin_once(timeout_sec=0.1)
            now = sum(map(len, got.values()))
            if now > n:
                n, quiet_since = now, time.monotonic()
        assert player.wait(timeout=60) == 0, player.stderr.read()
    for t in RECORDED_TOPICS:
        assert got[t] == [data for _, data in recorded[t]], t


def test_replay_offers_the_recorded_qos(distributed):
    """`fflight replay` offers each topic's recorded QoS (nodes/player.replay_qos, rosbag2's
    adapt_offer_to_recorded_offers): the player's publishers, as the graph reports them, have the
    reliability and durability the recorded publishers offered; /rosout and /fflight/events, transient
    local in the recording, reach a transient-local subscriber that joins after they were published."""
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    from fflight_ros.nodes.base import msg_class
    from fflight_ros.sim.report import open_recording, recorded_offers
    from fflight_ros.sim.topics import EVENTS_TOPIC, ROSOUT_TOPIC
    _, bag = distributed
    offers = recorded_offers(bag)
    types, _ = open_recording(bag)
    latched = (ROSOUT_TOPIC, EVENTS_TOPIC)
    assert all(o["durability"] == "transient_local" for t in latched for o in offers[t])
    context = rclpy.Context()
    rclpy.init(context=context)
    node = Node("qos_probe", context=context)
    ex = EventsExecutor(context=context)
    ex.add_node(node)
    # at a tenth of real time the 20 s recording plays for 200 s: the checks below finish well within it
    player = subprocess.Popen([FFLIGHT, "replay", str(bag), "--rate", "0.1"], stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120.0
        def player_offers(topic):      # every node offers /rosout: the probe's own is not the player's
            return [i for i in node.get_publishers_info_by_topic(topic) if i.node_name == "player"]
        while time.monotonic() < deadline and not all(player_offers(t) for t in types):
            ex.spin_once(timeout_sec=0.2)
        for topic in types:     # on /rosout the player's own log publisher is there too, offering the same
            for info in player_offers(topic):
                assert info.qos_profile.reliability.name.lower() == offers[topic][0]["reliability"], topic
                assert info.qos_profile.durability.name.lower() == offers[topic][0]["durability"], topic
        ex.spin_once(timeout_sec=3.0)      # the player publishes its first /rosout and event messages
        got = {t: [] for t in latched}
        late = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
        for t in latched:
            node.create_subscription(msg_class(types[t]), t, got[t].append, late, raw=True)
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline and not all(got.values()):
            ex.spin_once(timeout_sec=0.2)
        assert all(got.values()), {t: len(v) for t, v in got.items()}
    finally:
        player.kill()
        player.wait()
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_replay_loops_and_stops_on_ctrl_c(distributed):
    """`fflight replay --fast --loop` plays the recording again from its start, pass after pass (the
    replayed /clock returns to 0), until SIGINT, which it takes at once: the timer gives the executor
    back between turns."""
    from fflight_ros.sim.topics import header_ns
    _, bag = distributed
    stamps = []
    with _replaying(bag, {"/clock": lambda d: stamps.append(header_ns(d))}, "--fast", "--loop",
                    "--wait-subscribers", "1") as (ex, player):
        deadline = time.monotonic() + 120.0
        while len(stamps) < 2 * TICKS + 10 and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.1)
        player.send_signal(signal.SIGINT)
        t0 = time.monotonic()
        player.wait(timeout=30)
        stopped_in = time.monotonic() - t0
    assert len(stamps) >= 2 * TICKS + 10
    restarts = [i for i in range(1, len(stamps)) if stamps[i] < stamps[i - 1]]
    assert restarts and stamps[restarts[0]] == 0 and restarts[0] == TICKS
    assert stopped_in < 5.0


@pytest.mark.parametrize("when", ["starting", "running"])
def test_ctrl_c_leaves_no_process_and_a_finalized_recording(tmp_path, when):
    """SIGINT to the launcher (a terminal's Ctrl-C) while the nodes start or mid-run: exit 130, every node
    gone, and the MCAP, if the recorder had opened it, has its summary."""
    bag = tmp_path / "interrupted.mcap"
    launcher = subprocess.Popen([FFLIGHT, "launch", "es_nominal", "--bag", str(bag), "--quiet"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        if when == "running":
            wait_for_ticks(bag, time.monotonic() + 120, launcher)
            kids = children(launcher.pid)
        else:
            # as soon as every node's process exists (they are still importing rclpy and starting):
            # a fixed 3 s found none yet on a loaded machine
            deadline = time.monotonic() + 60.0
            while len(kids := children(launcher.pid)) < len(GRAPH) and time.monotonic() < deadline:
                time.sleep(0.1)
        launcher.send_signal(signal.SIGINT)
        _, err = launcher.communicate(timeout=30)
        assert launcher.returncode == 130 and "interrupted" in err
        assert len(kids) == len(GRAPH) and not any(alive(k) for k in kids)     # none orphaned
    finally:
        if launcher.poll() is None:
            launcher.kill()
    if when == "starting" and not bag.exists():
        return
    with open(bag, "rb") as fh:
        summary = make_reader(fh).get_summary()
    assert summary is not None
    if when == "running":
        # each topic holds every tick from the first up to where it stopped, and lockstep keeps them
        # within a tick of each other (tick k+1 starts only after command k)
        got = messages(bag)
        dt_ns = 20_000_000
        counts = []
        for topic in TICK_TOPICS:
            stamps = [t for t, _ in got[topic]]
            assert stamps == [k * dt_ns for k in range(len(stamps))], topic
            counts.append(len(stamps))
        assert 0 < min(counts) and max(counts) - min(counts) <= 2 and max(counts) < 75000


def test_two_runs_at_once_do_not_see_each_other(tmp_path):
    """With no ROS_DOMAIN_ID set each launch picks a free domain of its own: both runs are whole and equal."""
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    cmds = [[FFLIGHT, "launch", "es_nominal", "--duration", "4", "--bag", str(tmp_path / f"{i}.mcap"), "--quiet"]
            for i in (1, 2)]
    procs = [subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env) for c in cmds]
    outs = [p.communicate(timeout=300) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [e[-1000:] for _, e in outs]
    domains = [re.search(r"on ROS domain (\d+)", o).group(1) for o, _ in outs]
    assert domains[0] != domains[1]
    a, b = messages(tmp_path / "1.mcap"), messages(tmp_path / "2.mcap")
    for topic in RECORDED_TOPICS:
        assert len(a[topic]) == count(topic, 200) and a[topic] == b[topic], topic   # nobody heard the other run


#: the formations flown at once on one domain: (namespace, seed, composed)
FORMATIONS = (("f1", 1, False), ("f2", 2, True), ("f3", 3, True), ("f4", 4, True))


def test_four_formations_share_one_domain_under_namespaces(models, tmp_path, faulty):
    """Four launches at once on this session's domain, /f1 (nine processes) and /f2-/f4 (composed, each its
    own seed): each recording holds its own run, byte for byte the in-process one with the namespace's
    frame ids (f1/map, f1/leader/base_link, ...), under its namespace, and only its own nodes' log; no two
    transform trees share a frame."""
    from rclpy.serialization import deserialize_message

    from fflight_ros.nodes.base import msg_class
    reference = {ns: messages(record(str(faulty), str(tmp_path / f"in_process_{ns}.mcap"),
                                     {"duration_s": DURATION_S, "seed": seed}, models, namespace=ns)[0])
                 for ns, seed, _ in FORMATIONS}
    cmds = [[FFLIGHT, "launch", str(faulty), "--duration", str(DURATION_S), "--bag", str(tmp_path / f"{ns}.mcap"),
             "--quiet", "--namespace", ns, "--seed", str(seed), *(["--composed"] if composed else [])]
            for ns, seed, composed in FORMATIONS]
    procs = [subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for c in cmds]
    outs = [p.communicate(timeout=900) for p in procs]
    # whole: the clock's start-up timeout names the nodes it still waits for
    assert [p.returncode for p in procs] == [0] * len(FORMATIONS), "\n".join(
        f"--- /{ns}: exit {p.returncode}, stderr:\n{err}" for (ns, _, _), p, (_, err) in zip(FORMATIONS, procs, outs))
    frames = {}
    for ns, _, _ in FORMATIONS:
        got = messages(tmp_path / f"{ns}.mcap")
        for topic in RECORDED_TOPICS:
            assert got[f"/{ns}{topic}"] == reference[ns][topic], (ns, topic)
        loggers = {deserialize_message(d, msg_class("rcl_interfaces/msg/Log")).name for _, d in got["/rosout"]}
        assert loggers == {f"{ns}.{n}" for n in GRAPH}, ns
        tree = [deserialize_message(d, msg_class("tf2_msgs/msg/TFMessage")).transforms
                for topic in ("/tf", "/tf_static") for _, d in got[f"/{ns}{topic}"]]
        frames[ns] = {f for ts in tree for t in ts for f in (t.header.frame_id, t.child_frame_id)}
        assert frames[ns] and all(f.startswith(f"{ns}/") for f in frames[ns]), ns
    names = [ns for ns, _, _ in FORMATIONS]
    assert all(not frames[a] & frames[b] for i, a in enumerate(names) for b in names[i + 1:])


def test_topic_tools_on_a_live_graph(distributed):
    """`fflight topic list|echo|hz` against a replay of the recording (a live graph of every topic)."""
    _, bag = distributed
    # at half speed the replay lasts 40 s: longer than the three commands take, even on a slow day
    player = subprocess.Popen([FFLIGHT, "replay", str(bag), "--rate", "0.5"], stderr=subprocess.DEVNULL)
    try:
        listed = subprocess.run([FFLIGHT, "topic", "list", "--wait", "3"], capture_output=True, text=True,
                                timeout=60)
        assert listed.returncode == 0
        assert "/follower/state [fflight_msgs/msg/AircraftState]" in listed.stdout
        assert "/clock [rosgraph_msgs/msg/Clock]" in listed.stdout
        echo = subprocess.run([FFLIGHT, "topic", "echo", "/follower/separation", "--count", "2", "--wait", "15"],
                              capture_output=True, text=True, timeout=60)
        assert echo.returncode == 0 and echo.stdout.count("---") == 2
        assert "frame_id: 'leader/track'" in echo.stdout and "eta_b: " in echo.stdout
        hz = subprocess.run([FFLIGHT, "topic", "hz", "/follower/command", "--duration", "3.5", "--wait", "15"],
                            capture_output=True, text=True, timeout=60)
        rates = [int(m) for m in re.findall(r": (\d+) msg/s", hz.stdout)]
        assert hz.returncode == 0 and rates and 20 <= max(rates) <= 30      # replayed at 0.5x: 25 Hz
    finally:
        player.send_signal(signal.SIGINT)
        player.wait(timeout=10)


def test_log_is_recorded_with_the_es_mode_changes(distributed):
    """/rosout is recorded (rcl_interfaces/msg/Log, readable by rosbags), and the ES supervisor's log
    names each of its mode changes at the tick the recorded /follower/es_status shows it; the link's
    status changes likewise, from /follower/link_diagnostics."""
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    from fflight_ros.sim.topics import decode
    _, bag = distributed
    store = get_typestore(Stores.LATEST)
    with Reader(bag) as r:
        logs = [store.deserialize_cdr(raw, c.msgtype) for c, _, raw in r.messages()
                if c.topic == "/rosout"]
    said = {}
    for log in logs:
        m = re.fullmatch(r"tick (\d+): (ES mode|link) \S+ -> (\S+)", log.msg)
        if m:
            said.setdefault(m.group(2), set()).add((int(m.group(1)), m.group(3)))
    got = messages(bag)
    for what, topic, field in (("ES mode", "/follower/es_status", "mode"),
                               ("link", "/follower/link_diagnostics", "status")):
        values = [decode(topic, d) for _, d in got[topic]]
        changes = {(k, getattr(v, field)) for i, (k, v) in enumerate(values)
                   if i == 0 or getattr(values[i - 1][1], field) != getattr(v, field)}
        assert len(changes) >= 2 and said.get(what) == changes, what
    assert any(log.name == "clock" and "started" in log.msg for log in logs)
