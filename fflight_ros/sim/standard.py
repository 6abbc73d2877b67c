"""Standard ROS messages for viewers: each aircraft's nav_msgs/Odometry, a
visualization_msgs/MarkerArray of the formation and the leader's wake, and the transform tree
(/tf, /tf_static) that joins the viewers' frames to the thesis' (REP 103 / REP 105 frames).

The thesis' topics keep its NED world ("ned") and FRD body frames ("leader/base_link_frd");
these are in the ENU world frame ``WORLD_FRAME`` ("map": x east, y north, z up, the same origin) with
FLU body frames "leader/base_link", "follower/base_link" (x forward, y left, z up), which is what
RViz and Foxglove's 3D panel draw. Odometry's twist is in the body frame (its child frame), as
nav_msgs defines it. /tf carries map -> each base_link at the Odometry's ticks, with its pose;
/tf_static map -> ned and each base_link -> base_link_frd, so a tf2 listener resolves every frame
the thesis' topics name. The messages are built and CDR-serialised with rosbags' Kilted type store (no
rclpy), so the nodes and the in-process runner write the same bytes.
"""
from __future__ import annotations

import math
import struct
from functools import cache
from typing import NamedTuple

import numpy as np

from ..models.separation import leader_track, wake_point_ned
from ..models.wake import vortex_lines

__all__ = ["WORLD_FRAME", "NED_FRAME", "ODOMETRY_TYPE", "MARKERS_TYPE", "TF_TYPE", "TF_TOPIC", "TF_STATIC_TOPIC",
           "STANDARD_TOPICS", "VIEWER_EVERY_TICKS", "transforms_message", "TransformView",
           "enu_position", "flu_orientation", "flu_twist", "odometry", "odometry_message", "MarkerScene",
           "marker_scene", "markers_message", "MarkerPacker", "standard_schema", "MarkerView", "MARKERS_TOPIC"]

WORLD_FRAME = "map"
NED_FRAME = "ned"
AIRCRAFT = ("leader", "follower")
ODOMETRY_TYPE = "nav_msgs/msg/Odometry"
MARKERS_TYPE = "visualization_msgs/msg/MarkerArray"
TF_TYPE = "tf2_msgs/msg/TFMessage"
TF_TOPIC = "/tf"
#: the static transforms: once when the run starts and again at the first recorded tick (after a
#: warm-up), transient-local, so a tf2 listener that joins later still has them
TF_STATIC_TOPIC = "/tf_static"
#: topic -> type, each every VIEWER_EVERY_TICKS ticks: the aircraft nodes publish their Odometry, the ES
#: supervisor the markers and the aircraft's transforms
STANDARD_TOPICS = {"/leader/odom": ODOMETRY_TYPE, "/follower/odom": ODOMETRY_TYPE,
                   "/formation/markers": MARKERS_TYPE, TF_TOPIC: TF_TYPE}
#: 5 Hz at the 50 Hz exchange rate: enough for a viewer (the thesis' own topics carry every tick)
VIEWER_EVERY_TICKS = 10
MARKERS_TOPIC = "/formation/markers"

#: marker colours (r, g, b, a)
_COLOURS = {"leader": (0.2, 0.4, 1.0, 1.0), "follower": (1.0, 0.55, 0.1, 1.0), "wake": (0.6, 0.6, 0.6, 0.5),
            "command": (0.1, 0.8, 0.2, 0.8), "estimate": (0.9, 0.1, 0.1, 0.8)}
#: diameter [m] of the command and estimate spheres
_SPHERE_M = 4.0


@cache
def _store():
    from rosbags.typesys import Stores, get_typestore
    return get_typestore(Stores.ROS2_KILTED)


def standard_schema(type_name: str) -> str:
    """The ros2msg schema text of a standard type (its definition and every nested one), as rosbag2 writes it."""
    return _store().generate_msgdef(type_name, ros_version=2)[0]


def _enu(north, east, down) -> tuple:
    """(x east, y north, z up) of NED coordinates (numbers or arrays)."""
    return east, north, -down


