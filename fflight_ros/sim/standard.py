"""Standard ROS messages for viewers: each aircraft's nav_msgs/Odometry and a
visualization_msgs/MarkerArray of the formation and the leader's wake (REP 103 / REP 105 frames).

The thesis' topics keep its NED world ("ned") and FRD body frames ("leader/base_link_frd");
these are in the ENU world frame ``WORLD_FRAME`` (x east, y north, z up, the same origin) with
FLU body frames "leader/base_link", "follower/base_link" (x forward, y left, z up), which is what
RViz and Foxglove's 3D panel draw. Odometry's twist is in the body frame (its child frame), as
nav_msgs defines it. The messages are built and CDR-serialised with rosbags' Kilted type store (no
rclpy), so the viz node and the in-process runner write the same bytes.
"""
from __future__ import annotations

import math
import struct
from functools import cache

import numpy as np

from ..models.separation import leader_track, wake_point_ned
from ..models.wake import vortex_lines

__all__ = ["WORLD_FRAME", "ODOMETRY_TYPE", "MARKERS_TYPE", "STANDARD_TOPICS", "MARKER_EVERY_TICKS",
           "enu_position", "flu_orientation", "flu_twist", "odometry", "odometry_message", "markers",
           "standard_schema", "Viewer"]

WORLD_FRAME = "world"
ODOMETRY_TYPE = "nav_msgs/msg/Odometry"
MARKERS_TYPE = "visualization_msgs/msg/MarkerArray"
#: topic -> type; the markers are published every MARKER_EVERY_TICKS ticks
STANDARD_TOPICS = {"/leader/odom": ODOMETRY_TYPE, "/follower/odom": ODOMETRY_TYPE,
                   "/formation/markers": MARKERS_TYPE}
#: 5 Hz at the 50 Hz exchange rate: enough for a viewer
MARKER_EVERY_TICKS = 10

#: NED -> ENU coordinates (its own inverse)
_NED_ENU = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])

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


def enu_position(state) -> tuple[float, float, float]:
    """(x east, y north, z up) [m] of an AircraftState's NED position."""
    return (state.east_m, state.north_m, -state.down_m)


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


def odometry_message(k: int, dt_ns: int, state, aircraft: str) -> bytes:
    """nav_msgs/Odometry CDR of ``aircraft``'s State at tick k, built as a rosbags message (the
    reference :func:`odometry` packs directly; no covariance: the simulation's truth)."""
    t = _store().types
    linear, angular = flu_twist(state)
    zero = np.zeros(36)
    msg = t[ODOMETRY_TYPE](
        _header(k, dt_ns, WORLD_FRAME), f"{aircraft}/base_link",
        t["geometry_msgs/msg/PoseWithCovariance"](_pose(enu_position(state), flu_orientation(state)), zero),
        t["geometry_msgs/msg/TwistWithCovariance"](
            t["geometry_msgs/msg/Twist"](_vector(t["geometry_msgs/msg/Vector3"], linear),
                                         _vector(t["geometry_msgs/msg/Vector3"], angular)), zero))
    return bytes(_store().serialize_cdr(msg, ODOMETRY_TYPE))


def _cdr_string(text: str, offset: int) -> bytes:
    """A CDR string at ``offset`` bytes into the body: its 4-byte alignment, length, text, NUL."""
    raw = text.encode() + b"\0"
    return b"\0" * (-offset % 4) + struct.pack("<I", len(raw)) + raw


@cache
def _odometry_layout(aircraft: str) -> bytes:
    """The frame ids of an Odometry, CDR-aligned for the 85 doubles that follow (constant per aircraft)."""
    body = _cdr_string(WORLD_FRAME, 8)
    body += _cdr_string(f"{aircraft}/base_link", 8 + len(body))
    return body + b"\0" * (-(8 + len(body)) % 8)


_STAMP = struct.Struct("<4siI")
_ODOMETRY = struct.Struct("<85d")
_NO_COVARIANCE = (0.0,) * 36


def odometry(k: int, dt_ns: int, state, aircraft: str) -> bytes:
    """nav_msgs/Odometry CDR of ``aircraft``'s State at tick k: the bytes of :func:`odometry_message`,
    packed in one step (the layout is fixed: a stamp, two frame ids, 85 doubles)."""
    sec, nsec = divmod(k * dt_ns, 1_000_000_000)
    linear, angular = flu_twist(state)
    return (_STAMP.pack(b"\x00\x01\x00\x00", sec, nsec) + _odometry_layout(aircraft)
            + _ODOMETRY.pack(*enu_position(state), *flu_orientation(state), *_NO_COVARIANCE, *linear, *angular,
                             *_NO_COVARIANCE))


