"""The player node: republishes a recording on its topics (and its /clock), paced or as fast as possible.

Messages go out raw, in log-time order, with the QoS they were recorded with (reliable;
keep-all here, so a fast replay pushes back instead of dropping). Run events
(/fflight/*) are not replayed: they describe the recorded run, not this one.
"""
from __future__ import annotations

import time

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ..config import FflightError
from ..sim.report import open_recording
from .base import FlightNode, entry_point, msg_class

__all__ = ["PlayerNode", "player_main", "REPLAY_QOS"]

REPLAY_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)

#: wait at most this long [s] for the first subscriber before playing
WAIT_FOR_SUBSCRIBERS_S = 10.0


class PlayerNode(FlightNode):
    """Parameters: ``bag`` (MCAP file), ``rate`` (sim seconds per wall second), ``fast`` (no pacing),
    ``wait_subscribers`` (subscriptions to wait for on every topic before starting; 0: none)."""

    def __init__(self, **kw):
        super().__init__("player", sim_time=False, **kw)
        self.bag = self.declare_parameter("bag", "").value
        self.rate = float(self.declare_parameter("rate", 1.0).value)
        self.fast = bool(self.declare_parameter("fast", False).value)
        self.wait = int(self.declare_parameter("wait_subscribers", 0).value)
        if not self.bag:
            raise FflightError("parameter 'bag' (the MCAP file to replay) is not set")
        if not self.fast and not self.rate > 0:
            raise FflightError(f"rate must be > 0, found {self.rate:g}")
        self.channels, self.messages = open_recording(self.bag)
        self.pubs = {}
        for topic, type_name in self.channels.items():
            if not topic.startswith("/fflight/"):
                self.pubs[topic] = self.create_publisher(msg_class(type_name), topic, REPLAY_QOS)
        self.sent = 0
        self._start = self.create_timer(0.0, self._play, clock=self._steady)

    def _play(self) -> None:
        """Play the whole recording, once, from the executor's first turn."""
        self._start.cancel()
        deadline = time.monotonic() + WAIT_FOR_SUBSCRIBERS_S
        while self.wait and time.monotonic() < deadline:
            if all(p.get_subscription_count() >= self.wait for p in self.pubs.values()):
                break
            time.sleep(0.05)
        t_wall0, t_log0 = time.monotonic(), None
        for topic, log_ns, data in self.messages():
            pub = self.pubs.get(topic)
            if pub is None:
                continue
            if t_log0 is None:
                t_log0 = log_ns
            if not self.fast:
                due = t_wall0 + (log_ns - t_log0) / 1e9 / self.rate
                pause = due - time.monotonic()
                if pause > 0:
                    time.sleep(pause)
            pub.publish(data)
            self.sent += 1
            if not self.context.ok():
                return
        self.finished.set_result(self.sent)


player_main = entry_point(PlayerNode)
