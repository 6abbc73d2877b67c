"""Isolated-flight aerodynamics of the 747 (thesis §3.6, Eqs. 3.9-3.13, Table A.1).

Coefficients are expanded about the linearization point in stability axes
(Eq. 3.10), rotated to body axes by alpha only (Eq. 3.11) and scaled by the
dynamic pressure (Eq. 3.12). Rates are normalised by c/(2 V_LP) or b/(2 V_LP);
the Mach increment is (V - V_LP) / a. Control terms use absolute deflections.

The constants travel as one float64 vector (``aero_constants``; indices ``K_*``)
so the compiled kernels take them at the cost of one array.
"""
from __future__ import annotations

import math

import numpy as np

from ._jit import jitable, njit

__all__ = ["AERO_CONSTANTS", "aero_constants", "air_data", "gust_velocity", "stability_coefficients"]

#: layout of the aero constant vector; rate derivatives are pre-multiplied by c/(2V) or b/(2V)
AERO_CONSTANTS = (
    "rho", "S", "cbar", "b", "a_sound", "V_lp", "alpha_lp", "CL_lp", "CD_lp", "Cm_lp",
    "CL_a", "CL_ad", "CL_de", "CL_M", "CL_q",
    "CD_a", "CD_M", "CD_b", "CD_dr",
    "CY_b", "CY_p", "CY_r", "CY_da", "CY_dr",
    "Cl_b", "Cl_p", "Cl_r", "Cl_da", "Cl_dr",
    "Cm_a", "Cm_ad", "Cm_M", "Cm_q", "Cm_de", "Cm_dr", "Cm_b",
    "Cn_b", "Cn_p", "Cn_r", "Cn_da", "Cn_dr",
)
(K_rho, K_S, K_cbar, K_b, K_a_sound, K_V_lp, K_alpha_lp, K_CL_lp, K_CD_lp, K_Cm_lp,
 K_CL_a, K_CL_ad, K_CL_de, K_CL_M, K_CL_q,
 K_CD_a, K_CD_M, K_CD_b, K_CD_dr,
 K_CY_b, K_CY_p, K_CY_r, K_CY_da, K_CY_dr,
 K_Cl_b, K_Cl_p, K_Cl_r, K_Cl_da, K_Cl_dr,
 K_Cm_a, K_Cm_ad, K_Cm_M, K_Cm_q, K_Cm_de, K_Cm_dr, K_Cm_b,
 K_Cn_b, K_Cn_p, K_Cn_r, K_Cn_da, K_Cn_dr) = range(len(AERO_CONSTANTS))


def aero_constants(airframe, atmosphere) -> np.ndarray:
    """The aero constant vector, shape (len(AERO_CONSTANTS),), SI units and radians."""
    lp = airframe.linearization_point
    g = airframe.geometry
    d = airframe.aerodynamics
    ch = g.mac_m / (2.0 * lp.airspeed_m_s)
    bh = g.span_m / (2.0 * lp.airspeed_m_s)
    values = {
        "rho": atmosphere.rho, "S": g.wing_area_m2, "cbar": g.mac_m, "b": g.span_m,
        "a_sound": atmosphere.speed_of_sound, "V_lp": lp.airspeed_m_s, "alpha_lp": math.radians(lp.alpha_deg),
        "CL_lp": lp.CL, "CD_lp": lp.CD, "Cm_lp": lp.Cm,
        "CL_a": d.CL_alpha, "CL_ad": ch * d.CL_alpha_dot, "CL_de": d.CL_delta_e, "CL_M": d.CL_M, "CL_q": ch * d.CL_q,
        "CD_a": d.CD_alpha, "CD_M": d.CD_M, "CD_b": d.CD_beta, "CD_dr": d.CD_delta,
        "CY_b": d.CY_beta, "CY_p": bh * d.CY_p, "CY_r": bh * d.CY_r, "CY_da": d.CY_delta_a, "CY_dr": d.CY_delta_r,
        "Cl_b": d.Cl_beta, "Cl_p": bh * d.Cl_p, "Cl_r": bh * d.Cl_r, "Cl_da": d.Cl_delta_a, "Cl_dr": d.Cl_delta_r,
        "Cm_a": d.Cm_alpha, "Cm_ad": ch * d.Cm_alpha_dot, "Cm_M": d.Cm_M, "Cm_q": ch * d.Cm_q,
        "Cm_de": d.Cm_delta_e, "Cm_dr": d.Cm_delta_r, "Cm_b": d.Cm_beta,
        "Cn_b": d.Cn_beta, "Cn_p": bh * d.Cn_p, "Cn_r": bh * d.Cn_r, "Cn_da": d.Cn_delta_a, "Cn_dr": d.Cn_delta_r,
    }
    return np.array([values[name] for name in AERO_CONSTANTS], dtype=np.float64)


