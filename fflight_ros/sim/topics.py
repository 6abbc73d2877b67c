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
from collections.abc import Callable
from functools import partial
from operator import attrgetter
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
from .standard import MARKERS_TOPIC, STANDARD_TOPICS, TF_STATIC_TOPIC, TF_TOPIC, TF_TYPE, odometry

__all__ = ["Topic", "DATA_TOPICS", "TOPICS", "FRAMES", "CLOCK_TOPIC", "ROSOUT_TOPIC", "ROSOUT_TYPE",
           "EVENTS_TOPIC", "RECORDED_PROGRESS_TOPIC", "CLOCK_TYPE", "EVENT_TYPE",
           "topic_type", "check_topics", "check_definitions", "stamp", "stamp_ns", "header_ns", "message_ns",
           "encode", "decode",
           "encode_clock", "encode_event", "decode_event", "Event", "tick_messages", "frame_prefix",
           "SEQUENCE_TOPICS"]

class Topic(NamedTuple):
    """One data topic of the tick: what every other table of a topic derives from.

    ``name``; ``type``, its fflight_msgs type; ``frame``, its header.frame_id (before a namespace's
    prefix, :func:`frame_prefix`); ``aircraft``, the message's ``aircraft`` field ("" for none);
    ``publisher``, the node that publishes it (nodes/graph.py); ``output``, the object
    :func:`encode` takes, from an in-process tick's output (a runner.TickOutput).
    """

    name: str
    type: str
    frame: str
    aircraft: str
    publisher: str
    output: Callable


#: every data topic, in the order a tick produces them
DATA_TOPICS = (
    Topic("/leader/gust", "Gust", "leader/base_link_frd", "leader", "turbulence", attrgetter("gust_leader")),
    Topic("/follower/gust", "Gust", "follower/base_link_frd", "follower", "follower", attrgetter("follower.gust")),
    Topic("/leader/state", "AircraftState", "ned", "leader", "leader", attrgetter("leader")),
    Topic("/leader/command", "ActuatorCommand", "leader/base_link_frd", "leader", "leader",
          attrgetter("leader_cmd")),
    Topic("/link/leader_state", "LinkFrame", "ned", "leader", "state_link", attrgetter("link")),
    Topic("/follower/state", "AircraftState", "ned", "follower", "follower", attrgetter("follower.state")),
    Topic("/follower/separation", "Separation", "leader/track", "", "follower",
          lambda out: (out.follower.sep, out.follower.eff, out.follower.t_star)),
    Topic("/follower/wake_loads", "WakeLoads", "follower/stability", "", "follower",
          lambda out: (out.follower.wake, out.follower.state.lift_coefficient)),
    Topic("/follower/separation_command", "SeparationCommand", "leader/track", "", "es_supervisor",
          attrgetter("sep_cmd")),
    Topic("/follower/demand", "ActuatorCommand", "follower/base_link_frd", "follower", "formation_hold",
          attrgetter("demand")),
    Topic("/follower/command", "ActuatorCommand", "follower/base_link_frd", "follower", "complementary_filter",
          attrgetter("cmd")),
    Topic("/follower/es_status", "EsStatus", "leader/track", "", "es_supervisor", attrgetter("es")),
    Topic("/follower/link_diagnostics", "LinkDiagnostics", "", "", "formation_hold",
          attrgetter("link_diagnostics")),
)
#: every data topic and its fflight_msgs type, in the order a tick produces them
TOPICS = {t.name: t.type for t in DATA_TOPICS}
#: header.frame_id of each data topic
FRAMES = {t.name: t.frame for t in DATA_TOPICS}
#: the Odometry topics (sim/standard.py): their aircraft and their value in a runner.TickOutput
_ODOMETRY = {"/leader/odom": ("leader", attrgetter("leader")),
             "/follower/odom": ("follower", attrgetter("follower.state"))}
