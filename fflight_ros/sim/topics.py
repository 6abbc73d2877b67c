"""Every recorded topic: its fflight_msgs type, its frame, and how a tick's values become bytes and back.

The thesis' quantities are in its own frames: positions in the NED world "ned", body values in the
FRD body frames "<aircraft>/base_link_frd" (REP 103 keeps base_link for FLU). The standard messages
for viewers (sim/standard.py: Odometry and markers in ENU/FLU) are bytes already.

The in-process runner and the nodes encode with the same functions, so a recording
made either way holds the same bytes. Stamps are the tick's sim time (tick * dt),
never a node's clock reading: that keeps runs reproducible to the bit.
"""
from __future__ import annotations

import struct
from functools import cache
from typing import NamedTuple

import numpy as np

from ..config import FflightError
from ..control.extremum_seeking import EsStatus
from ..control.link_receiver import LinkDiagnostics
from ..models.aircraft import Commands, State
from ..models.link import LinkFrame
from ..models.separation import Separation
from ..models.wake import Increments, increments
from .messages import message_type, schema
from .scenario import SeparationPoint
from .standard import MARKERS_TOPIC, STANDARD_TOPICS, odometry

__all__ = ["TOPICS", "FRAMES", "CLOCK_TOPIC", "ROSOUT_TOPIC", "ROSOUT_TYPE",
           "EVENTS_TOPIC", "RECORDED_PROGRESS_TOPIC", "CLOCK_TYPE", "EVENT_TYPE",
           "topic_type", "check_topics", "check_definitions", "stamp", "stamp_ns", "header_ns", "message_ns",
           "encode", "decode",
           "encode_clock", "encode_event", "decode_event", "Event", "tick_messages"]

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
    "/leader/gust": "leader/base_link_frd", "/follower/gust": "follower/base_link_frd",
    "/leader/state": "ned", "/leader/command": "leader/base_link_frd", "/link/leader_state": "ned",
    "/follower/state": "ned", "/follower/separation": "leader/track", "/follower/wake_loads": "follower/stability",
    "/follower/separation_command": "leader/track", "/follower/demand": "follower/base_link_frd",
    "/follower/command": "follower/base_link_frd", "/follower/es_status": "leader/track",
    "/follower/link_diagnostics": "",
}

_AIRCRAFT = {"/leader/gust": "leader", "/follower/gust": "follower", "/leader/state": "leader",
             "/leader/command": "leader", "/link/leader_state": "leader", "/follower/state": "follower",
             "/follower/demand": "follower", "/follower/command": "follower", "/leader/odom": "leader",
             "/follower/odom": "follower"}

CLOCK_TOPIC = "/clock"
#: the nodes' log (rclpy's rosout), recorded by the recorder node as ros2 bag record does
ROSOUT_TOPIC = "/rosout"
ROSOUT_TYPE = "rcl_interfaces/msg/Log"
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
    if topic == ROSOUT_TOPIC:
        return ROSOUT_TYPE
    if topic in (EVENTS_TOPIC, RECORDED_PROGRESS_TOPIC):
        return EVENT_TYPE
    if topic in STANDARD_TOPICS:
        return STANDARD_TOPICS[topic]
    return TOPICS[topic]


def check_definitions() -> None:
    """Read every topic's message definition now, so a missing or unreadable msg_defs/ is refused
    before a run writes anything (FflightError naming the file)."""
    for topic in (CLOCK_TOPIC, *TOPICS, *STANDARD_TOPICS):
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


def message_ns(topic: str, data: bytes) -> int:
    """Sim time [ns] of a message of ``topic``: its header stamp (a MarkerArray's: its first marker's,
    after the sequence length)."""
    return header_ns(data[4:] if topic == MARKERS_TOPIC else data)


def encode_event(tick: int, node: str, event: str, detail: str = "", dt_ns: int = 0) -> bytes:
    """RunEvent CDR, stamped with tick x dt_ns."""
    sec, nsec = stamp(tick, dt_ns)
    return message_type(EVENT_TYPE).pack_fields(sec, nsec, "", {"tick": tick, "node": node, "event": event,
                                                                "detail": detail})


class Event(NamedTuple):
    """A RunEvent's fields and its stamp [ns]."""

    stamp_ns: int
    tick: int
    node: str
    event: str
    detail: str


def decode_event(data: bytes) -> Event:
    """The Event of RunEvent CDR bytes."""
    m = message_type(EVENT_TYPE).unpack_fields(data)
    f = m.fields
    return Event(m.sec * 1_000_000_000 + m.nanosec, f["tick"], f["node"], f["event"], f["detail"])


#: the message field of each component value, by the component's names: the gust vector
#: (models.turbulence: u_g, v_g, w_g, p_g, q_g, r_g), Commands, the wake's Increments
_GUST_FIELDS = ("u_m_s", "v_m_s", "w_m_s", "p_rad_s", "q_rad_s", "r_rad_s")
_COMMAND_FIELDS = {"delta_e": "elevator_rad", "delta_a": "aileron_rad", "delta_r": "rudder_rad", "T_h": "thrust_n",
                   "delta_T": "diff_thrust_n"}
_WAKE_FIELDS = {"dCL": "delta_lift", "dCD": "delta_drag", "dCY": "delta_side_force", "dCl": "delta_rolling_moment",
                "dCm": "delta_pitching_moment", "dCn": "delta_yawing_moment"}
