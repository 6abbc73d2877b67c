"""Isolated-flight aerodynamics of the 747 (thesis §3.6, Eqs. 3.9-3.13, Table A.1).

Coefficients are expanded about the linearization point in stability axes
(Eq. 3.10), rotated to body axes by alpha only (Eq. 3.11) and scaled by the
dynamic pressure (Eq. 3.12). Rates are normalised by c/(2 V_LP) or b/(2 V_LP);
the Mach increment is (V - V_LP) / a. Control terms use absolute deflections.
"""
from __future__ import annotations

import math

__all__ = ["AeroConstants", "air_data", "stability_coefficients", "body_coefficients"]


class AeroConstants:
    """Flat constants of Eq. 3.10, rate derivatives pre-multiplied by c/(2 V_LP) or b/(2 V_LP).

    Plain floats in slots: the coefficient model is evaluated four times per
    integration step, and attribute chains cost more than the arithmetic.
    """

    __slots__ = (
        "rho", "S", "cbar", "b", "a_sound", "V_lp", "alpha_lp", "CL_lp", "CD_lp", "Cm_lp",
        "CL_a", "CL_ad", "CL_de", "CL_M", "CL_q",
        "CD_a", "CD_M", "CD_b", "CD_dr",
        "CY_b", "CY_p", "CY_r", "CY_da", "CY_dr",
        "Cl_b", "Cl_p", "Cl_r", "Cl_da", "Cl_dr",
        "Cm_a", "Cm_ad", "Cm_M", "Cm_q", "Cm_de", "Cm_dr", "Cm_b",
        "Cn_b", "Cn_p", "Cn_r", "Cn_da", "Cn_dr",
    )

    def __init__(self, airframe, atmosphere):
        lp = airframe.linearization_point
        g = airframe.geometry
        d = airframe.aerodynamics
        self.rho = atmosphere.rho
        self.S, self.cbar, self.b = g.wing_area_m2, g.mac_m, g.span_m
        self.a_sound = atmosphere.speed_of_sound
        self.V_lp = lp.airspeed_m_s
        self.alpha_lp = math.radians(lp.alpha_deg)
        self.CL_lp, self.CD_lp, self.Cm_lp = lp.CL, lp.CD, lp.Cm
        ch = g.mac_m / (2.0 * lp.airspeed_m_s)
        bh = g.span_m / (2.0 * lp.airspeed_m_s)
        self.CL_a, self.CL_ad, self.CL_de, self.CL_M, self.CL_q = (
            d.CL_alpha, ch * d.CL_alpha_dot, d.CL_delta_e, d.CL_M, ch * d.CL_q)
        self.CD_a, self.CD_M, self.CD_b, self.CD_dr = d.CD_alpha, d.CD_M, d.CD_beta, d.CD_delta
        self.CY_b, self.CY_p, self.CY_r, self.CY_da, self.CY_dr = (
            d.CY_beta, bh * d.CY_p, bh * d.CY_r, d.CY_delta_a, d.CY_delta_r)
        self.Cl_b, self.Cl_p, self.Cl_r, self.Cl_da, self.Cl_dr = (
            d.Cl_beta, bh * d.Cl_p, bh * d.Cl_r, d.Cl_delta_a, d.Cl_delta_r)
        self.Cm_a, self.Cm_ad, self.Cm_M, self.Cm_q, self.Cm_de, self.Cm_dr, self.Cm_b = (
            d.Cm_alpha, ch * d.Cm_alpha_dot, d.Cm_M, ch * d.Cm_q, d.Cm_delta_e, d.Cm_delta_r, d.Cm_beta)
        self.Cn_b, self.Cn_p, self.Cn_r, self.Cn_da, self.Cn_dr = (
            d.Cn_beta, bh * d.Cn_p, bh * d.Cn_r, d.Cn_delta_a, d.Cn_delta_r)


def air_data(U: float, V: float, W: float) -> tuple[float, float, float]:
    """Airspeed [m/s], alpha [rad], beta [rad] from air-relative body velocities (Table 3.1)."""
    Vt = math.sqrt(U * U + V * V + W * W)
    return Vt, math.atan2(W, U), math.asin(V / Vt)


def stability_coefficients(k: AeroConstants, Vt, alpha, beta, P, Q, R, alpha_dot,
                           delta_e, delta_a, delta_r):
    """Eq. 3.10: (C_L, C_D, C_Y, C_l, C_m, C_n) in stability axes, isolated flight.

    Angles [rad], air-relative rates [rad/s], alpha_dot [rad/s], airspeed [m/s].
    """
    da = alpha - k.alpha_lp
    dM = (Vt - k.V_lp) / k.a_sound
    CL = k.CL_lp + k.CL_a * da + k.CL_ad * alpha_dot + k.CL_de * delta_e + k.CL_M * dM + k.CL_q * Q
    # |beta| and sign(beta) as printed; the table's C_D_delta_a multiplies delta_R (gap G19).
    sgn = (beta > 0.0) - (beta < 0.0)
    CD = k.CD_lp + k.CD_a * da + k.CD_M * dM + k.CD_b * abs(beta) + sgn * k.CD_dr * delta_r
    CY = k.CY_b * beta + k.CY_p * P + k.CY_r * R + k.CY_da * delta_a + k.CY_dr * delta_r
    Cl = k.Cl_b * beta + k.Cl_p * P + k.Cl_r * R + k.Cl_da * delta_a + k.Cl_dr * delta_r
    Cm = (k.Cm_lp + k.Cm_a * da + k.Cm_ad * alpha_dot + k.Cm_M * dM + k.Cm_q * Q
          + k.Cm_de * delta_e + k.Cm_dr * delta_r + k.Cm_b * beta)
    Cn = k.Cn_b * beta + k.Cn_p * P + k.Cn_r * R + k.Cn_da * delta_a + k.Cn_dr * delta_r
    return CL, CD, CY, Cl, Cm, Cn


def body_coefficients(alpha: float, CL: float, CD: float) -> tuple[float, float]:
    """Eq. 3.11: body-axis force coefficients (C_X, C_Z) from stability-axis (C_L, C_D)."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    return -CD * ca + CL * sa, -CL * ca - CD * sa
