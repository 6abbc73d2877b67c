"""The wake's lift on the follower, estimated from its own measurements by the vertical force balance.

What the aircraft must lift follows from its inertial vertical acceleration, bank and thrust:

    L = (m (g - a_down) - T sin(theta)) / (cos(phi) cos(gamma)),    gamma ~ 0 in formation cruise

and what its own (isolated) aerodynamics lift follows from its air data and surfaces, C_L,iso.
The rest, per unit q S, is the wake's:

    delta C_L,w = L / (q S) - C_L,iso,    q = rho V^2 / 2

Expressed as the angle of attack it saves, alpha_w = -delta C_L,w / C_L,alpha, it is the quasi-static
trim pitch's wake part (in level flight theta = alpha): the objective the thesis' pitch stands for
(L2250), without the pitch the follower's own manoeuvring adds (docs/extremum-seeking.md S11).
A constant or slowly varying error of the isolated model (e.g. in C_L,0) does not matter to the
extremum seeking: its band-pass keeps only the dither frequency.
"""
from __future__ import annotations

import math

__all__ = ["wake_lift_alpha"]


def wake_lift_alpha(state, mass_kg: float, gravity_m_s2: float, rho_kg_m3: float, wing_area_m2: float,
                    CL_alpha_per_rad: float) -> float:
    """The angle of attack the wake's lift saves [rad] (positive: the wake lifts), from one tick's state.

    state : an aircraft State (down_accel_m_s2, phi_rad, theta_rad, thrust_n, airspeed_m_s,
    lift_coefficient: the isolated-part stability-axis C_L of its air data and surfaces).
    """
    q = 0.5 * rho_kg_m3 * state.airspeed_m_s ** 2
    lift = (mass_kg * (gravity_m_s2 - state.down_accel_m_s2) - state.thrust_n * math.sin(state.theta_rad)) \
        / math.cos(state.phi_rad)
    return (lift / (q * wing_area_m2) - state.lift_coefficient) / CL_alpha_per_rad
