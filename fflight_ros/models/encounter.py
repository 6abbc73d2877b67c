"""What the follower meets at one tick, in one compiled kernel (thesis §3.7-§3.9).

Its separation from the leader (Eq. 3.14), the frozen field's gust t* = xi b / V later
(models/turbulence.FrozenField), the effective separation that gust shifts the wake to
(Eq. 3.15), the wake's loads there (Eq. 3.17) and the follower's state report in them. Each equation is its module's own
function (jitable): the kernel only chains them, so the per-tick chain costs one call.
"""
from __future__ import annotations

import numpy as np

from ._jit import njit
from .aerodynamics import air_data
from .aircraft import report
from .separation import course, effective, from_path, lay_point, separation, time_separation, track_angle
from .turbulence import delayed_into
from .wake import geometry_of, wake_loads

__all__ = ["LEADER_FIELDS", "ENCOUNTER_FIELDS", "OK", "NEGATIVE_DELAY", "BEYOND_DELAY_LINE", "encounter"]

#: the leader's AircraftState fields :func:`encounter` takes, in order
LEADER_FIELDS = ("north_m", "east_m", "down_m", "u_m_s", "v_m_s", "w_m_s", "phi_rad", "theta_rad", "psi_rad",
                 "beta_rad", "lift_coefficient")
#: what :func:`encounter` writes into ``out``, in order: exact and effective separation [b], t* [s]
ENCOUNTER_FIELDS = ("xi", "eta", "zeta", "xi_eff", "eta_eff", "zeta_eff", "t_star")
#: :func:`encounter`'s outcomes: all written; the follower ahead of the leader (t* < 0); t* beyond the
#: frozen field's delay line (only the exact separation written, in both)
OK, NEGATIVE_DELAY, BEYOND_DELAY_LINE = 0, 1, 2


@njit
def encounter(air_track, path, path_newest, samples, newest, count, dt, span, wake_shift_eta, wake_shift_zeta,
              geometry, c, x, u, engines, sensed_gusts, out, gust, wake, state, leader_north_m, leader_east_m,
              leader_down_m, leader_u_m_s, leader_v_m_s, leader_w_m_s, leader_phi_rad, leader_theta_rad,
              leader_psi_rad, leader_beta_rad, leader_lift_coefficient):
    """The follower's separation, gust, wake loads and state report behind the leader.

    air_track : Eq. 3.14's Psi* from the leader's air data (else its ground course,
    separation.leader_track); path : None (the wake on the leader's present track, Eq. 3.14) or the
    rows of separation.LeaderPath, path_newest the row this tick's point goes in (the wake laid
    where the leader was t* earlier: the separation's eta and zeta from there); samples, newest,
    count : the frozen field's ring of the leader's gusts (FrozenField), dt : its tick [s]; span : b [m];
    wake_shift_eta, wake_shift_zeta : how far the wake has moved [b]; geometry : WakeGeometry.vector();
    c, x, u, engines, sensed_gusts : the follower's (aircraft.report);
    then the leader's LEADER_FIELDS (``leader_`` before each).
    Writes ``out`` (7,) (ENCOUNTER_FIELDS), the follower's gust ``gust`` (6,), the loads ``wake`` (8,)
    (WakeLoads.vector()) and its report ``state`` (24,) (State's fields); returns OK, NEGATIVE_DELAY
    or BEYOND_DELAY_LINE.
    """
    leader = (leader_north_m, leader_east_m, leader_down_m)
    ground = 0.0 if air_track and path is None else course(leader_u_m_s, leader_v_m_s, leader_w_m_s, leader_phi_rad,
                                                           leader_theta_rad, leader_psi_rad)
    track = track_angle(air_track, leader_psi_rad, leader_beta_rad, ground)
    follower = (x[9], x[10], x[11])
    sep = separation(leader, track, follower, span)
    out[0], out[1], out[2] = sep.xi, sep.eta, sep.zeta
    if path is not None:
        lay_point(path[path_newest], leader, ground)
    t_star = time_separation(sep.xi, span, air_data(x[0], x[1], x[2])[0])
    if t_star < 0.0:
        return NEGATIVE_DELAY
    if not delayed_into(samples, newest, count, t_star / dt, gust):
        return BEYOND_DELAY_LINE
    if path is not None:
        laid = np.empty(path.shape[1])
        if not delayed_into(path, path_newest, path.shape[0], t_star / dt, laid):
            return BEYOND_DELAY_LINE
        sep = from_path(laid, follower, sep.xi, span)
        out[1], out[2] = sep.eta, sep.zeta
    eff = effective(sep, gust[1], gust[2], air_data(x[0] - gust[0], x[1] - gust[1], x[2] - gust[2])[0])
    out[3], out[4], out[5], out[6] = eff.xi, eff.eta, eff.zeta, t_star
    # a moved wake: the follower sees it as if displaced the other way
    loads = wake_loads(eff.eta - wake_shift_eta, eff.zeta - wake_shift_zeta, leader_lift_coefficient,
                       geometry_of(geometry))
    wake[0], wake[1], wake[2], wake[3] = loads.dCD_per_CLk, loads.dCL, loads.dCY, loads.dCl
    wake[4], wake[5], wake[6] = loads.dCm, loads.dCn_fixed, loads.dCn_per_CLk
    wake[7] = 1.0 if loads.total_lift else 0.0
    report(c, x, u, engines, gust, wake, sensed_gusts, state)
    return OK