@jitable
def air_data(U: float, V: float, W: float) -> tuple[float, float, float]:
    """Airspeed [m/s], alpha [rad], beta [rad] from air-relative body velocities (Table 3.1)."""
    Vt = math.sqrt(U * U + V * V + W * W)
    return Vt, math.atan2(W, U), math.asin(V / Vt)


def gust_velocity(u: float, v: float, w: float, airspeed: float, alpha: float, beta: float):
    """Body-axis gust (u_g, v_g, w_g) [m/s] from inertial body velocities [m/s] and air data (airspeed
    [m/s], alpha, beta [rad]): the inertial velocity minus the air-relative one, :func:`air_data` inverted
    (the wind triangle, as an air-data computer estimates the wind)."""
    along = airspeed * math.cos(beta)
    return u - along * math.cos(alpha), v - airspeed * math.sin(beta), w - along * math.sin(alpha)


@njit
def stability_coefficients(k, Vt, alpha, beta, P, Q, R, alpha_dot, delta_e, delta_a, delta_r):
    """Eq. 3.10: (C_L, C_D, C_Y, C_l, C_m, C_n) in stability axes, isolated flight.

    k : constant vector (aero_constants); angles [rad], air-relative rates [rad/s],
    alpha_dot [rad/s], airspeed [m/s].
    """
    da = alpha - k[K_alpha_lp]
    dM = (Vt - k[K_V_lp]) / k[K_a_sound]
    CL = (k[K_CL_lp] + k[K_CL_a] * da + k[K_CL_ad] * alpha_dot + k[K_CL_de] * delta_e + k[K_CL_M] * dM
          + k[K_CL_q] * Q)
    # |beta| and sign(beta) as printed; the table's C_D_delta_a multiplies delta_R (docs/model-choices.md B4).
    sgn = 1.0 if beta > 0.0 else (-1.0 if beta < 0.0 else 0.0)
    CD = k[K_CD_lp] + k[K_CD_a] * da + k[K_CD_M] * dM + k[K_CD_b] * abs(beta) + sgn * k[K_CD_dr] * delta_r
    CY = k[K_CY_b] * beta + k[K_CY_p] * P + k[K_CY_r] * R + k[K_CY_da] * delta_a + k[K_CY_dr] * delta_r
    Cl = k[K_Cl_b] * beta + k[K_Cl_p] * P + k[K_Cl_r] * R + k[K_Cl_da] * delta_a + k[K_Cl_dr] * delta_r
    Cm = (k[K_Cm_lp] + k[K_Cm_a] * da + k[K_Cm_ad] * alpha_dot + k[K_Cm_M] * dM + k[K_Cm_q] * Q
          + k[K_Cm_de] * delta_e + k[K_Cm_dr] * delta_r + k[K_Cm_b] * beta)
    Cn = k[K_Cn_b] * beta + k[K_Cn_p] * P + k[K_Cn_r] * R + k[K_Cn_da] * delta_a + k[K_Cn_dr] * delta_r
    return CL, CD, CY, Cl, Cm, Cn
