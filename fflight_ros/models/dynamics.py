"""Six-degree-of-freedom rigid-body dynamics of one aircraft (thesis §3.3-3.4, Eqs. 3.1-3.5, 4.3).

State vector, the one order used everywhere::

    x = [U, V, W, P, Q, R, Phi, Theta, Psi, N, E, D]
        [m/s (body FRD), rad/s (body), rad (Euler 3-2-1), m (NED)]

Controls u = (delta_e, delta_a, delta_r [rad], T_h, delta_T [N]) are the actual
surface positions and engine outputs. Gusts (u_g, v_g, w_g [m/s], p_g, q_g, r_g
[rad/s], body axes) are air motion: the aerodynamics see the air-relative
velocities and rates. The wake enters as the vector of
:meth:`~fflight_ros.models.wake.WakeLoads.vector`.

Flat non-rotating Earth, constant mass, I_xz neglected (L646); position kinematics
use the standard body-to-NED direction cosine matrix (the printed Eq. 3.3 has typos).
The alpha-dot terms make the loads depend on the state derivative; the loop is
linear and is solved exactly (drag terms cancel in alpha-dot, docs/model-choices.md B3).
The kernels take float64 arrays and are compiled by numba when available (_jit).
"""
from __future__ import annotations

import math

import numpy as np

from ._jit import njit
from .aerodynamics import (
    AERO_CONSTANTS,
    K_S,
    K_b,
    K_cbar,
    K_CL_ad,
    K_Cm_ad,
    K_rho,
    aero_constants,
    stability_coefficients,
)
from .thrust import thrust_gains

__all__ = ["STATE_NAMES", "NO_GUST", "NO_WAKE_VECTOR", "Plant", "derivatives", "rk4"]

STATE_NAMES = ("U", "V", "W", "P", "Q", "R", "Phi", "Theta", "Psi", "N", "E", "D")
NO_GUST = np.zeros(6)
NO_WAKE_VECTOR = np.zeros(8)

# rigid-body and thrust constants follow the aero constants in the plant vector
_N_AERO = len(AERO_CONSTANTS)
(K_m, K_Ixx, K_Iyy, K_Izz, K_g, K_X_Th, K_Z_Th, K_M_Th, K_Y_dT, K_L_dT, K_N_dT) = range(_N_AERO, _N_AERO + 11)
# wake vector layout (WakeLoads.vector)
(W_dCD_per_CLk, W_dCL, W_dCY, W_dCl, W_dCm, W_dCn_fixed, W_dCn_per_CLk, W_total_lift) = range(8)


class Plant:
    """Constants of one aircraft as one float64 vector ``c`` (aero, mass, inertias, gravity, thrust)."""

    __slots__ = ("c", "m", "Ixx", "Iyy", "Izz", "g", "thrust")

    def __init__(self, airframe, atmosphere):
        mp = airframe.mass
        self.m, self.Ixx, self.Iyy, self.Izz = mp.mass_kg, mp.Ixx_kg_m2, mp.Iyy_kg_m2, mp.Izz_kg_m2
        self.g = atmosphere.gravity_m_s2
        self.thrust = thrust_gains(airframe.engines)
        self.c = np.concatenate([aero_constants(airframe, atmosphere),
                                 [self.m, self.Ixx, self.Iyy, self.Izz, self.g, *self.thrust]])


