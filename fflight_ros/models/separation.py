"""Relative formation separation, exact and effective (thesis §3.7, Eqs. 3.14-3.15; digest §10).

xi, eta, zeta are the follower's separation from the leader in the leader's
track frame (heading plus sideslip, Psi* = Psi_j + beta_j), normalised by the
span b: xi > 0 follower behind, eta > 0 follower to starboard, zeta > 0 follower
below (digest G8: the printed row 2 of Eq. 3.14 has the opposite sign).
The effective separation shifts the wake with the air: under frozen turbulence the
wake now at the follower drifted for t* = xi b / V with the local gust.
"""
from __future__ import annotations

import math
from typing import NamedTuple

__all__ = ["Separation", "separation", "effective", "time_separation"]


class Separation(NamedTuple):
    """(xi, eta, zeta) [b]."""

    xi: float
    eta: float
    zeta: float


def separation(leader_ned, leader_track: float, follower_ned, span: float) -> Separation:
    """Eq. 3.14 with the digest's signs.

    leader_ned, follower_ned : (N, E, D) [m]; leader_track : Psi_j + beta_j [rad]; span [m].
    """
    dn = follower_ned[0] - leader_ned[0]
    de = follower_ned[1] - leader_ned[1]
    c, s = math.cos(leader_track), math.sin(leader_track)
    return Separation(-(c * dn + s * de) / span, (-s * dn + c * de) / span,
                      (follower_ned[2] - leader_ned[2]) / span)


def effective(sep: Separation, v_gust: float, w_gust: float, airspeed: float) -> Separation:
    """Eq. 3.15, linearised: eta* = eta - xi v_a / V, zeta* = zeta - xi w_a / V.

    v_gust, w_gust: lateral (starboard +) and vertical (down +) gust velocity the
    follower sees now [m/s]; airspeed [m/s]. The printed "omega_a" in zeta* must
    be the vertical gust velocity (gap G9).
    """
    return Separation(sep.xi, sep.eta - sep.xi * v_gust / airspeed, sep.zeta - sep.xi * w_gust / airspeed)


def time_separation(xi: float, span: float, airspeed: float) -> float:
    """t* = xi b / V [s]: how long the frozen field takes from leader to follower."""
    return xi * span / airspeed
