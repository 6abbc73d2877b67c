"""A live view in Foxglove: every topic of a run served over the Foxglove WebSocket protocol.

foxglove-sdk runs the server (`foxglove.start_server`); each topic is one channel with the
recording's own schema (ros2msg, as sim/messages.schema writes it into the MCAP) and message
encoding cdr, so the Foxglove app decodes it as it decodes the recording. Each message is the CDR
the graph delivered, forwarded raw (never deserialized), logged at its sim time (its header stamp;
/clock's own value), and the server's time follows /clock. Open the app's "Foxglove WebSocket"
connection at ws://HOST:PORT; docs/foxglove-layout.json lays out the formation, the wake markers and
the separation and thrust plots.
"""
from __future__ import annotations

from ..config import FflightError
from ..sim.messages import schema
from ..sim.topics import CLOCK_TOPIC, ROSOUT_TOPIC, message_ns, topic_type
from .base import msg_class, ros_name

__all__ = ["LiveView", "run_schemas", "serve_topics"]


def run_schemas(topics) -> dict:
    """{topic: (schema name, ros2msg text)} of the run's ``topics``, as the recorder writes them."""
    return {t: schema(topic_type(t)) for t in topics}


class LiveView:
    """A Foxglove WebSocket server on ``host:port`` with one channel per topic of ``schemas``
    ({topic: (schema name, ros2msg text)}); ``log(topic, data)`` forwards one message's CDR."""

    def __init__(self, schemas: dict, port: int, host: str = "127.0.0.1", name: str = "fflight"):
        import foxglove
        try:
            # the Time capability: the app's clock is the run's sim time (broadcast from /clock)
            self.server = foxglove.start_server(name=name, host=host, port=port,
                                                capabilities=[foxglove.Capability.Time])
        except Exception as exc:    # the SDK raises its own error types for a taken or bad port
            raise FflightError(f"--foxglove {port}: cannot serve on {host}:{port} ({exc})") from None
        self.channels = {}
        for topic, (full, text) in schemas.items():
            self.channels[topic] = foxglove.Channel(
                topic, message_encoding="cdr",
                schema=foxglove.Schema(name=full, encoding="ros2msg", data=text.encode()))
        self.port = self.server.port
        self._now = 0

    def log(self, topic: str, data: bytes, t_ns: int | None = None) -> None:
        """Forward one message of ``topic`` at sim time ``t_ns`` (default: its own stamp; /clock's moves
        the server's clock)."""
        t = message_ns(topic, data) if t_ns is None else t_ns   # a Log's stamp and a Clock's value lead, as a header's
        if topic == CLOCK_TOPIC and t != self._now:
            self._now = t
            self.server.broadcast_time(t)
        self.channels[topic].log(bytes(data), log_time=t)

    def stop(self) -> None:
        self.server.stop()


def serve_topics(node, view: LiveView, qos_of) -> None:
    """Subscribe ``node`` raw to every topic of ``view`` (each with the QoS ``qos_of(topic)``) and forward
    what arrives."""
    for topic in view.channels:
        name = topic if topic == ROSOUT_TOPIC else ros_name(topic)    # the log is the domain's, not the run's
        node.create_subscription(msg_class(topic_type(topic)), name,
                                 lambda data, t=topic: view.log(t, data), qos_of(topic), raw=True)
