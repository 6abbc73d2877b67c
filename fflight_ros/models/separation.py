"""Relative formation separation, exact and effective (thesis §3.7, Eqs. 3.14-3.15, L789-L808).

xi, eta, zeta are the follower's separation from the leader in the leader's track frame,
normalised by the span b: xi > 0 follower behind, eta > 0 follower to starboard, zeta > 0
follower below (docs/model-choices.md D5: the printed row 2 of Eq. 3.14 has the opposite sign).
The track angle Psi* = Psi_j + beta_j (L798) is, with the sideslip of the velocity states,
the leader's course over the ground, along which it lays its wake ('ground'). With the
air-data sideslip ('air', the thesis read literally) the frame turns with the leader's
lateral gust angle, counting the gust a second time after Eq. 3.15 (0.05 b of eta at
xi = 10 in moderate turbulence; docs/model-choices.md D9). Scenarios choose.
The effective separation shifts the wake with the air: under frozen turbulence the
wake now at the follower drifted for t* = xi b / V with the local gust.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from ._jit import jitable

__all__ = ["Separation", "ned_velocity", "state_ned_velocity", "course", "state_course", "motion", "track_angle",
           "leader_track", "separation", "separation_rate", "effective", "time_separation"]


class Separation(NamedTuple):
    """(xi, eta, zeta) [b]."""

    xi: float
    eta: float
    zeta: float


@jitable
def _heading_frame(u, v, w, phi, theta):
    """The velocity (along the heading, across it, down) [m/s]: the body velocities rotated by phi, then theta."""
    sph, cph, sth, cth = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    return cth * u + sth * (sph * v + cph * w), cph * v - sph * w, -sth * u + cth * (sph * v + cph * w)


def ned_velocity(u: float, v: float, w: float, phi: float, theta: float, psi: float) -> tuple[float, float, float]:
    """Velocity over the ground (N, E, D) [m/s] from the body velocity states u, v, w [m/s] and the
    Euler angles [rad] (3-2-1 body-to-NED rotation)."""
    along, across, down = _heading_frame(u, v, w, phi, theta)
    sps, cps = math.sin(psi), math.cos(psi)
    return cps * along - sps * across, sps * along + cps * across, down


def state_ned_velocity(state) -> tuple[float, float, float]:
    """`ned_velocity` of an AircraftState-like ``state`` (fields u_m_s, v_m_s, w_m_s, phi_rad, theta_rad, psi_rad)."""
    return ned_velocity(state.u_m_s, state.v_m_s, state.w_m_s, state.phi_rad, state.theta_rad, state.psi_rad)


@jitable
def course(u: float, v: float, w: float, phi: float, theta: float, psi: float) -> float:
    """Course over the ground chi [rad] from the body velocity states u, v, w [m/s] and the Euler angles [rad].

    With phi = 0 and theta = alpha (level flight) chi = psi + beta.
    """
    along, across, _ = _heading_frame(u, v, w, phi, theta)
    return psi + math.atan2(across, along)


def state_course(state) -> float:
    """`course` of an AircraftState-like ``state`` (fields u_m_s, v_m_s, w_m_s, phi_rad, theta_rad, psi_rad)."""
    return course(state.u_m_s, state.v_m_s, state.w_m_s, state.phi_rad, state.theta_rad, state.psi_rad)


@jitable
def motion(u: float, v: float, w: float, phi: float, theta: float, psi: float):
    """(`ned_velocity`, `course`) of the body velocity states u, v, w [m/s] and the Euler angles [rad],
    the same values from one rotation."""
    along, across, down = _heading_frame(u, v, w, phi, theta)
    sps, cps = math.sin(psi), math.cos(psi)
    return (cps * along - sps * across, sps * along + cps * across, down), psi + math.atan2(across, along)


@jitable
def track_angle(air: bool, psi: float, beta: float, course: float) -> float:
    """Eq. 3.14's Psi* [rad] of the leader: ``air``, its heading psi plus its air-data sideslip beta
    (the thesis read literally; in turbulence the frame turns with the leader's lateral gust
    angle); else its ground ``course``."""
    return psi + beta if air else course


def leader_track(state, frame: str, course: float | None = None) -> float:
    """:func:`track_angle` of the leader's AircraftState-like ``state`` in ``frame`` 'air' or
    'ground' (``course``: `state_course`, when the caller has it already)."""
    if frame == "air":
        return track_angle(True, state.psi_rad, state.beta_rad, 0.0)
    return state_course(state) if course is None else course


@jitable
def separation(leader_ned, leader_track: float, follower_ned, span: float) -> Separation:
    """Eq. 3.14 with the signs of docs/model-choices.md D5.

    leader_ned, follower_ned : (N, E, D) [m]; leader_track : Psi* [rad] (`leader_track`); span [m].
    """
    dn = follower_ned[0] - leader_ned[0]
    de = follower_ned[1] - leader_ned[1]
    c, s = math.cos(leader_track), math.sin(leader_track)
    return Separation(-(c * dn + s * de) / span, (-s * dn + c * de) / span,
                      (follower_ned[2] - leader_ned[2]) / span)


def wake_point_ned(leader_ned, leader_track: float, xi: float, eta: float, zeta: float, span: float):
    """(N, E, D) [m] of the point at separation (xi, eta, zeta) [b] from the leader: :func:`separation`
    inverted (xi behind +, eta starboard of the track Psi* [rad] +, zeta below +)."""
    c, s = math.cos(leader_track), math.sin(leader_track)
    return (leader_ned[0] - span * (c * xi + s * eta), leader_ned[1] + span * (c * eta - s * xi),
            leader_ned[2] + span * zeta)


@jitable
def separation_rate(leader_vel_ned, leader_track: float, follower_vel_ned, span: float) -> Separation:
    """(xi', eta', zeta') [b/s]: Eq. 3.14 differentiated at a constant track angle Psi* [rad].

    leader_vel_ned, follower_vel_ned : velocities over the ground (N, E, D) [m/s] (`state_ned_velocity`).
    The frame's own turn (Psi*' times the separation) is left out: at xi = 10 b it is 0.6 m/s of
    eta' b per mrad/s of the leader's turn rate, and none of xi'.
    """
    return separation(leader_vel_ned, leader_track, follower_vel_ned, span)


@jitable
def effective(sep: Separation, v_gust: float, w_gust: float, airspeed: float) -> Separation:
    """Eq. 3.15, linearised: eta* = eta - xi v_a / V, zeta* = zeta - xi w_a / V.

    v_gust, w_gust: lateral (starboard +) and vertical (down +) gust velocity the
    follower sees now [m/s]; airspeed [m/s]. The printed "omega_a" in zeta* must
    be the vertical gust velocity (docs/model-choices.md D6).
    """
    return Separation(sep.xi, sep.eta - sep.xi * v_gust / airspeed, sep.zeta - sep.xi * w_gust / airspeed)


@jitable
def time_separation(xi: float, span: float, airspeed: float) -> float:
    """t* = xi b / V [s]: how long the frozen field takes from leader to follower."""
    return xi * span / airspeed