def _marker(k, dt_ns, ns, kind, pose, scale, points=(), delete=False):
    t = _store().types
    M = t["visualization_msgs/msg/Marker"]
    P = t["geometry_msgs/msg/Point"]
    return M(_header(k, dt_ns, WORLD_FRAME), ns, 0, kind, M.DELETE if delete else M.ADD, pose,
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


def _enu(ned) -> np.ndarray:
    return np.asarray(ned, dtype=float) @ _NED_ENU.T


def markers(k: int, dt_ns: int, leader, follower, command, status, track: float, span: float, core_radius_b: float,
            length_b: float, outline, wake_shift=(0.0, 0.0)) -> bytes:
    """visualization_msgs/MarkerArray CDR of tick k, every marker in the ENU world frame.

    ``leader``, ``follower``: States; ``command``: the separation command (SeparationPoint);
    ``status``: the EsStatus (its estimate drawn while the ES runs); ``track``: the wake frame's Psi*
    [rad]; the horseshoe vortex ``length_b`` aft and moved by ``wake_shift`` (eta, zeta) [b], its
    lines as wide as the vortex core (2 mu b); ``outline``: body-frame line points of an aircraft.
    """
    t = _store().types
    M = t["visualization_msgs/msg/Marker"]
    lead = (leader.north_m, leader.east_m, leader.down_m)
    lines = vortex_lines(length_b, *wake_shift).reshape(-1, 3)
    wake = _enu([wake_point_ned(lead, track, *p, span) for p in lines])
    identity = _pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    out = [_marker(k, dt_ns, name, M.LINE_LIST, _pose(enu_position(s), flu_orientation(s)), (0.5, 0, 0), outline)
           for name, s in (("leader", leader), ("follower", follower))]
    out.append(_marker(k, dt_ns, "wake", M.LINE_LIST, identity, (2.0 * core_radius_b * span, 0, 0), wake))
    point = _enu(wake_point_ned(lead, track, command.xi_b, command.eta_b, command.zeta_b, span))
    out.append(_marker(k, dt_ns, "command", M.SPHERE, _pose(point, (0, 0, 0, 1)), (_SPHERE_M,) * 3))
    seeking = status.mode not in ("disengaged", "approach")
    estimate = _enu(wake_point_ned(lead, track, command.xi_b, status.eta_hat_b, status.zeta_hat_b, span))
    out.append(_marker(k, dt_ns, "estimate", M.SPHERE, _pose(estimate, (0, 0, 0, 1)), (_SPHERE_M,) * 3,
                       delete=not seeking))
    data = bytes(_store().serialize_cdr(t[MARKERS_TYPE](out), MARKERS_TYPE))
    return data + b"\0" * (-len(data) % 4)       # as DDS delivers it: padded to 4 bytes


class Viewer:
    """The viz node's component: each tick's Odometry of both aircraft, the markers every
    MARKER_EVERY_TICKS ticks; [(topic, bytes)] of what tick k publishes."""

    def __init__(self, setup):
        m, scenario = setup.m, setup.scenario
        self.dt, self.dt_ns, self.span = setup.dt, setup.dt_ns, m.span
        self.mu = m.wake_geometry.mu
        self.length_b = 2.0 * setup.max_xi       # the trailing vortices as far aft as the formation reaches
        self.outline = _outline(m.airframe.geometry)
        self.track = scenario.separation_track
        self.shift = scenario.wake_shift

    def step(self, k: int, leader, follower, command, status) -> list[tuple[str, bytes]]:
        out = [("/leader/odom", odometry(k, self.dt_ns, leader, "leader")),
               ("/follower/odom", odometry(k, self.dt_ns, follower, "follower"))]
        if k % MARKER_EVERY_TICKS == 0:
            shifted = self.shift is not None and k * self.dt >= self.shift.time_s     # as FollowerSide
            shift = (self.shift.eta_b, self.shift.zeta_b) if shifted else (0.0, 0.0)
            out.append(("/formation/markers", markers(k, self.dt_ns, leader, follower, command, status,
                                                      leader_track(leader, self.track), self.span, self.mu,
                                                      self.length_b, self.outline, shift)))
        return out
