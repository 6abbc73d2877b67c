"""The QoS of each topic: what its publishers are created with, and what a recording says they offer.

Data topics and the clock are reliable, volatile, keep last ``DATA_DEPTH``; /fflight/events is
reliable and transient-local (a late joiner still sees who is ready), and so is /tf_static. A recording lists each
publisher's offer as rosbag2 records it from the graph (`get_publishers_info_by_topic`): DDS
discovery carries reliability, durability, deadline, lifespan and liveliness, not history or depth,
so those read ``unknown`` and 0, and the durations the RMW's infinity.
"""
from __future__ import annotations

from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

from .standard import TF_STATIC_TOPIC
from .topics import EVENTS_TOPIC

__all__ = ["DATA_DEPTH", "RELIABILITY", "durability", "offered_qos"]

#: keep-last depth of every publisher and subscription (docs/distributed.md)
DATA_DEPTH = 200
RELIABILITY = "reliable"

#: RMW_DURATION_INFINITE as rmw_time_t (sec, nsec): what the graph reports for an unset duration
_INFINITE = QosTime(9223372036, 854775807)


def durability(topic: str) -> str:
    """The durability policy's rmw name for ``topic``: 'transient_local' for the events and the static
    transforms (a late joiner still gets them, as tf2's static broadcaster offers them), else 'volatile'."""
    return "transient_local" if topic in (EVENTS_TOPIC, TF_STATIC_TOPIC) else "volatile"


def offered_qos(topic: str, publishers: int = 1) -> list[Qos]:
    """The offered QoS profiles of ``topic``'s ``publishers``, one per publisher, as the graph reports them."""
    profile = Qos(QosHistory.UNKNOWN, 0, QosReliability[RELIABILITY.upper()],
                  QosDurability[durability(topic).upper()], _INFINITE, _INFINITE, QosLiveliness.AUTOMATIC,
                  _INFINITE, False)
    return [profile] * publishers
