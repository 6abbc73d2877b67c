"""Six-degree-of-freedom rigid-body dynamics of one aircraft (thesis §3.3-3.4, Eqs. 3.1-3.5, 4.3).

State vector, the one order used everywhere::

    x = [U, V, W, P, Q, R, Phi, Theta, Psi, N, E, D]
        [m/s (body FRD), rad/s (body), rad (Euler 3-2-1), m (NED)]

Controls u = (delta_e, delta_a, delta_r [rad], T_h, delta_T [N]) are the actual
surface positions and engine outputs. Gusts (u_g, v_g, w_g [m/s], p_g, q_g, r_g
[rad/s], body axes) are air motion: the aerodynamics see the air-relative
velocities and rates. The wake enters as :class:`~fflight_ros.models.wake.WakeLoads`.

Flat non-rotating Earth, constant mass, I_xz neglected (L646); position kinematics
use the standard body-to-NED direction cosine matrix (the printed Eq. 3.3 has typos).
The alpha-dot terms make the loads depend on the state derivative; the loop is
linear and is solved exactly (drag terms cancel in alpha-dot, digest §9.5).

Written in plain floats: on 12 states numpy's per-call overhead would dominate.
"""
from __future__ import annotations

import math

from .aerodynamics import AeroConstants, stability_coefficients
from .thrust import thrust_gains
from .wake import NO_WAKE

__all__ = ["STATE_NAMES", "NO_GUST", "Plant", "derivatives", "rk4"]

STATE_NAMES = ("U", "V", "W", "P", "Q", "R", "Phi", "Theta", "Psi", "N", "E", "D")
NO_GUST = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


class Plant:
    """Constants of one aircraft: aero (flat), mass, inertias, thrust gains, gravity."""

    __slots__ = ("aero", "m", "Ixx", "Iyy", "Izz", "g", "thrust")

    def __init__(self, airframe, atmosphere):
        self.aero = AeroConstants(airframe, atmosphere)
        mp = airframe.mass
        self.m, self.Ixx, self.Iyy, self.Izz = mp.mass_kg, mp.Ixx_kg_m2, mp.Iyy_kg_m2, mp.Izz_kg_m2
        self.g = atmosphere.gravity_m_s2
        self.thrust = thrust_gains(airframe.engines)


