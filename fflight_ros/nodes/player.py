"""The player node: republishes a recording on its topics (and its /clock), paced or as fast as possible.

Messages go out raw, in log-time order, every topic with the QoS its recorded publishers offered,
as rosbag2's player adapts to recorded offers (:func:`replay_qos`): /rosout and the run events
(/fflight/events) transient local, so a late subscriber still gets them; keep-all here, so a fast
replay pushes back instead of dropping.
"""
from __future__ import annotations

import itertools
import time

from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy

from ..config import FflightError
from ..sim.report import open_recording, recorded_offers, recorded_schemas
from .base import FlightNode, entry_point, msg_class, run_parameter

__all__ = ["PlayerNode", "player_main", "REPLAY_QOS", "replay_qos"]

REPLAY_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)


def replay_qos(offers: list | None) -> QoSProfile:
    """The player's publisher QoS for a topic whose recorded publishers offered ``offers`` (profiles as
    sim.report.recorded_offers reads them), by rosbag2's rule for the player
    (rosbag2_transport/src/rosbag2_transport/qos.cpp, ``adapt_offer_to_recorded_offers``): if every offer
    agrees in the policies that decide compatibility (reliability, durability, deadline, liveliness and
    its lease), the first offer's policies, lifespan included; otherwise, or with none recorded,
    REPLAY_QOS. History is keep-all either way (rosbag2 takes its default; here a fast replay pushes
    back instead of dropping)."""
    keys = ("reliability", "durability", "deadline", "liveliness", "liveliness_lease_duration")
    if not offers or any(tuple(map(o.get, keys)) != tuple(map(offers[0].get, keys)) for o in offers):
        return REPLAY_QOS
    first = offers[0]

    def duration(name):
        return Duration(nanoseconds=first[name]["sec"] * 1_000_000_000 + first[name]["nsec"])
    try:
        return QoSProfile(history=HistoryPolicy.KEEP_ALL,
                          reliability=ReliabilityPolicy[first["reliability"].upper()],
                          durability=DurabilityPolicy[first["durability"].upper()],
                          deadline=duration("deadline"), lifespan=duration("lifespan"),
                          liveliness=LivelinessPolicy[first["liveliness"].upper()],
                          liveliness_lease_duration=duration("liveliness_lease_duration"))
    except (KeyError, TypeError, AttributeError):     # a policy rmw does not name ("unknown"): the default
        return REPLAY_QOS


#: wait at most this long [s] for the first subscriber before playing
WAIT_FOR_SUBSCRIBERS_S = 10.0
#: the player's timer [s]: each turn publishes what is due, then gives the executor back
TURN_S = 0.005
#: messages one turn publishes at most when replaying as fast as possible
FAST_BATCH = 500


class PlayerNode(FlightNode):
    """Parameters: ``bag`` (MCAP file or bag folder), ``rate`` (sim seconds per wall second), ``fast`` (no pacing),
    ``loop`` (start again at the end), ``wait_subscribers`` (subscriptions to wait for on every topic
    before starting; 0: none). A timer plays: each turn publishes the messages due by then (``fast``:
    the next batch), so the executor keeps serving the node between turns."""

    def __init__(self, **kw):
        super().__init__("player", sim_time=False, **kw)
        self.bag = run_parameter(self, "bag", "", "the recording: an MCAP file or a bag folder")
        self.rate = float(run_parameter(self, "rate", 1.0, "sim seconds per wall second"))
        self.fast = bool(run_parameter(self, "fast", False, "as fast as possible (no pacing)"))
        self.loop = bool(run_parameter(self, "loop", False, "start again at the end"))
        self.wait = int(run_parameter(self, "wait_subscribers", 0, "subscriptions to wait for on every topic"))
        port = int(run_parameter(self, "foxglove", 0, "serve every replayed topic to Foxglove on this port (0: no)"))
        if not self.bag:
            raise FflightError("parameter 'bag' (the MCAP file to replay) is not set")
        if not self.fast and not self.rate > 0:
            raise FflightError(f"rate must be > 0, found {self.rate:g}")
        self.channels, self.messages = open_recording(self.bag)
        offers = recorded_offers(self.bag)
        self.pubs = {topic: self.create_publisher(msg_class(type_name), topic, replay_qos(offers.get(topic)))
                     for topic, type_name in self.channels.items()}
        #: the live view (nodes/live_view.py) every published message also goes to, if asked for
        self.view = None
        if port:
            from .live_view import LiveView
            self.view = LiveView(recorded_schemas(self.bag), port)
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
                    if self.view is not None:
                        self.view.stop()    # the clients see the server close, not a dropped connection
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
                if self.view is not None:
                    self.view.log(topic, data, log_ns)
                self.sent += 1
            self._next = None


player_main = entry_point(PlayerNode)
