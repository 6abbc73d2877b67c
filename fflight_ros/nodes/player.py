"""The player node: republishes a recording on its topics (and its /clock), paced or as fast as possible.

Messages go out raw, in log-time order, with the QoS they were recorded with (reliable;
keep-all here, so a fast replay pushes back instead of dropping). Run events
(/fflight/*) are not replayed: they describe the recorded run, not this one.
"""
from __future__ import annotations

import itertools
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
#: the player's timer [s]: each turn publishes what is due, then gives the executor back
TURN_S = 0.005
#: messages one turn publishes at most when replaying as fast as possible
FAST_BATCH = 500


class PlayerNode(FlightNode):
    """Parameters: ``bag`` (MCAP file), ``rate`` (sim seconds per wall second), ``fast`` (no pacing),
    ``loop`` (start again at the end), ``wait_subscribers`` (subscriptions to wait for on every topic
    before starting; 0: none). A timer plays: each turn publishes the messages due by then (``fast``:
    the next batch), so the executor keeps serving the node between turns."""

    def __init__(self, **kw):
        super().__init__("player", sim_time=False, **kw)
        self.bag = self.declare_parameter("bag", "").value
        self.rate = float(self.declare_parameter("rate", 1.0).value)
        self.fast = bool(self.declare_parameter("fast", False).value)
        self.loop = bool(self.declare_parameter("loop", False).value)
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
        self._wait_until = time.monotonic() + WAIT_FOR_SUBSCRIBERS_S
        self._pass = None           # this pass's messages, (topic, log time, data), and where it stands
        self._timer = self.create_timer(TURN_S, self._turn, clock=self._steady)

    def _subscribed(self) -> bool:
        return (not self.wait or time.monotonic() > self._wait_until
                or all(p.get_subscription_count() >= self.wait for p in self.pubs.values()))

    def _start_pass(self) -> None:
        self._pass = self.messages()
        self._next = None
        self._t_wall0, self._t_log0 = time.monotonic(), None

    def _turn(self) -> None:
        """Publish what is due (or a batch), stop at the end or start again (``loop``)."""
        if self._pass is None:
            if not self._subscribed():
                return
            self._start_pass()
        for _ in range(FAST_BATCH) if self.fast else itertools.count():
            if self._next is None:
                self._next = next(self._pass, None)
                if self._next is None:
                    if self.loop:
                        self._start_pass()
                        return
                    self._timer.cancel()
                    self.finished.set_result(self.sent)
                    return
            topic, log_ns, data = self._next
            pub = self.pubs.get(topic)
            if pub is not None:
                if self._t_log0 is None:
                    self._t_log0 = log_ns
                if not self.fast and self._t_wall0 + (log_ns - self._t_log0) / 1e9 / self.rate > time.monotonic():
                    return
                pub.publish(data)
                self.sent += 1
            self._next = None


player_main = entry_point(PlayerNode)