def enu_position(state) -> tuple[float, float, float]:
    """(x east, y north, z up) [m] of an AircraftState's NED position."""
    return _enu(state.north_m, state.east_m, state.down_m)


def _product(a, b) -> tuple:
    """Hamilton product of quaternions (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


#: the NED axes in ENU (half a turn about (1, 1, 0)) and FLU in FRD (half a turn about x), (x, y, z, w)
_Q_ENU_NED = (math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0)
_Q_FRD_FLU = (1.0, 0.0, 0.0, 0.0)


def flu_orientation(state) -> tuple:
    """Quaternion (x, y, z, w) of the FLU body frame in the ENU world, from the Euler angles (3-2-1)
    of the FRD body frame in NED: q = q_ENU<-NED * q(psi, theta, phi) * q_FRD<-FLU."""
    cf, sf = math.cos(state.phi_rad / 2), math.sin(state.phi_rad / 2)
    ct, st = math.cos(state.theta_rad / 2), math.sin(state.theta_rad / 2)
    cp, sp = math.cos(state.psi_rad / 2), math.sin(state.psi_rad / 2)
    q = (sf * ct * cp - cf * st * sp, cf * st * cp + sf * ct * sp, cf * ct * sp - sf * st * cp,
         cf * ct * cp + sf * st * sp)
    return _product(_product(_Q_ENU_NED, q), _Q_FRD_FLU)


def flu_twist(state) -> tuple[tuple, tuple]:
    """(linear [m/s], angular [rad/s]) velocity in the FLU body frame from the FRD body values."""
    return ((state.u_m_s, -state.v_m_s, -state.w_m_s), (state.p_rad_s, -state.q_rad_s, -state.r_rad_s))


def _header(k: int, dt_ns: int, frame: str):
    t = _store().types
    sec, nsec = divmod(k * dt_ns, 1_000_000_000)
    return t["std_msgs/msg/Header"](t["builtin_interfaces/msg/Time"](sec, nsec), frame)


def _vector(cls, v):
    return cls(float(v[0]), float(v[1]), float(v[2]))


def _pose(position, quaternion):
    t = _store().types
    return t["geometry_msgs/msg/Pose"](_vector(t["geometry_msgs/msg/Point"], position),
                                       t["geometry_msgs/msg/Quaternion"](*map(float, quaternion)))


def odometry_message(k: int, dt_ns: int, state, aircraft: str, prefix: str = "") -> bytes:
    """nav_msgs/Odometry CDR of ``aircraft``'s State at tick k, built as a rosbags message (the
    reference :func:`odometry` packs directly; no covariance: the simulation's truth); the frame ids
    after ``prefix`` (sim/topics.frame_prefix)."""
    t = _store().types
    linear, angular = flu_twist(state)
    zero = np.zeros(36)
    msg = t[ODOMETRY_TYPE](
        _header(k, dt_ns, prefix + WORLD_FRAME), f"{prefix}{aircraft}/base_link",
        t["geometry_msgs/msg/PoseWithCovariance"](_pose(enu_position(state), flu_orientation(state)), zero),
        t["geometry_msgs/msg/TwistWithCovariance"](
            t["geometry_msgs/msg/Twist"](_vector(t["geometry_msgs/msg/Vector3"], linear),
                                         _vector(t["geometry_msgs/msg/Vector3"], angular)), zero))
    return bytes(_store().serialize_cdr(msg, ODOMETRY_TYPE))


def transforms_message(k: int, dt_ns: int, transforms) -> bytes:
    """tf2_msgs/TFMessage CDR of ``transforms``, (parent, child, translation (3,) [m], rotation (x, y, z, w)),
    each stamped at tick k, built as rosbags messages and padded to 4 bytes as DDS delivers it."""
    t = _store().types
    msg = t[TF_TYPE]([t["geometry_msgs/msg/TransformStamped"](
        _header(k, dt_ns, parent), child,
        t["geometry_msgs/msg/Transform"](_vector(t["geometry_msgs/msg/Vector3"], translation),
                                         t["geometry_msgs/msg/Quaternion"](*map(float, rotation))))
        for parent, child, translation, rotation in transforms])
    data = bytes(_store().serialize_cdr(msg, TF_TYPE))
    return data + b"\0" * (-len(data) % 4)


def aircraft_transforms(k: int, dt_ns: int, leader, follower, prefix: str = "") -> bytes:
    """/tf of tick k: map -> leader/base_link and map -> follower/base_link, the Odometry's poses (frame
    ids after ``prefix``)."""
    return transforms_message(k, dt_ns, [(prefix + WORLD_FRAME, f"{prefix}{name}/base_link", enu_position(s),
                                          flu_orientation(s)) for name, s in zip(AIRCRAFT, (leader, follower))])


def static_transforms(k: int, dt_ns: int, prefix: str = "") -> bytes:
    """/tf_static stamped at tick k: map -> ned (the NED axes in ENU) and each base_link -> base_link_frd
    (FRD in FLU: half a turn about x); frame ids after ``prefix``."""
    zero = (0.0, 0.0, 0.0)
    return transforms_message(k, dt_ns, [(prefix + WORLD_FRAME, prefix + NED_FRAME, zero, _Q_ENU_NED)]
                              + [(f"{prefix}{a}/base_link", f"{prefix}{a}/base_link_frd", zero, _Q_FRD_FLU)
                                 for a in AIRCRAFT])


class TransformView:
    """The transform tree of a run (the ES supervisor's, which has both aircraft's states): ``step(k,
    leader, follower)`` gives [(topic, CDR)] of tick k: /tf every VIEWER_EVERY_TICKS ticks, /tf_static
    at tick 0 and at the first recorded tick ``first_recorded``; frame ids after ``prefix``."""

    def __init__(self, dt_ns: int, first_recorded: int, prefix: str = ""):
        self.dt_ns, self.first_recorded, self.prefix = dt_ns, first_recorded, prefix

    def step(self, k: int, leader, follower) -> list:
        out = []
        if k in (0, self.first_recorded):
            out.append((TF_STATIC_TOPIC, static_transforms(k, self.dt_ns, self.prefix)))
        if k % VIEWER_EVERY_TICKS == 0:
            out.append((TF_TOPIC, aircraft_transforms(k, self.dt_ns, leader, follower, self.prefix)))
        return out


def _cdr_string(text: str, offset: int) -> bytes:
    """A CDR string at ``offset`` bytes into the body: its 4-byte alignment, length, text, NUL."""
    raw = text.encode() + b"\0"
    return b"\0" * (-offset % 4) + struct.pack("<I", len(raw)) + raw


@cache
def _odometry_layout(aircraft: str, prefix: str) -> bytes:
    """The frame ids of an Odometry, CDR-aligned for the 85 doubles that follow (constant per aircraft)."""
    body = _cdr_string(prefix + WORLD_FRAME, 8)
    body += _cdr_string(f"{prefix}{aircraft}/base_link", 8 + len(body))
    return body + b"\0" * (-(8 + len(body)) % 8)


_STAMP = struct.Struct("<4siI")
_ODOMETRY = struct.Struct("<85d")
_NO_COVARIANCE = (0.0,) * 36


def odometry(k: int, dt_ns: int, state, aircraft: str, prefix: str = "") -> bytes:
    """nav_msgs/Odometry CDR of ``aircraft``'s State at tick k: the bytes of :func:`odometry_message`,
    packed in one step (the layout is fixed: a stamp, two frame ids, 85 doubles)."""
    sec, nsec = divmod(k * dt_ns, 1_000_000_000)
    linear, angular = flu_twist(state)
    return (_STAMP.pack(b"\x00\x01\x00\x00", sec, nsec) + _odometry_layout(aircraft, prefix)
            + _ODOMETRY.pack(*enu_position(state), *flu_orientation(state), *_NO_COVARIANCE, *linear, *angular,
                             *_NO_COVARIANCE))


def _marker(stamp, ns, kind, pose, scale, points=(), delete=False, frame=WORLD_FRAME):
    t = _store().types
    M = t["visualization_msgs/msg/Marker"]
    P = t["geometry_msgs/msg/Point"]
    header = t["std_msgs/msg/Header"](t["builtin_interfaces/msg/Time"](*stamp), frame)
    return M(header, ns, 0, kind, M.DELETE if delete else M.ADD, _pose(pose[:3], pose[3:]),
             _vector(t["geometry_msgs/msg/Vector3"], scale), t["std_msgs/msg/ColorRGBA"](*_COLOURS[ns]),
             t["builtin_interfaces/msg/Duration"](0, 0), False, [_vector(P, p) for p in points], [], "",
             t["sensor_msgs/msg/CompressedImage"](_header(0, 0, ""), "", np.zeros(0, np.uint8)), [], "", "",
             t["visualization_msgs/msg/MeshFile"]("", np.zeros(0, np.uint8)), False)


def _outline(geometry) -> np.ndarray:
    """Line-list points [m] of an aircraft in its FLU body frame: fuselage, wing, tailplane, fin."""
    g = geometry
    tail = -g.tailplane_arm_m
    return np.array([[g.tailplane_arm_m, 0, 0], [tail, 0, 0],
                     [0, g.span_m / 2, 0], [0, -g.span_m / 2, 0],
                     [tail, g.tailplane_span_m / 2, 0], [tail, -g.tailplane_span_m / 2, 0],
                     [-g.tailfin_arm_m, 0, 0], [-g.tailfin_arm_m, 0, g.tailfin_height_m]], dtype=float)


class MarkerScene(NamedTuple):
    """What the markers of one tick show, in the ENU world frame [m]: each aircraft's pose
    (x, y, z, qx, qy, qz, qw), the horseshoe vortex's three segments (6 (x, y, z) points), the
    separation command's and the ES estimate's positions (3,), and whether the ES seeks (the
    estimate is drawn only then)."""

    leader: tuple
    follower: tuple
    wake: tuple
    command: tuple
    estimate: tuple
    seeking: bool


def marker_scene(leader, follower, command, status, track: float, span: float, lines) -> MarkerScene:
    """The MarkerScene of ``leader``, ``follower`` (States), ``command`` (SeparationPoint) and
    ``status`` (EsStatus): ``lines`` the vortex segments' points (xi, eta, zeta) [b] in the wake frame
    of track Psi* [rad] (models.wake.vortex_lines: three segments of two points); the estimate at the
    command's xi."""
    lead = (leader.north_m, leader.east_m, leader.down_m)
    wake = tuple(_enu(*wake_point_ned(lead, track, *p, span)) for segment in lines for p in segment)
    point = _enu(*wake_point_ned(lead, track, command.xi_b, command.eta_b, command.zeta_b, span))
    estimate = _enu(*wake_point_ned(lead, track, command.xi_b, status.eta_hat_b, status.zeta_hat_b, span))
    return MarkerScene((*enu_position(leader), *flu_orientation(leader)),
                       (*enu_position(follower), *flu_orientation(follower)), wake, point, estimate,
                       status.mode not in ("disengaged", "approach"))