@njit
def derivatives(c, x, u, gust, wake):
    """State derivative, shape (12,) in the order of STATE_NAMES, and alpha-dot [rad/s].

    Parameters
    ----------
    c : ndarray, Plant.c
    x : ndarray, shape (>= 9,); only U..Psi matter (the derivative is position-free)
    u : ndarray, shape (5,); delta_e, delta_a, delta_r [rad], T_h, delta_T [N]
    gust : ndarray, shape (6,); u_g, v_g, w_g [m/s], p_g, q_g, r_g [rad/s], body axes
    wake : ndarray, shape (8,); WakeLoads.vector()
    """
    U, V, W, P, Q, R, phi, theta, psi = x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8]
    de, da, dr, Th, dT = u[0], u[1], u[2], u[3], u[4]
    m = c[K_m]
    # air-relative motion (Table 3.1): aerodynamics.air_data's, with U^2 + W^2 kept for alpha-dot
    # (summed in this order, so the airspeed here may differ from air_data's in its last bit)
    Ur, Vr, Wr = U - gust[0], V - gust[1], W - gust[2]
    Vuw2 = Ur * Ur + Wr * Wr
    Vt = math.sqrt(Vuw2 + Vr * Vr)
    alpha = math.atan2(Wr, Ur)
    beta = math.asin(Vr / Vt)
    qS = 0.5 * c[K_rho] * Vt * Vt * c[K_S]
    # isolated coefficients with alpha_dot = 0 first (Eq. 3.10), then wake increments (Eq. 3.18)
    CL, CD, CY, Cl, Cm, Cn = stability_coefficients(
        c, Vt, alpha, beta, P - gust[3], Q - gust[4], R - gust[5], 0.0, de, da, dr)
    CLk = CL + wake[W_dCL] * wake[W_total_lift]
    CD += wake[W_dCD_per_CLk] * CLk
    Cn += wake[W_dCn_fixed] + wake[W_dCn_per_CLk] * CLk
    CL += wake[W_dCL]
    # body axes (Eq. 3.11) and loads (Eq. 3.12); thrust (Eqs. 3.7-3.8); gravity (Eq. 3.5)
    ca, sa = math.cos(alpha), math.sin(alpha)
    cph, sph = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    mg = m * c[K_g]
    X = qS * (-CD * ca + CL * sa) + c[K_X_Th] * Th - mg * sth
    Y = qS * (CY + wake[W_dCY]) + c[K_Y_dT] * dT + mg * cth * sph
    Z = qS * (-CL * ca - CD * sa) + c[K_Z_Th] * Th + mg * cth * cph
    L = qS * c[K_b] * (Cl + wake[W_dCl]) + c[K_L_dT] * dT
    M = qS * c[K_cbar] * (Cm + wake[W_dCm]) + c[K_M_Th] * Th
    N = qS * c[K_b] * Cn + c[K_N_dT] * dT
    # Eq. 4.3 without the alpha-dot terms
    Udot = X / m + V * R - W * Q
    Vdot = Y / m - U * R + W * P
    Wdot = Z / m + U * Q - V * P
    # alpha_dot = (Ur Wdot - Wr Udot) / (Ur^2 + Wr^2); C_L's alpha-dot term feeds back on it
    alpha_dot = (Ur * Wdot - Wr * Udot) / Vuw2 / (1.0 + qS * c[K_CL_ad] / (m * math.sqrt(Vuw2)))
    dCL = c[K_CL_ad] * alpha_dot
    dCD = wake[W_dCD_per_CLk] * dCL
    Udot += qS * (dCL * sa - dCD * ca) / m
    Wdot += qS * (-dCL * ca - dCD * sa) / m
    M += qS * c[K_cbar] * c[K_Cm_ad] * alpha_dot
    N += qS * c[K_b] * wake[W_dCn_per_CLk] * dCL
    Ixx, Iyy, Izz = c[K_Ixx], c[K_Iyy], c[K_Izz]
    # attitude kinematics (Eq. 3.2) and position (body-to-NED DCM)
    qs_rc = Q * sph + R * cph
    cps, sps = math.cos(psi), math.sin(psi)
    xdot = np.empty(12)
    xdot[0] = Udot
    xdot[1] = Vdot
    xdot[2] = Wdot
    xdot[3] = (L - Q * R * (Izz - Iyy)) / Ixx
    xdot[4] = (M - P * R * (Ixx - Izz)) / Iyy
    xdot[5] = (N - P * Q * (Iyy - Ixx)) / Izz
    xdot[6] = P + qs_rc * sth / cth
    xdot[7] = Q * cph - R * sph
    xdot[8] = qs_rc / cth
    xdot[9] = cps * cth * U + (cps * sth * sph - sps * cph) * V + (cps * sth * cph + sps * sph) * W
    xdot[10] = sps * cth * U + (sps * sth * sph + cps * cph) * V + (sps * sth * cph - cps * sph) * W
    xdot[11] = -sth * U + cth * sph * V + cth * cph * W
    return xdot, alpha_dot


@njit
def rk4(c, x, u, gust, wake, h, substeps):
    """``substeps`` classical Runge-Kutta steps of h [s] with inputs held; returns the new state (12,)."""
    for _ in range(substeps):
        k1 = derivatives(c, x, u, gust, wake)[0]
        k2 = derivatives(c, x + 0.5 * h * k1, u, gust, wake)[0]
        k3 = derivatives(c, x + 0.5 * h * k2, u, gust, wake)[0]
        k4 = derivatives(c, x + h * k3, u, gust, wake)[0]
        x = x + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
    return x