_LEADER = "leader."
_STAMP = (f"{_LEADER}header.stamp.sec", f"{_LEADER}header.stamp.nanosec", f"{_LEADER}header.frame_id")
#: each object's message fields, in the object's own order
_COMMAND = tuple(_COMMAND_FIELDS[n] for n in Commands._fields)
_LEADER_STATE = tuple(_LEADER + n for n in State._fields)
_SEPARATION = tuple(f"{n}_b" for n in Separation._fields)
_SEPARATION_EFF = tuple(f"{n}_eff_b" for n in Separation._fields)
_SEPARATION_COMMAND = ("xi_b", "eta_b", "zeta_b")
_WAKE = tuple(_WAKE_FIELDS[n] for n in Increments._fields)

#: per type, the message field each value of :func:`_values` fills, in the order it lists them
_VALUE_FIELDS = {
    "Gust": ("tick", "aircraft", *_GUST_FIELDS),
    "AircraftState": ("tick", "aircraft", *State._fields),
    "ActuatorCommand": ("tick", "aircraft", *_COMMAND),
    "LinkFrame": ("tick", "received", "fault", *_STAMP, f"{_LEADER}tick", f"{_LEADER}aircraft", *_LEADER_STATE),
    "Separation": ("tick", *_SEPARATION, *_SEPARATION_EFF, "time_separation_s"),
    "WakeLoads": ("tick", *_WAKE),
    "SeparationCommand": ("tick", *_SEPARATION_COMMAND),
    "EsStatus": ("tick", *EsStatus._fields),
    "LinkDiagnostics": ("tick", *LinkDiagnostics._fields),
}


@cache
def _order(kind: str):
    """Where each field of ``kind`` sits among :func:`_values`' list, matched by name (None: in order)."""
    return message_type(kind).order(_VALUE_FIELDS[kind])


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
    (the carried state keeps the stamp of the tick the leader measured it); LinkDiagnostics - itself;
    an Odometry (sim/standard.py) - the aircraft's State; the markers - their bytes (standard.MarkerView).
    """
    if topic in STANDARD_TOPICS:
        return odometry(k, dt_ns, obj, _AIRCRAFT[topic]) if topic != MARKERS_TOPIC else obj
    sec, nsec = stamp(k, dt_ns)
    kind = TOPICS[topic]
    values, order = _values(topic, k, dt_ns, obj), _order(kind)
    if order is not None:
        values = [values[i] for i in order]
    return message_type(kind).pack(sec, nsec, FRAMES[topic], values)


#: per type, the groups of message fields :func:`decode` reads: the tick, then the object's fields
#: in the object's order (LinkFrame: received, fault, the sent tick; then the leader's state)
_READ_FIELDS = {
    "Gust": (_GUST_FIELDS,),
    "AircraftState": (State._fields,),
    "ActuatorCommand": (_COMMAND,),
    "Separation": (_SEPARATION, _SEPARATION_EFF, ("time_separation_s",)),
    "SeparationCommand": (_SEPARATION_COMMAND,),
    "EsStatus": (EsStatus._fields,),
    "LinkFrame": (("received", "fault", f"{_LEADER}tick"), _LEADER_STATE),
    "LinkDiagnostics": (LinkDiagnostics._fields,),
    "WakeLoads": (_WAKE,),
}


@cache
def _reader(kind: str):
    return message_type(kind).reader(("tick",), *_READ_FIELDS[kind])


def decode(topic: str, data: bytes):
    """(tick, object) from CDR bytes of ``topic``: the inverse of :func:`encode` (WakeLoads: Increments)."""
    kind = TOPICS[topic]
    (k,), *groups = _reader(kind)(data)
    if kind == "Gust":
        return k, np.array(groups[0])
    if kind == "AircraftState":
        return k, State._make(groups[0])
    if kind == "ActuatorCommand":
        return k, Commands._make(groups[0])
    if kind == "Separation":
        exact, eff, (t_star,) = groups
        return k, (Separation._make(exact), Separation._make(eff), t_star)
    if kind == "SeparationCommand":
        return k, SeparationPoint(**dict(zip(_SEPARATION_COMMAND, groups[0])))
    if kind == "EsStatus":
        return k, EsStatus._make(groups[0])
    if kind == "LinkFrame":
        (received, fault, sent_tick), state = groups
        return k, LinkFrame(received, fault, sent_tick, State._make(state) if received else None)
    if kind == "LinkDiagnostics":
        return k, LinkDiagnostics._make(groups[0])
    return k, Increments._make(groups[0])


def tick_messages(k: int, dt_ns: int, out, topics=TOPICS) -> list[tuple[str, bytes]]:
    """(topic, bytes) of the data ``topics`` (default: every one of TOPICS; also the Odometry, not the
    markers) of one in-process tick (a runner.TickOutput)."""
    f = out.follower
    objs = {
        "/leader/gust": out.gust_leader, "/follower/gust": f.gust, "/leader/state": out.leader,
        "/leader/command": out.leader_cmd, "/link/leader_state": out.link, "/follower/state": f.state,
        "/follower/separation": (f.sep, f.eff, f.t_star), "/follower/wake_loads": (f.wake, f.state.lift_coefficient),
        "/follower/separation_command": out.sep_cmd, "/follower/demand": out.demand, "/follower/command": out.cmd,
        "/follower/es_status": out.es, "/follower/link_diagnostics": out.link_diagnostics,
        "/leader/odom": out.leader, "/follower/odom": f.state,
    }
    return [(t, encode(t, k, dt_ns, objs[t])) for t in topics]


def check_topics(names) -> tuple:
    """``names`` as a tuple of data topics in the graph's order; FflightError naming the first unknown one."""
    known = (*TOPICS, *STANDARD_TOPICS)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise FflightError(f"unknown topic '{unknown[0]}': the recorded topics are {', '.join(known)}")
    return tuple(t for t in known if t in names)
