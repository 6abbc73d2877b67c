"""Four-engine thrust distribution and thrust loads (thesis §3.5, Eqs. 3.6-3.8).

Total thrust T_h and differential thrust delta_T (both N; delta_T > 0 puts more
thrust on the starboard engines, giving a negative yawing moment, docs/model-choices.md C2) are
split over the four engines (Eq. 3.6) and produce body-axis loads that are
linear in (T_h, delta_T). The ``thesis`` load set is the thesis-compatible
reconstruction of docs/model-choices.md C1 (it reproduces Table 4.1 Condition Four); the
``physical`` set uses CG-relative lever arms (docs/model-choices.md).
"""
from __future__ import annotations

import math
from typing import NamedTuple

__all__ = ["ThrustGains", "thrust_gains", "distribute", "combine"]


class ThrustGains(NamedTuple):
    """Loads per unit thrust: X, Z, M per N of T_h; Y, L, N per N of delta_T ([-] or [m])."""

    X_Th: float
    Z_Th: float
    M_Th: float
    Y_dT: float
    L_dT: float
    N_dT: float


def thrust_gains(engines) -> ThrustGains:
    """Gains of Eqs. 3.7-3.8 for an :class:`~fflight_ros.models.airframe.EngineGeometry`."""
    th, ps = math.radians(engines.tilt_up_deg), math.radians(engines.tilt_inboard_deg)
    aix, aiy, aiz = engines.inboard_m
    aox, aoy, aoz = engines.outboard_m
    cc = math.cos(th) * math.cos(ps)
    if engines.model == "thesis":
        # Eqs. 3.7-3.8 (L723-L740) with the tilt roles made consistent and the
        # rolling arm cos(theta)cos(psi)(a_iy + a_oy) that Table 4.1 Cond. Four needs (docs/model-choices.md C1).
        return ThrustGains(
            X_Th=cc,
            Z_Th=-math.sin(ps),
            M_Th=0.5 * (math.sin(ps) * (aix - aox) + cc * (aiz + aoz)),
            Y_dT=-math.sin(ps),
            L_dT=0.5 * (math.sin(ps) * (aiz + aoz) - cc * (aiy + aoy)),
            N_dT=-0.5 * (math.sin(th) * (aix - aox) + cc * (aiy + aoy)),
        )
    xi, xo = engines.cg_x_m - aix, engines.cg_x_m - aox   # forward of the CG positive
    return ThrustGains(
        X_Th=cc,
        Z_Th=-math.sin(th),
        M_Th=0.5 * (cc * (aiz + aoz) + math.sin(th) * (xi + xo)),
        Y_dT=-math.sin(ps),
        L_dT=0.5 * (math.sin(ps) * (aiz + aoz) - math.sin(th) * (aiy + aoy)),
        N_dT=-0.5 * (cc * (aiy + aoy) + math.sin(ps) * (xi + xo)),
    )


def distribute(T_h: float, delta_T: float) -> tuple[float, float, float, float]:
    """Eq. 3.6: per-engine thrust commands (port outer, port inner, starboard inner, starboard outer) [N]."""
    port = 0.25 * (T_h - delta_T)
    stbd = 0.25 * (T_h + delta_T)
    return port, port, stbd, stbd


def combine(thrusts) -> tuple[float, float]:
    """Inverse of :func:`distribute`: (T_h, delta_T) [N] from the four engine thrusts."""
    po, pi, si, so = thrusts
    return po + pi + si + so, (si + so) - (po + pi)
