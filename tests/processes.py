"""Helpers of the tests that start `fflight launch`: its node processes, and what they recorded."""
import signal
import subprocess
import time
from pathlib import Path

from mcap.reader import make_reader


def messages(path) -> dict:
    """{topic: [(log time, bytes)]} of a finished recording, each topic in time order."""
    out = {}
    with open(path, "rb") as fh:
        for _, channel, message in make_reader(fh).iter_messages(log_time_order=False):
            out.setdefault(channel.topic, []).append((message.log_time, message.data))
    for topic in out:
        out[topic].sort(key=lambda m: m[0])
    return out


def alive(pid) -> bool:
    """The process exists and is not a zombie (an orphan would be re-parented, so look it up by pid)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return False


def children(pid) -> list[int]:
    """The node processes the launcher ``pid`` started."""
    out = subprocess.run(["pgrep", "-f", "fflight_ros.nodes"], capture_output=True, text=True).stdout.split()
    kids = []
    for p in map(int, out):
        try:
            ppid = int(Path(f"/proc/{p}/stat").read_text().split()[3])
        except OSError:
            continue
        if ppid == pid:
            kids.append(p)
    return kids


def child(pid, name):
    """The pid of the launcher ``pid``'s node process ``name`` (None: not started yet)."""
    for p in children(pid):
        try:
            cmd = Path(f"/proc/{p}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if name.encode() in cmd:
            return p
    return None


def environment(pid) -> dict:
    """The environment process ``pid`` started with."""
    raw = Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
    return dict(item.decode().split("=", 1) for item in raw if b"=" in item)


def wait_for_ticks(bag, deadline, launcher) -> None:
    """Until the recording holds two chunks (about 500 ticks each) of the run ``launcher`` started;
    if it does not, the launcher is stopped and the assertion says what it wrote."""
    while time.monotonic() < deadline:
        if bag.exists() and bag.stat().st_size > 500_000:
            return
        if launcher.poll() is not None:
            break
        time.sleep(0.5)
    size = bag.stat().st_size if bag.exists() else 0
    if launcher.poll() is None:
        launcher.send_signal(signal.SIGINT)
    try:
        _, err = launcher.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        launcher.kill()
        _, err = launcher.communicate()
    raise AssertionError(f"the run did not get going ({size} bytes recorded, launcher status "
                         f"{launcher.returncode}): {err[-2000:]}")
