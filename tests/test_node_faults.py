"""Faults of the process graph (docs/faults.md, "Process faults"): any node killed, the recorder killed,
the recording's disk full, and the isolation a launch gives itself.

Each test starts `fflight launch es_nominal` (nine processes) and breaks it mid-run.
"""
import fcntl
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from fflight_ros.nodes.graph import GRAPH
from fflight_ros.sim.recorder import CHUNK_SIZE_BYTES

from processes import alive, child, children, environment, messages, wait_for_ticks
from runs import record

FFLIGHT = str(Path(sys.executable).parent / "fflight")
#: the variables that isolate a ROS 2 run; a user's shell may have none of them
ISOLATION = ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOCALHOST_ONLY", "ROS_STATIC_PEERS")
#: the launcher must have stopped everything this long [s] after the kill: a functional bound (a loaded
#: machine must not break it); how fast it stops is `fflight bench --kills N` (docs/faults.md)
STOPPED_WITHIN_S = 30.0
#: a Message record's bytes besides its data (opcode, length, channel, sequence, two times)
MESSAGE_RECORD_BYTES = 1 + 8 + 2 + 4 + 8 + 8


def _launch(bag, env=None) -> subprocess.Popen:
    return subprocess.Popen([FFLIGHT, "launch", "es_nominal", "--bag", str(bag), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def _node(launcher, name, deadline) -> int:
    while time.monotonic() < deadline:
        pid = child(launcher.pid, name)
        if pid is not None:
            return pid
        time.sleep(0.2)
    raise AssertionError(f"node {name} did not start")


@pytest.mark.parametrize("node", list(GRAPH))
def test_killed_node_stops_everything(tmp_path, node):
    """kill -9 of each node mid-run, from a shell without any ROS isolation variable: every node ran
    with localhost-only discovery on a domain the launcher holds for itself; the launcher exits 1
    naming the node, no child is left, and the recording reads (finalized, or the recorder's own: up
    to its last whole chunk)."""
    bag = tmp_path / "killed.mcap"
    launcher = _launch(bag, {k: v for k, v in os.environ.items() if k not in ISOLATION})
    try:
        deadline = time.monotonic() + 120
        victim = _node(launcher, node, deadline)
        wait_for_ticks(bag, deadline, launcher)
        kids = children(launcher.pid)
        envs = [environment(k) for k in kids]
        assert {e.get("ROS_AUTOMATIC_DISCOVERY_RANGE") for e in envs} == {"LOCALHOST"}
        (domain,) = {e["ROS_DOMAIN_ID"] for e in envs}
        assert domain != os.environ["ROS_DOMAIN_ID"]                 # not this session's
        with open(Path(tempfile.gettempdir()) / f"fflight-domain-{domain}.lock", "w") as lock:
            with pytest.raises(BlockingIOError):                      # held by the launcher
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.kill(victim, signal.SIGKILL)
        _, err = launcher.communicate(timeout=STOPPED_WITHIN_S)
    finally:
        if launcher.poll() is None:
            launcher.kill()
    assert launcher.returncode == 1 and f"node '{node}' exited with status -9" in err, err[-500:]
    assert f"on ROS domain {domain}" in err and "Traceback" not in err
    assert len(kids) == len(GRAPH) and not any(alive(k) for k in kids)
    if node == "recorder":
        assert len(_read_until_cut(bag)) > 10_000
    else:
        got = messages(bag)
        assert 0 < len(got["/follower/command"]) < 75000


def _read_until_cut(path) -> list:
    """(topic, log time, data) of every message a stream reader reads before the file ends."""
    from mcap.exceptions import EndOfFile
    from mcap.records import Channel, Message
    from mcap.stream_reader import StreamReader
    topics, out = {}, []
    with open(path, "rb") as fh:
        try:
            for item in StreamReader(fh, skip_magic=False).records:
                if isinstance(item, Channel):
                    topics[item.id] = item.topic
                elif isinstance(item, Message):
                    out.append((topics[item.channel_id], item.log_time, item.data))
        except EndOfFile:        # no summary: the file ends after its last whole chunk
            pass
    return out


def test_launcher_ends_a_run_whose_clock_is_silent():
    """The launcher's own watchdog: a run not started, or a clock not heard, for the clock's own timeout
    and WATCHDOG_MARGIN_S more (its process stuck, so it cannot report) is overdue, naming what is
    missing; a run whose clock runs on another host, or that is done, is never overdue here."""
    from fflight_ros.nodes.clock import STALL_S, START_TIMEOUT_S
    from fflight_ros.nodes.launch import WATCHDOG_MARGIN_S, Launch

    launch = Launch("es_nominal", Path("x.mcap"))
    launch.ready = set(GRAPH) - {"clock", "formation_hold"}
    start_bound = START_TIMEOUT_S + WATCHDOG_MARGIN_S
    assert launch._overdue(100.0 + start_bound - 0.1, 100.0) == ""
    late = launch._overdue(100.0 + start_bound + 0.1, 100.0)
    assert late == f'not started after {start_bound:.0f} s (no "ready" from: clock, formation_hold)'
    launch.t_started = launch.t_heard = 500.0
    launch.tick = 1234
    stall_bound = STALL_S + WATCHDOG_MARGIN_S
    assert launch._overdue(500.0 + stall_bound - 0.1, 100.0) == ""
    late = launch._overdue(500.0 + stall_bound + 0.1, 100.0)
    assert late == f"no word from the clock for {stall_bound:.0f} s after tick 1234"
    launch.done = 1500
    assert launch._overdue(1e6, 100.0) == ""
    elsewhere = Launch("es_nominal", Path("x.mcap"), nodes=[n for n in GRAPH if n != "clock"])
    assert elsewhere._overdue(1e6, 100.0) == ""


def test_dead_participants_shared_memory_is_removed_and_the_living_kept(tmp_path):
    """`remove_dead_files` (docs/faults.md): a segment or port whose lock file nobody holds goes with its
    data and mutex files; a held one, or one younger than MIN_AGE_S (being created), stays."""
    from fflight_ros.nodes.shm import MIN_AGE_S, remove_dead_files

    def make(name, age_s):
        paths = [tmp_path / name, tmp_path / f"{name}_el"]
        if "port" in name:
            paths.append(tmp_path / f"sem.{name}_mutex")
        for p in paths:
            p.write_bytes(b"x")
            os.utime(p, (now - age_s, now - age_s))
        return paths

    now = time.time()
    dead = make("fastdds_0123456789abcdef", 60.0) + make("fastdds_port7411", 60.0)
    young = make("fastdds_fedcba9876543210", MIN_AGE_S / 2)
    living = make("fastdds_port7413", 60.0)
    other = [tmp_path / "fastdds_notours_el", tmp_path / "sem.other"]
    for p in other:
        p.write_bytes(b"x")
    with open(tmp_path / "fastdds_port7413_el", "rb") as held:
        fcntl.flock(held, fcntl.LOCK_SH)        # as a living participant holds its port
        assert remove_dead_files(tmp_path, now) == 2
    assert not any(p.exists() for p in dead)
    assert all(p.exists() for p in young + living + other)


def _kill_recorder_with_the_graph_still(tmp_path, env=None, hold=None) -> tuple:
    """Launch es_nominal; once two chunks are in the file (``hold``: then create that file, so that the
    next chunk's compression waits) let 200 ticks more pass (``hold``: 600, a full chunk held and part
    of the next), stop the clock, let the ticks in flight be answered and recorded, kill -9 the
    recorder. (bag, the last tick's time [ns], the file's size when ``hold`` was created and at the end)."""
    import rclpy
    from rclpy.experimental import EventsExecutor

    from fflight_ros.nodes.base import DATA_QOS, msg_class, ros_name
    from fflight_ros.sim.topics import CLOCK_TOPIC, CLOCK_TYPE, header_ns
    bag = tmp_path / "recorder_killed.mcap"
    context = rclpy.Context()
    rclpy.init(context=context)
    probe = rclpy.create_node("probe", context=context)
    clock_ns = []
    probe.create_subscription(msg_class(CLOCK_TYPE), ros_name(CLOCK_TOPIC), lambda d: clock_ns.append(header_ns(d)),
                              DATA_QOS, raw=True)
    executor = EventsExecutor(context=context)
    executor.add_node(probe)
    launcher = _launch(bag, env)
    clock, held_size = None, None
    try:
        deadline = time.monotonic() + 120
        recorder, clock = _node(launcher, "recorder", deadline), _node(launcher, "clock", deadline)
        while time.monotonic() < deadline and not (bag.exists() and bag.stat().st_size > 500_000):
            executor.spin_once(timeout_sec=0.1)
        # two chunks are in the file (it grows a chunk at a time)
        if hold is not None:
            hold.touch()
            held_size = bag.stat().st_size
        flushed_ns = max(clock_ns)
        ticks = 600 if hold is not None else 200
        while time.monotonic() < deadline and max(clock_ns) < flushed_ns + ticks * 20_000_000:
            executor.spin_once(timeout_sec=0.01)
        os.kill(clock, signal.SIGSTOP)
        settle = time.monotonic() + 2.0          # the ticks in flight answered and recorded
        while time.monotonic() < settle:
            executor.spin_once(timeout_sec=0.1)
        last_ns = max(clock_ns)
        os.kill(recorder, signal.SIGKILL)
        os.kill(clock, signal.SIGCONT)
        _, err = launcher.communicate(timeout=30)
        assert launcher.returncode == 1 and "node 'recorder' exited with status -9" in err
    finally:
        if clock is not None and alive(clock):
            os.kill(clock, signal.SIGCONT)
        if launcher.poll() is None:
            launcher.kill()
        executor.shutdown()
        probe.destroy_node()
        rclpy.try_shutdown(context=context)
    return bag, last_ns, held_size, bag.stat().st_size


def _lost_against_the_reference(bag, last_ns, tmp_path, models) -> tuple:
    """Every message the killed recording holds on a topic the in-process run records equals that run's
    at its tick, none after the last tick; (messages missing, their record bytes, the largest record)."""
    dt_ns = 20_000_000
    ref_path, _ = record("es_nominal", str(tmp_path / "reference.mcap"), {"duration_s": (last_ns + dt_ns) / 1e9},
                         models)
    recorded = messages(ref_path)
    reference = {(topic, t): data for topic, msgs in recorded.items() for t, data in msgs if t <= last_ns}
    kept = [(topic, t, data) for topic, t, data in _read_until_cut(bag) if topic in recorded]
    assert kept and all(reference.get((topic, t)) == data for topic, t, data in kept)
    missing = set(reference) - {(topic, t) for topic, t, _ in kept}
    lost_bytes = sum(MESSAGE_RECORD_BYTES + len(reference[key]) for key in missing)
    return missing, lost_bytes, max(MESSAGE_RECORD_BYTES + len(d) for d in reference.values())


def test_killed_recorder_loses_at_most_its_open_chunk(tmp_path, models):
    """kill -9 of the recorder with the graph held still (the clock stopped, every tick it published
    answered and delivered): each message the file holds equals the in-process run's at that tick, and
    what it lacks of them (the open chunk's, 200 ticks after a chunk was written) fits in one chunk
    (sim/recorder.py CHUNK_SIZE_BYTES)."""
    bag, last_ns, _, _ = _kill_recorder_with_the_graph_still(tmp_path)
    missing, lost_bytes, largest = _lost_against_the_reference(bag, last_ns, tmp_path, models)
    assert missing and lost_bytes <= CHUNK_SIZE_BYTES + largest, (len(missing), lost_bytes)


def test_recorder_killed_in_the_compression_window_loses_at_most_two_chunks(tmp_path, models):
    """docs/faults.md: killed while a chunk's compression is in flight, the recorder loses that chunk and
    the open one. The test hook (sim/mcap_writer.py HOLD_COMPRESSION_ENV) holds every compression from
    when two chunks are in the file; 600 ticks later (a chunk and a half of records) the file has not
    grown, the kill comes, each message left equals the in-process run's, and what is missing is more
    than one chunk and fits in two."""
    from fflight_ros.sim.mcap_writer import HOLD_COMPRESSION_ENV
    hold = tmp_path / "hold"
    bag, last_ns, held_size, final_size = _kill_recorder_with_the_graph_still(
        tmp_path, dict(os.environ, **{HOLD_COMPRESSION_ENV: str(hold)}), hold)
    assert final_size == held_size          # the chunk filled meanwhile never reached the file
    missing, lost_bytes, largest = _lost_against_the_reference(bag, last_ns, tmp_path, models)
    assert CHUNK_SIZE_BYTES < lost_bytes <= 2 * (CHUNK_SIZE_BYTES + largest), (len(missing), lost_bytes)


@pytest.fixture
def small_disk(tmp_path):
    """A 1 MiB tmpfs mounted at tmp_path/small (root only: skipped where mounting is not allowed)."""
    mount = tmp_path / "small"
    mount.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mount)], capture_output=True,
                          text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.strip() or f'mount exited {done.returncode}'}")
    try:
        yield mount
    finally:
        subprocess.run(["umount", "-l", str(mount)], check=False)


