"""Every recorded topic: its fflight_msgs type, its frame, and how a tick's values become bytes and back.

The in-process runner and the nodes encode with the same functions, so a recording
made either way holds the same bytes. Stamps are the tick's sim time (tick * dt),
never a node's clock reading: that keeps runs reproducible to the bit.
"""
from __future__ import annotations

import struct

import numpy as np

from ..config import FflightError
from ..control.extremum_seeking import EsStatus
from ..control.link_receiver import LinkDiagnostics
from ..models.aircraft import Commands, State
from ..models.link import LinkFrame
from ..models.separation import Separation
from ..models.wake import increments
from .messages import message_type, schema
from .scenario import SeparationPoint

__all__ = ["TOPICS", "FRAMES", "CLOCK_TOPIC", "EVENTS_TOPIC", "RECORDED_PROGRESS_TOPIC", "CLOCK_TYPE", "EVENT_TYPE",
           "topic_type", "check_topics", "check_definitions", "stamp", "stamp_ns", "header_ns", "encode", "decode",
           "encode_clock", "encode_event", "decode_event", "tick_messages"]

#: every data topic and its fflight_msgs type, in the order a tick produces them
TOPICS = {
    "/leader/gust": "Gust",
    "/follower/gust": "Gust",
    "/leader/state": "AircraftState",
    "/leader/command": "ActuatorCommand",
    "/link/leader_state": "LinkFrame",
    "/follower/state": "AircraftState",
    "/follower/separation": "Separation",
    "/follower/wake_loads": "WakeLoads",
    "/follower/separation_command": "SeparationCommand",
    "/follower/demand": "ActuatorCommand",
    "/follower/command": "ActuatorCommand",
    "/follower/es_status": "EsStatus",
    "/follower/link_diagnostics": "LinkDiagnostics",
}

#: header.frame_id of each topic
FRAMES = {
    "/leader/gust": "leader/base_link", "/follower/gust": "follower/base_link",
    "/leader/state": "ned", "/leader/command": "leader/base_link", "/link/leader_state": "ned",
    "/follower/state": "ned", "/follower/separation": "leader/track", "/follower/wake_loads": "follower/stability",
    "/follower/separation_command": "leader/track", "/follower/demand": "follower/base_link",
    "/follower/command": "follower/base_link", "/follower/es_status": "leader/track",
    "/follower/link_diagnostics": "",
}

_AIRCRAFT = {"/leader/gust": "leader", "/follower/gust": "follower", "/leader/state": "leader",
             "/leader/command": "leader", "/link/leader_state": "leader", "/follower/state": "follower",
             "/follower/demand": "follower", "/follower/command": "follower"}

CLOCK_TOPIC = "/clock"
CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
EVENTS_TOPIC = "/fflight/events"
#: the recorder's "every tick up to N is recorded" (RunEvent "progress"), read by the clock
RECORDED_PROGRESS_TOPIC = "/fflight/recorded"
EVENT_TYPE = "RunEvent"
_CLOCK = struct.Struct("<2s2xiI")
_NO_STATE = (0.0,) * len(State._fields)


def topic_type(topic: str) -> str:
    """Message type of ``topic``: an fflight_msgs name (e.g. "Gust") or the clock's full name."""
    if topic == CLOCK_TOPIC:
        return CLOCK_TYPE
    if topic in (EVENTS_TOPIC, RECORDED_PROGRESS_TOPIC):
        return EVENT_TYPE
    return TOPICS[topic]


def check_definitions() -> None:
    """Read every topic's message definition now, so a missing or unreadable msg_defs/ is refused
    before a run writes anything (FflightError naming the file)."""
    for topic in (CLOCK_TOPIC, *TOPICS):
        schema(topic_type(topic))
    schema(EVENT_TYPE)


def stamp_ns(k: int, dt_ns: int) -> int:
    """Sim time of tick k [ns]."""
    return k * dt_ns


def stamp(k: int, dt_ns: int) -> tuple[int, int]:
    """(sec, nanosec) of tick k."""
    return divmod(k * dt_ns, 1_000_000_000)


def encode_clock(k: int, dt_ns: int) -> bytes:
    """rosgraph_msgs/Clock of tick k, CDR."""
    sec, nsec = stamp(k, dt_ns)
    return _CLOCK.pack(b"\x00\x01", sec, nsec)


def header_ns(data: bytes) -> int:
    """Sim time [ns] in a rosgraph_msgs/Clock, or the header stamp of any message that starts with one."""
    _, sec, nsec = _CLOCK.unpack_from(data)
    return sec * 1_000_000_000 + nsec