def markers_message(stamps, scene: MarkerScene, outline, wake_width_m: float, action=None,
                    frame: str = WORLD_FRAME) -> bytes:
    """visualization_msgs/MarkerArray CDR of ``scene`` built as rosbags messages: the aircraft as line
    lists of ``outline`` (body-frame points), the vortex lines ``wake_width_m`` wide, the command and
    the estimate as spheres, all in ``frame``; ``stamps``: (sec, nsec) of each of the five markers."""
    t = _store().types
    M = t["visualization_msgs/msg/Marker"]
    still = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    out = [_marker(stamps[0], "leader", M.LINE_LIST, scene.leader, (0.5, 0, 0), outline, frame=frame),
           _marker(stamps[1], "follower", M.LINE_LIST, scene.follower, (0.5, 0, 0), outline, frame=frame),
           _marker(stamps[2], "wake", M.LINE_LIST, still, (wake_width_m, 0, 0), scene.wake, frame=frame),
           _marker(stamps[3], "command", M.SPHERE, (*scene.command, *still[3:]), (_SPHERE_M,) * 3, frame=frame),
           _marker(stamps[4], "estimate", M.SPHERE, (*scene.estimate, *still[3:]), (_SPHERE_M,) * 3,
                   delete=not scene.seeking, frame=frame)]
    if action is not None:
        out[4].action = action
    data = bytes(_store().serialize_cdr(t[MARKERS_TYPE](out), MARKERS_TYPE))
    return data + b"\0" * (-len(data) % 4)       # as DDS delivers it: padded to 4 bytes