_AIRCRAFT = {**{t.name: t.aircraft for t in DATA_TOPICS if t.aircraft}, **{n: a for n, (a, _) in _ODOMETRY.items()}}
#: topic -> the object :func:`encode` takes, from an in-process tick's output (a runner.TickOutput)
_OUTPUT = {**{t.name: t.output for t in DATA_TOPICS}, **{n: get for n, (_, get) in _ODOMETRY.items()}}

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
    if topic == TF_STATIC_TOPIC:
        return TF_TYPE
    return TOPICS[topic]


def check_definitions() -> None:
    """Read every topic's message definition now, so a missing or unreadable msg_defs/ is refused
    before a run writes anything (FflightError naming the file)."""
    for topic in (CLOCK_TOPIC, *TOPICS, *STANDARD_TOPICS, TF_STATIC_TOPIC):
        schema(topic_type(topic))
    schema(EVENT_TYPE)


def stamp_ns(k: int, dt_ns: int) -> int:
    """Sim time of tick k [ns]."""
    return k * dt_ns


def stamp(k: int, dt_ns: int) -> tuple[int, int]:
    """(sec, nanosec) of tick k."""
    return divmod(k * dt_ns, 1_000_000_000)


#: the CDR of a rosgraph_msgs/Clock of (sec, nanosec)
_pack_clock = partial(_CLOCK.pack, b"\x00\x01")


def encode_clock(k: int, dt_ns: int) -> bytes:
    """rosgraph_msgs/Clock of tick k, CDR."""
    return _pack_clock(*stamp(k, dt_ns))


def header_ns(data: bytes) -> int:
    """Sim time [ns] in a rosgraph_msgs/Clock, or the header stamp of any message that starts with one."""
    _, sec, nsec = _CLOCK.unpack_from(data)
    return sec * 1_000_000_000 + nsec


#: the topics whose messages are a sequence of stamped items (the stamp follows the sequence's length)
SEQUENCE_TOPICS = (MARKERS_TOPIC, TF_TOPIC, TF_STATIC_TOPIC)


def message_ns(topic: str, data: bytes) -> int:
    """Sim time [ns] of a message of ``topic``: its header stamp (a MarkerArray's and a TFMessage's: their
    first item's, after the sequence length)."""
    return header_ns(data[4:] if topic in SEQUENCE_TOPICS else data)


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
_STAMP = (f"{_LEADER}header.stamp.sec", f"{_LEADER}header.stamp.nanosec")
#: each object's message fields, in the object's own order
_COMMAND = tuple(_COMMAND_FIELDS[n] for n in Commands._fields)
_LEADER_STATE = tuple(_LEADER + n for n in State._fields)
_SEPARATION = tuple(f"{n}_b" for n in Separation._fields)
_SEPARATION_EFF = tuple(f"{n}_eff_b" for n in Separation._fields)
_SEPARATION_COMMAND = ("xi_b", "eta_b", "zeta_b", "retreat")
_WAKE = tuple(_WAKE_FIELDS[n] for n in Increments._fields)

def _link_body(link: LinkFrame, dt_ns: int) -> tuple:
    sec, nsec = stamp(link.sent_tick, dt_ns)
    return (link.received, link.fault, sec, nsec, link.sent_tick, *(link.state if link.received else _NO_STATE))


#: per type: the message fields after the tick, in field order (a topic's aircraft and the carried
#: state's frame are the topic's constants, :func:`_constants`), and ``body(obj, dt_ns)``, their values
#: from the component output (see :func:`encode`; None: the output is those values), packed by a tick packer
_BODIES = {
    "Gust": (_GUST_FIELDS, lambda gust, dt_ns: np.asarray(gust, dtype=float).tolist()),
    "AircraftState": (State._fields, None),
    "ActuatorCommand": (_COMMAND, None),
    "Separation": ((*_SEPARATION, *_SEPARATION_EFF, "time_separation_s"),
                   lambda sep, dt_ns: (*sep[0], *sep[1], sep[2])),
    "WakeLoads": (_WAKE, lambda wake, dt_ns: increments(*wake)),
    "SeparationCommand": (_SEPARATION_COMMAND, lambda point, dt_ns: (point.xi_b, point.eta_b, point.zeta_b,
                                                                     point.retreat)),
    "LinkFrame": (("received", "fault", *_STAMP, f"{_LEADER}tick", *_LEADER_STATE), _link_body),
    "EsStatus": (EsStatus._fields, None),
    "LinkDiagnostics": (LinkDiagnostics._fields, None),
}