def encode_event(tick: int, node: str, event: str, detail: str = "", dt_ns: int = 0) -> bytes:
    """RunEvent CDR, stamped with tick x dt_ns."""
    sec, nsec = stamp(tick, dt_ns)
    return message_type(EVENT_TYPE).pack(sec, nsec, "", [tick, node, event, detail])


def decode_event(data: bytes) -> tuple[int, int, str, str, str]:
    """(stamp [ns], tick, node, event, detail) of a RunEvent."""
    sec, nsec, _, (tick, node, event, detail) = message_type(EVENT_TYPE).unpack(data)
    return sec * 1_000_000_000 + nsec, tick, node, event, detail


def _values(topic: str, k: int, dt_ns: int, obj) -> list:
    kind = TOPICS[topic]
    if kind == "Gust":
        return [k, _AIRCRAFT[topic], *np.asarray(obj, dtype=float).tolist()]
    if kind in ("AircraftState", "ActuatorCommand"):
        return [k, _AIRCRAFT[topic], *obj]
    if kind == "LinkFrame":
        sec, nsec = stamp(obj.sent_tick, dt_ns)
        state = obj.state if obj.received else _NO_STATE
        return [k, obj.received, obj.fault, sec, nsec, FRAMES[topic], obj.sent_tick, _AIRCRAFT[topic], *state]
    if kind == "Separation":
        sep, eff, t_star = obj
        return [k, *sep, *eff, t_star]
    if kind == "WakeLoads":
        loads, CL_follower = obj
        return [k, *increments(loads, CL_follower)]
    if kind == "SeparationCommand":
        return [k, obj.xi_b, obj.eta_b, obj.zeta_b]
    return [k, *obj]                                    # EsStatus, LinkDiagnostics


def encode(topic: str, k: int, dt_ns: int, obj) -> bytes:
    """CDR bytes of ``topic`` at tick k from the component output ``obj``.

    obj: Gust - ndarray (6,); AircraftState - State; ActuatorCommand - Commands;
    Separation - (exact, effective, t_star); WakeLoads - (WakeLoads, follower's isolated C_L);
    SeparationCommand - SeparationPoint; EsStatus - EsStatus; LinkFrame - models.link.LinkFrame
    (the carried state keeps the stamp of the tick the leader measured it); LinkDiagnostics - itself.
    """
    sec, nsec = stamp(k, dt_ns)
    return message_type(TOPICS[topic]).pack(sec, nsec, FRAMES[topic], _values(topic, k, dt_ns, obj))


def decode(topic: str, data: bytes):
    """(tick, object) from CDR bytes of ``topic``: the inverse of :func:`encode` (WakeLoads: its values)."""
    kind = TOPICS[topic]
    _, _, _, v = message_type(kind).unpack(data)
    k = v[0]
    if kind == "Gust":
        return k, np.array(v[2:])
    if kind == "AircraftState":
        return k, State(*v[2:])
    if kind == "ActuatorCommand":
        return k, Commands(*v[2:])
    if kind == "Separation":
        return k, (Separation(*v[1:4]), Separation(*v[4:7]), v[7])
    if kind == "SeparationCommand":
        return k, SeparationPoint(*v[1:4])
    if kind == "EsStatus":
        return k, EsStatus(*v[1:])
    if kind == "LinkFrame":
        received = v[1]
        return k, LinkFrame(received, v[2], v[6], State(*v[8:]) if received else None)
    if kind == "LinkDiagnostics":
        return k, LinkDiagnostics(*v[1:])
    return k, tuple(v[1:])


def tick_messages(k: int, dt_ns: int, out, topics=TOPICS) -> list[tuple[str, bytes]]:
    """(topic, bytes) of the data ``topics`` (default: every one) of one in-process tick (a runner.TickOutput)."""
    f = out.follower
    objs = {
        "/leader/gust": out.gust_leader, "/follower/gust": f.gust, "/leader/state": out.leader,
        "/leader/command": out.leader_cmd, "/link/leader_state": out.link, "/follower/state": f.state,
        "/follower/separation": (f.sep, f.eff, f.t_star), "/follower/wake_loads": (f.wake, f.state.lift_coefficient),
        "/follower/separation_command": out.sep_cmd, "/follower/demand": out.demand, "/follower/command": out.cmd,
        "/follower/es_status": out.es, "/follower/link_diagnostics": out.link_diagnostics,
    }
    return [(t, encode(t, k, dt_ns, objs[t])) for t in topics]


def check_topics(names) -> tuple:
    """``names`` as a tuple of data topics in the graph's order; FflightError naming the first unknown one."""
    unknown = [n for n in names if n not in TOPICS]
    if unknown:
        raise FflightError(f"unknown topic '{unknown[0]}': the recorded topics are {', '.join(TOPICS)}")
    return tuple(t for t in TOPICS if t in names)