class MarkerPacker:
    """:func:`markers_message`'s bytes written straight into a copy of one serialised template.

    The array's layout is fixed (five markers, fixed strings and point counts), so rosbags
    serialises it once with a distinct sentinel in every value that changes (the five stamps, the
    poses, the vortex points, the two positions, the estimate's action); their offsets in that
    template are where :meth:`pack` writes each tick's values.
    """

    _BLOCKS = (("leader", 7), ("follower", 7), ("wake", 18), ("command", 3), ("estimate", 3))

    def __init__(self, outline, wake_width_m: float, frame: str = WORLD_FRAME):
        doubles = iter(1.0e300 * (1.0 + i / 1024.0) for i in range(64))
        values = {name: tuple(next(doubles) for _ in range(n)) for name, n in self._BLOCKS}
        stamps = [(2_000_000_001 + i, 3_000_000_001 + i) for i in range(5)]
        action = 1_500_000_001
        wake = values["wake"]
        scene = MarkerScene(values["leader"], values["follower"], tuple(wake[i:i + 3] for i in range(0, 18, 3)),
                            values["command"], values["estimate"], True)
        template = markers_message(stamps, scene, outline, wake_width_m, action, frame)
        self.template = template
        self.stamps = [_offset(template, struct.pack("<iI", *st)) for st in stamps]
        self.blocks = [(_offset(template, struct.pack(f"<{n}d", *values[name])), struct.Struct(f"<{n}d"))
                       for name, n in self._BLOCKS]
        self.action = _offset(template, struct.pack("<i", action))

    def pack(self, k: int, dt_ns: int, scene: MarkerScene) -> bytes:
        buf = bytearray(self.template)
        sec, nsec = divmod(k * dt_ns, 1_000_000_000)
        for offset in self.stamps:
            _STAMP_ONLY.pack_into(buf, offset, sec, nsec)
        values = (scene.leader, scene.follower, [c for p in scene.wake for c in p], scene.command, scene.estimate)
        for (offset, layout), v in zip(self.blocks, values):
            layout.pack_into(buf, offset, *v)
        _ACTION.pack_into(buf, self.action, 0 if scene.seeking else 2)     # Marker.ADD, Marker.DELETE
        return bytes(buf)