def derivatives(plant: Plant, U, V, W, P, Q, R, phi, theta, psi, u, gust=NO_GUST, wake=NO_WAKE):
    """State derivative (tuple of 12, order of STATE_NAMES) and alpha-dot [rad/s].

    The derivative does not depend on position (N, E, D): only the first nine
    states are arguments. ``u`` = (delta_e, delta_a, delta_r, T_h, delta_T)
    [rad, rad, rad, N, N]; ``gust`` = (u_g, v_g, w_g, p_g, q_g, r_g) [m/s, rad/s]
    body axes; ``wake`` a WakeLoads.
    """
    de, da, dr, Th, dT = u
    k = plant.aero
    m = plant.m
    # air-relative motion (Table 3.1)
    Ur, Vr, Wr = U - gust[0], V - gust[1], W - gust[2]
    Vuw2 = Ur * Ur + Wr * Wr
    Vt = math.sqrt(Vuw2 + Vr * Vr)
    alpha = math.atan2(Wr, Ur)
    beta = math.asin(Vr / Vt)
    qS = 0.5 * k.rho * Vt * Vt * k.S
    # isolated coefficients with alpha_dot = 0 first (Eq. 3.10), then wake increments (Eq. 3.18)
    CL, CD, CY, Cl, Cm, Cn = stability_coefficients(
        k, Vt, alpha, beta, P - gust[3], Q - gust[4], R - gust[5], 0.0, de, da, dr)
    CLk = CL + wake.dCL if wake.total_lift else CL
    CD += wake.dCD_per_CLk * CLk
    Cn += wake.dCn_fixed + wake.dCn_per_CLk * CLk
    CL += wake.dCL
    # body axes (Eq. 3.11) and loads (Eq. 3.12); thrust (Eqs. 3.7-3.8); gravity (Eq. 3.5)
    ca, sa = math.cos(alpha), math.sin(alpha)
    cph, sph = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    t = plant.thrust
    mg = m * plant.g
    X = qS * (-CD * ca + CL * sa) + t.X_Th * Th - mg * sth
    Y = qS * (CY + wake.dCY) + t.Y_dT * dT + mg * cth * sph
    Z = qS * (-CL * ca - CD * sa) + t.Z_Th * Th + mg * cth * cph
    L = qS * k.b * (Cl + wake.dCl) + t.L_dT * dT
    M = qS * k.cbar * (Cm + wake.dCm) + t.M_Th * Th
    N = qS * k.b * Cn + t.N_dT * dT
    # Eq. 4.3 without the alpha-dot terms
    Udot = X / m + V * R - W * Q
    Vdot = Y / m - U * R + W * P
    Wdot = Z / m + U * Q - V * P
    # alpha_dot = (Ur Wdot - Wr Udot) / (Ur^2 + Wr^2); C_L's alpha-dot term feeds back on it
    alpha_dot = (Ur * Wdot - Wr * Udot) / Vuw2 / (1.0 + qS * k.CL_ad / (m * math.sqrt(Vuw2)))
    dCL = k.CL_ad * alpha_dot
    dCD = wake.dCD_per_CLk * dCL
    Udot += qS * (dCL * sa - dCD * ca) / m
    Wdot += qS * (-dCL * ca - dCD * sa) / m
    M += qS * k.cbar * k.Cm_ad * alpha_dot
    N += qS * k.b * wake.dCn_per_CLk * dCL
    Ixx, Iyy, Izz = plant.Ixx, plant.Iyy, plant.Izz
    # attitude kinematics (Eq. 3.2) and position (body-to-NED DCM)
    qs_rc = Q * sph + R * cph
    cps, sps = math.cos(psi), math.sin(psi)
    return (
        Udot, Vdot, Wdot,
        (L - Q * R * (Izz - Iyy)) / Ixx,
        (M - P * R * (Ixx - Izz)) / Iyy,
        (N - P * Q * (Iyy - Ixx)) / Izz,
        P + qs_rc * sth / cth,
        Q * cph - R * sph,
        qs_rc / cth,
        cps * cth * U + (cps * sth * sph - sps * cph) * V + (cps * sth * cph + sps * sph) * W,
        sps * cth * U + (sps * sth * sph + cps * cph) * V + (sps * sth * cph - cps * sph) * W,
        -sth * U + cth * sph * V + cth * cph * W,
    ), alpha_dot


def rk4(plant: Plant, x, u, gust, wake, dt: float) -> list:
    """One classical Runge-Kutta step of dt [s] with inputs held; returns the new 12-state list."""
    f = derivatives
    U, V, W, P, Q, R, ph, th, ps = x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8]
    h = 0.5 * dt
    a = f(plant, U, V, W, P, Q, R, ph, th, ps, u, gust, wake)[0]
    b = f(plant, U + h * a[0], V + h * a[1], W + h * a[2], P + h * a[3], Q + h * a[4], R + h * a[5],
          ph + h * a[6], th + h * a[7], ps + h * a[8], u, gust, wake)[0]
    c = f(plant, U + h * b[0], V + h * b[1], W + h * b[2], P + h * b[3], Q + h * b[4], R + h * b[5],
          ph + h * b[6], th + h * b[7], ps + h * b[8], u, gust, wake)[0]
    d = f(plant, U + dt * c[0], V + dt * c[1], W + dt * c[2], P + dt * c[3], Q + dt * c[4],
          R + dt * c[5], ph + dt * c[6], th + dt * c[7], ps + dt * c[8], u, gust, wake)[0]
    s = dt / 6.0
    return [xi + s * (ai + 2.0 * (bi + ci) + di) for xi, ai, bi, ci, di in zip(x, a, b, c, d)]