def frame_prefix(namespace: str) -> str:
    """What a run in ROS ``namespace`` puts before each frame id: "f2/" in /f2, nothing outside one, so
    that two formations in one domain have disjoint frames (and their transform trees do not mix)."""
    ns = namespace.strip("/")
    return f"{ns}/" if ns else ""


def _constants(topic: str, prefix: str) -> dict:
    """The fields of ``topic`` that hold the same value in every message (frame ids after ``prefix``)."""
    kind = TOPICS[topic]
    if kind == "LinkFrame":
        return {f"{_LEADER}header.frame_id": prefix + FRAMES[topic], f"{_LEADER}aircraft": _AIRCRAFT[topic]}
    return {"aircraft": _AIRCRAFT[topic]} if topic in _AIRCRAFT else {}


#: (topic, frame prefix) -> encode(k, dt_ns, obj), made on first use
_ENCODERS: dict = {}


def _tick_pack(topic: str, prefix: str):
    """``pack(sec, nanosec, k, dt_ns, obj)``: the CDR bytes of data topic ``topic`` (of TOPICS) at tick k,
    stamped (sec, nanosec), from the component output ``obj``."""
    body, packed = _body_packer(topic, prefix)
    if body is None:
        return lambda sec, nsec, k, dt_ns, obj: packed(sec, nsec, k, obj)
    return lambda sec, nsec, k, dt_ns, obj: packed(sec, nsec, k, body(obj, dt_ns))


def _body_packer(topic: str, prefix: str = ""):
    """(body, tick packer) of data topic ``topic``: its values from the component output, and their bytes
    (the frame ids after ``prefix``, :func:`frame_prefix`)."""
    names, body = _BODIES[TOPICS[topic]]
    frame = prefix + FRAMES[topic] if FRAMES[topic] else ""
    return body, message_type(TOPICS[topic]).tick_packer(frame, names, _constants(topic, prefix))


def _encoder(topic: str, prefix: str):
    if topic in (MARKERS_TOPIC, TF_TOPIC, TF_STATIC_TOPIC):
        def enc(k: int, dt_ns: int, data: bytes) -> bytes:      # made by standard.MarkerView / TransformView
            return data
    elif topic in STANDARD_TOPICS:
        aircraft = _AIRCRAFT[topic]

        def enc(k: int, dt_ns: int, state) -> bytes:
            return odometry(k, dt_ns, state, aircraft, prefix)
    else:
        pack = _tick_pack(topic, prefix)

        def enc(k: int, dt_ns: int, obj) -> bytes:
            return pack(*stamp(k, dt_ns), k, dt_ns, obj)
    _ENCODERS[topic, prefix] = enc
    return enc


def encode(topic: str, k: int, dt_ns: int, obj, prefix: str = "") -> bytes:
    """CDR bytes of ``topic`` at tick k from the component output ``obj``.

    obj: Gust - ndarray (6,); AircraftState - State; ActuatorCommand - Commands;
    Separation - (exact, effective, t_star); WakeLoads - (WakeLoads, follower's isolated C_L);
    SeparationCommand - SeparationPoint; EsStatus - EsStatus; LinkFrame - models.link.LinkFrame
    (the carried state keeps the stamp of the tick the leader measured it); LinkDiagnostics - itself;
    an Odometry (sim/standard.py) - the aircraft's State; the markers and the transforms - their bytes
    (standard.MarkerView, standard.TransformView). Frame ids come after ``prefix`` (:func:`frame_prefix`).
    """
    return (_ENCODERS.get((topic, prefix)) or _encoder(topic, prefix))(k, dt_ns, obj)


def _link_frame(k: int, received: bool, fault: str, sent_tick: int, state) -> tuple:
    return k, LinkFrame(received=received, fault=fault, sent_tick=sent_tick,
                        state=State._make(state) if received else None)