@pytest.mark.parametrize("how", ["launch", "in-process"])
def test_full_disk_stops_the_run_with_one_line_and_a_readable_file(small_disk, how):
    """A recording onto a disk that fills mid-run: exit 1, one line naming the recording and the disk and
    nothing else on stderr (besides the launcher's first line, or the in-process run's progress bar), and
    the file written reads with its summary (the report too)."""
    from mcap.reader import make_reader
    bag = small_disk / "full.mcap"
    cmd = [FFLIGHT, "launch", "es_nominal", "--bag", str(bag), "--quiet"] if how == "launch" else \
        [FFLIGHT, "run", "es_nominal", "--in-process", "--bag", str(bag)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 1
    *before, line = [ln for ln in done.stderr.replace("\r", "\n").splitlines() if ln.strip()]
    assert line.startswith("fflight: run failed: ")
    assert f"recording {bag}: No space left on device on the disk of {small_disk}" in line
    if how == "launch":
        assert len(before) == 1 and before[0].startswith("fflight launch: es_nominal "), before
    else:
        assert all(ln.startswith("es_nominal: ") and "tick/s" in ln for ln in before), before
    with open(bag, "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        assert summary.statistics.message_count == sum(1 for _ in reader.iter_messages()) > 10_000
        assert {"fflight", "rosbag2"} <= {m.name for m in reader.iter_metadata()}
    report = subprocess.run([FFLIGHT, "report", str(bag), "--json"], capture_output=True, text=True, timeout=120)
    assert report.returncode == 0, report.stderr