_STAMP_ONLY = struct.Struct("<iI")
_ACTION = struct.Struct("<i")


def _offset(data: bytes, pattern: bytes) -> int:
    """Where ``pattern`` is in ``data``, which holds it exactly once."""
    at = data.find(pattern)
    if at < 0 or data.find(pattern, at + 1) >= 0:
        raise AssertionError("marker template: a sentinel is missing or not unique")   # a programming error
    return at


class MarkerView:
    """The formation's markers, every VIEWER_EVERY_TICKS ticks (the ES supervisor's, which has its
    command and estimate and takes the leader's state for the rest), in the world frame after ``prefix``."""

    def __init__(self, setup, prefix: str = ""):
        m, scenario = setup.models, setup.scenario
        self.dt, self.dt_ns, self.span = setup.dt, setup.dt_ns, m.span
        self.scenario = scenario
        #: the trailing vortices drawn as far aft as the formation reaches [b]
        self.length_b = 2.0 * setup.max_xi
        self.markers = MarkerPacker(_outline(m.airframe.geometry), 2.0 * m.wake_geometry.mu * self.span,
                                    prefix + WORLD_FRAME)

    def step(self, k: int, leader, follower, command, status) -> bytes | None:
        """The MarkerArray CDR of tick k (None between the markers' ticks)."""
        if k % VIEWER_EVERY_TICKS:
            return None
        lines = vortex_lines(self.length_b, *self.scenario.wake_offset(k * self.dt))
        scene = marker_scene(leader, follower, command, status,
                             leader_track(leader, self.scenario.separation_track), self.span, lines)
        return self.markers.pack(k, self.dt_ns, scene)