#: per type: the groups of message fields :func:`decode` reads after the tick (a group of one name
#: reads that value alone), and the (tick, object) made of the tick and the groups' values
_READ = {
    "Gust": ((_GUST_FIELDS,), lambda k, gust: (k, np.array(gust))),
    "AircraftState": ((State._fields,), lambda k, state: (k, State._make(state))),
    "ActuatorCommand": ((_COMMAND,), lambda k, cmd: (k, Commands._make(cmd))),
    "Separation": ((_SEPARATION, _SEPARATION_EFF, ("time_separation_s",)),
                   lambda k, exact, eff, t_star: (k, (Separation._make(exact), Separation._make(eff), t_star))),
    "SeparationCommand": ((("xi_b",), ("eta_b",), ("zeta_b",), ("retreat",)),
                          lambda k, xi, eta, zeta, retreat: (k, SeparationPoint(xi_b=xi, eta_b=eta, zeta_b=zeta,
                                                                                retreat=retreat))),
    "EsStatus": ((EsStatus._fields,), lambda k, status: (k, EsStatus._make(status))),
    "LinkFrame": ((("received",), ("fault",), (f"{_LEADER}tick",), _LEADER_STATE), _link_frame),
    "LinkDiagnostics": ((LinkDiagnostics._fields,), lambda k, diag: (k, LinkDiagnostics._make(diag))),
    "WakeLoads": ((_WAKE,), lambda k, wake: (k, Increments._make(wake))),
}

#: topic -> decode(data), made on first use
_DECODERS: dict = {}


def _decoder(topic: str):
    kind = TOPICS[topic]
    groups, make = _READ[kind]
    read = message_type(kind).reader(("tick",), *groups)

    def dec(data: bytes):
        return make(*read(data))
    _DECODERS[topic] = dec
    return dec


def decode(topic: str, data: bytes):
    """(tick, object) from CDR bytes of ``topic``: the inverse of :func:`encode` (WakeLoads: Increments)."""
    return (_DECODERS.get(topic) or _decoder(topic))(data)


def tick_messages(k: int, dt_ns: int, out, topics=TOPICS, prefix: str = "") -> list[tuple[str, bytes]]:
    """(topic, bytes) of the data ``topics`` (default: every one of TOPICS; also the Odometry, not the
    markers) of one in-process tick (a runner.TickOutput), the frame ids after ``prefix``."""
    return [(t, encode(t, k, dt_ns, _OUTPUT[t](out), prefix)) for t in topics]


class TickEncoder:
    """The /clock message and the data ``topics``' (of TOPICS) of in-process ticks (runner.TickOutput):
    ``encoder(out)`` gives the bytes :func:`encode_clock` and :func:`tick_messages` give (frame ids after
    ``prefix``), in the order
    of ``encoder.topics``, each topic's output and packer (:meth:`MessageType.tick_packer`) bound once,
    the stamp made once a tick."""

    def __init__(self, topics, dt_ns: int, prefix: str = ""):
        unknown = [t for t in topics if t not in TOPICS]
        if unknown:
            raise FflightError(f"{unknown[0]}: not a data topic of the tick")
        self.topics = (CLOCK_TOPIC, *topics)
        self.dt_ns = dt_ns
        self._steps = tuple((_OUTPUT[t], *_body_packer(t, prefix)) for t in topics)

    def __call__(self, out) -> list:
        k, dt_ns = out.tick, self.dt_ns
        sec, nsec = stamp(k, dt_ns)
        datas = [_pack_clock(sec, nsec)]
        for get, body, packed in self._steps:
            obj = get(out)
            datas.append(packed(sec, nsec, k, obj if body is None else body(obj, dt_ns)))
        return datas


def check_topics(names) -> tuple:
    """``names`` as a tuple of data topics in the graph's order; FflightError naming the first unknown one."""
    known = (*TOPICS, *STANDARD_TOPICS, TF_STATIC_TOPIC)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise FflightError(f"unknown topic '{unknown[0]}': the recorded topics are {', '.join(known)}")
    return tuple(t for t in known if t in names)
