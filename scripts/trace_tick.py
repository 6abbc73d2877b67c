"""Where a distributed tick goes: when each topic's message of tick k reaches a probe, after the
clock's /clock of tick k, median over the ticks of a lockstep `fflight launch`.

    .venv/bin/python scripts/trace_tick.py [SCENARIO] [DURATION_S] [--composed]

A probe node on a private ROS domain subscribes to /clock and every data topic (raw, the graph's
QoS) and stamps each message's arrival; the tick is the message's header stamp. The probe adds a
delivery of every message to the graph's own, so the graph runs slower than unobserved, and it
hears the run only once discovery has found it: give a composed run a few seconds (300 s).
Prints one line per topic in the order its messages come, with its publisher: the median and the
90th percentile [us] after /clock, and the median tick period.
"""
import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fflight_ros.nodes.graph import GRAPH, TICK_TOPICS  # noqa: E402
from fflight_ros.sim.topics import CLOCK_TOPIC, header_ns, topic_type  # noqa: E402

#: the domain the traced run and its probe share (ROS_DOMAIN_ID, if set, wins)
DOMAIN = 91
SKIP_TICKS = 100        # the start-up's first ticks


def main() -> int:
    """Launch the scenario, probe it, print the trace; the launcher's exit status if it failed."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="?", default="es_nominal")
    p.add_argument("duration_s", nargs="?", type=float, default=60.0)
    p.add_argument("--composed", action="store_true")
    a = p.parse_args()
    os.environ.setdefault("ROS_DOMAIN_ID", str(DOMAIN))
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node

    from fflight_ros.nodes.base import DATA_QOS, msg_class, ros_name
    context = rclpy.Context()
    rclpy.init(context=context)
    node = Node("trace_probe", context=context)
    arrivals = {t: {} for t in TICK_TOPICS}
    clock = time.monotonic_ns

    def on(topic):
        seen = arrivals[topic]

        def stamp(data):
            seen.setdefault(header_ns(data), clock())
        return stamp
    for topic in TICK_TOPICS:
        node.create_subscription(msg_class(topic_type(topic)), ros_name(topic), on(topic), DATA_QOS, raw=True)
    executor = EventsExecutor(context=context)
    executor.add_node(node)
    fflight = str(Path(sys.executable).parent / "fflight")
    launcher = subprocess.Popen([fflight, "launch", a.scenario, "--duration", str(a.duration_s), "--quiet",
                                 *(["--composed"] if a.composed else [])], stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, text=True)
    try:
        while launcher.poll() is None:
            executor.spin_once(timeout_sec=0.05)
    finally:
        if launcher.poll() is None:
            launcher.kill()
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    if launcher.returncode:
        print(launcher.stderr.read().strip().splitlines()[-1], file=sys.stderr)
        return launcher.returncode
    missing = [t for t in TICK_TOPICS if not arrivals[t]]
    if missing:
        print(f"the probe heard nothing on {', '.join(missing)}", file=sys.stderr)
        return 1
    ticks = sorted(arrivals[CLOCK_TOPIC])[SKIP_TICKS:]
    t0 = np.array([arrivals[CLOCK_TOPIC][k] for k in ticks], dtype=float)
    publisher = {t: n for n, (_, outs) in GRAPH.items() for t in outs}
    rows = []
    for topic in TICK_TOPICS[1:]:
        got = [(arrivals[topic][k] - arrivals[CLOCK_TOPIC][k]) / 1e3 for k in ticks if k in arrivals[topic]]
        rows.append((float(np.median(got)), float(np.percentile(got, 90)), topic, len(got)))
    print(f"{len(ticks)} ticks; median tick period {np.median(np.diff(t0)) / 1e3:.0f} us")
    print(f"{'topic':30s} {'publisher':22s} {'median':>7s} {'p90':>7s}  [us after /clock]")
    for median, p90, topic, _ in sorted(rows):
        print(f"{topic:30s} {publisher[topic]:22s} {median:7.0f} {p90:7.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
