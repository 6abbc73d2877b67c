"""Two hosts: the leader side and the follower side of one run in two network namespaces joined by a
veth pair (root only), discovering each other over UDP across the link, give the single-host values.

Host A runs the clock, turbulence, leader, state link and recorder; host B the follower and its
controllers. Fast DDS is held to UDPv4 (its shared-memory transport would otherwise carry the
samples through /dev/shm, which the namespaces share) and discovery to the subnet.
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fflight_ros.nodes.graph import RECORDED_TOPICS

from processes import messages
from runs import count, record

FFLIGHT = str(Path(sys.executable).parent / "fflight")
LEADER_SIDE = "clock,turbulence,leader,state_link,recorder"
FOLLOWER_SIDE = "follower,es_supervisor,formation_hold,complementary_filter"
DURATION_S = 5.0

pytestmark = pytest.mark.skipif(os.geteuid() != 0 or shutil.which("ip") is None,
                                reason="network namespaces need root and iproute2")


def _ip(*args):
    subprocess.run(["ip", *args], check=True, capture_output=True)


@pytest.fixture
def hosts():
    """Two namespaces, 10.231.<n>.1 and .2 on a veth pair, multicast routed over it; removed afterwards."""
    n = os.getpid() % 250
    a, b = f"ffa{os.getpid()}", f"ffb{os.getpid()}"
    va, vb = f"vfa{n}", f"vfb{n}"
    try:
        _ip("netns", "add", a)
        _ip("netns", "add", b)
        _ip("link", "add", va, "type", "veth", "peer", "name", vb)
        for ns, dev, addr in ((a, va, 1), (b, vb, 2)):
            _ip("link", "set", dev, "netns", ns)
            _ip("-n", ns, "addr", "add", f"10.231.{n}.{addr}/24", "dev", dev)
            _ip("-n", ns, "link", "set", "lo", "up")
            _ip("-n", ns, "link", "set", dev, "up")
            _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", dev)
        yield a, b
    finally:
        for ns in (a, b):
            subprocess.run(["ip", "netns", "delete", ns], capture_output=True)


def test_leader_and_follower_sides_on_two_hosts_equal_one_host(hosts, models, tmp_path):
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET", FASTDDS_BUILTIN_TRANSPORTS="UDPv4")
    bag = tmp_path / "two_hosts.mcap"
    common = ["launch", "es_nominal", "--duration", str(DURATION_S), "--quiet"]
    follower = subprocess.Popen(["ip", "netns", "exec", hosts[1], FFLIGHT, *common, "--nodes", FOLLOWER_SIDE],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    leader = subprocess.run(["ip", "netns", "exec", hosts[0], FFLIGHT, *common, "--nodes", LEADER_SIDE,
                             "--bag", str(bag)], capture_output=True, text=True, env=env, timeout=300)
    f_out, f_err = follower.communicate(timeout=60)
    assert leader.returncode == 0, leader.stderr[-2000:]
    assert follower.returncode == 0 and "250 ticks" in f_out, f_err[-2000:]

    ref, _ = record("es_nominal", str(tmp_path / "one_host.mcap"), {"duration_s": DURATION_S}, models)
    got, want = messages(bag), messages(ref)
    for topic in RECORDED_TOPICS:
        assert len(got[topic]) == count(topic, 250) and got[topic] == want[topic], topic
