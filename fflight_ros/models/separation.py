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

The wake the follower meets was laid t* earlier, where the leader was then. Eq. 3.14 puts it on
the leader's present track; a scenario's ``wake_frame: path`` measures eta and zeta from the
leader's position and course t* earlier instead (:class:`LeaderPath`), so a turn of the leader's
course does not swing the wake 10 spans behind it (docs/model-choices.md D10).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ._jit import jitable

__all__ = ["Separation", "ned_velocity", "state_ned_velocity", "course", "state_course", "motion", "track_angle",
           "leader_track", "separation", "separation_rate", "effective", "time_separation", "PATH_FIELDS", "LeaderPath",
           "lay_point", "from_path"]

#: a row of :class:`LeaderPath`: the leader's position [m] and the cosine and sine of its ground course
PATH_FIELDS = ("north_m", "east_m", "down_m", "cos_course", "sin_course")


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


class LeaderPath:
    """Where the leader flew: a ring of :data:`PATH_FIELDS` rows, one per tick, ``rows`` (n, 5).

    Before tick 0 the leader is taken to have flown straight at its initial ground velocity (a
    trimmed start), so the ring is full from the first tick. ``advance()`` gives the row the
    tick's point goes into (:func:`lay_point`); ``newest`` is that row.
    """

    def __init__(self, dt: float, max_delay_s: float, leader_ned, leader_velocity_ned, leader_course: float):
        n = int(math.ceil(max_delay_s / dt)) + 2
        ago = dt * np.arange(n)[:, None]               # row j: j ticks before tick 0
        self.rows = np.empty((n, len(PATH_FIELDS)))
        self.rows[(-np.arange(n)) % n, :3] = np.asarray(leader_ned) - ago * np.asarray(leader_velocity_ned)
        self.rows[:, 3], self.rows[:, 4] = math.cos(leader_course), math.sin(leader_course)
        self.newest = n - 1          # the row of one tick before tick 0

    def advance(self) -> int:
        """The row of the next tick (it overwrites the oldest)."""
        self.newest = (self.newest + 1) % len(self.rows)
        return self.newest


@jitable
def lay_point(row, leader_ned, leader_course: float) -> None:
    """Write the leader's position (N, E, D) [m] and ground course [rad] into ``row`` (5,) of :class:`LeaderPath`."""
    row[0], row[1], row[2] = leader_ned[0], leader_ned[1], leader_ned[2]
    row[3], row[4] = math.cos(leader_course), math.sin(leader_course)


@jitable
def from_path(point, follower_ned, xi: float, span: float) -> Separation:
    """(xi, eta, zeta) [b] with eta and zeta measured from where the leader was: ``point`` (5,), a
    :class:`LeaderPath` row (interpolated), and its course there; ``xi`` [b] is kept (Eq. 3.14's, the
    wake's age times V / b)."""
    at = separation((point[0], point[1], point[2]), math.atan2(point[4], point[3]), follower_ned, span)
    return Separation(xi, at.eta, at.zeta)
