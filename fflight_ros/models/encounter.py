"""What the follower meets at one tick, in one compiled kernel (thesis §3.7-§3.9).

Its separation from the leader (Eq. 3.14), the frozen field's gust t* = xi b / V later
(models/turbulence.FrozenField), the effective separation that gust shifts the wake to
(Eq. 3.15) and the wake's loads there (Eq. 3.17). Each equation is its module's own
function (jitable): the kernel only chains them, so the per-tick chain costs one call.
"""
from __future__ import annotations

from ._jit import njit
from .aerodynamics import air_data
from .separation import effective, separation, time_separation
from .turbulence import delayed_into
from .wake import wake_loads

__all__ = ["ENCOUNTER_FIELDS", "OK", "NEGATIVE_DELAY", "BEYOND_DELAY_LINE", "encounter"]

#: what :func:`encounter` writes into ``out``, in order: exact and effective separation [b], t* [s]
ENCOUNTER_FIELDS = ("xi", "eta", "zeta", "xi_eff", "eta_eff", "zeta_eff", "t_star")
#: :func:`encounter`'s outcomes: all written; the follower ahead of the leader (t* < 0); t* beyond the
#: frozen field's delay line (only the exact separation written, in both)
OK, NEGATIVE_DELAY, BEYOND_DELAY_LINE = 0, 1, 2


@njit
def encounter(leader_north, leader_east, leader_down, track, CL_leader, x, samples, newest, count, dt, span,
              wake_shift_eta, wake_shift_zeta, geo, out, gust, wake):
    """The follower's separation, gust and wake loads for its state ``x`` (12,) behind the leader.

    leader_north, leader_east, leader_down : the leader's position [m]; track : Eq. 3.14's Psi* [rad];
    CL_leader : its lift coefficient; samples, newest, count : the frozen field's ring of the leader's
    gusts (FrozenField), dt : its tick [s]; span : b [m]; wake_shift_eta, wake_shift_zeta : how far the
    wake has moved [b]; geo : WakeGeometry.
    Writes ``out`` (7,) (ENCOUNTER_FIELDS), the follower's gust ``gust`` (6,) and the loads ``wake`` (8,)
    (WakeLoads.vector()); returns OK, NEGATIVE_DELAY or BEYOND_DELAY_LINE.
    """
    sep = separation((leader_north, leader_east, leader_down), track, (x[9], x[10], x[11]), span)
    out[0], out[1], out[2] = sep.xi, sep.eta, sep.zeta
    t_star = time_separation(sep.xi, span, air_data(x[0], x[1], x[2])[0])
    if t_star < 0.0:
        return NEGATIVE_DELAY
    if not delayed_into(samples, newest, count, t_star / dt, gust):
        return BEYOND_DELAY_LINE
    eff = effective(sep, gust[1], gust[2], air_data(x[0] - gust[0], x[1] - gust[1], x[2] - gust[2])[0])
    out[3], out[4], out[5], out[6] = eff.xi, eff.eta, eff.zeta, t_star
    # a moved wake: the follower sees it as if displaced the other way
    loads = wake_loads(eff.eta - wake_shift_eta, eff.zeta - wake_shift_zeta, CL_leader, geo)
    wake[0], wake[1], wake[2], wake[3] = loads.dCD_per_CLk, loads.dCL, loads.dCY, loads.dCl
    wake[4], wake[5], wake[6] = loads.dCm, loads.dCn_fixed, loads.dCn_per_CLk
    wake[7] = 1.0 if loads.total_lift else 0.0
    return OK
