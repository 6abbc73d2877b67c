"""Complementary-filter control-authority distribution (thesis §6.2, L1968-L2085; docs/controller-design.md K9-K12).

Stage 1 splits the aileron demand: the high-pass part stays on the aileron, the low-pass
part (tau_1) is geared by 1/K_ar onto the rudder, where the induced sideslip carries the
wake's rolling moment through C_l_beta, beyond a steady share that may stay on the aileron (the
least-thrust allocation, control/design.py ``allocate``: the aileron costs no drag in Eq. 3.10,
the sideslip and rudder do); the rudder share is limited so the sideslip
stays below its limit, and what is clipped returns to the aileron. Stage 2 (optional)
splits that rudder share again: the mid band stays on the rudder, the low-pass part
(tau_2) is geared by K_rt onto differential thrust, limited to a fraction of the thrust
command, the clipped part returning to the rudder. Each pair is exactly complementary
(high-pass = input - low-pass).
"""
from __future__ import annotations

import numpy as np

from ..models.aircraft import Commands
from .blocks import LowPass, clamp

__all__ = ["MODES", "rudder_gearing", "thrust_gearing", "rudder_share_limit", "ComplementaryFilter"]

MODES = ("off", "rudder", "rudder_thrust")


def rudder_gearing(aero) -> float:
    """K_ar of Eq. 6.5: degrees of aileron one degree of rudder replaces ((C_n_dr / C_n_b) C_l_b + C_l_dr) / C_l_da."""
    return ((aero.Cn_delta_r / aero.Cn_beta) * aero.Cl_beta + aero.Cl_delta_r) / aero.Cl_delta_a


def thrust_gearing(trim_three, trim_four) -> float:
    """K_rt [N/rad]: delta_T of Table 4.1 Cond. Four over delta_R of Cond. Three (L2061)."""
    return trim_four.delta_T / trim_three.delta_r


def rudder_share_limit(at_limit, reference, K_dpdr, M_dpdr, K_ar: float, sign: float) -> float:
    """Rudder share r1 [rad] at which the closed lateral loop settles at the sideslip of ``at_limit``.

    at_limit : TrimResult of the follower (straight and level, delta_T = 0) with beta at the limit;
    reference : the trim the DPDR law's states are measured from (isolated cruise);
    K_dpdr (2x4), M_dpdr (2x2) : the DPDR law; K_ar, sign : the rudder gearing.
    In that steady state the rudder share sits on its limit r1 and the aileron carries the rest
    (delta_a = d_a - sign K_ar r1, delta_r = d_r + r1); the cross-track loop's bank command phi_c
    is whatever holds the track. The DPDR law then gives two linear equations in (phi_c, r1).
    The closed DPDR loop's own sideslip per rudder (gains G0_dpdr) is not that limit: the
    cross-track loop around it winds the aileron demand up until the wake's roll is carried.
    """
    K, M = np.asarray(K_dpdr, dtype=float), np.asarray(M_dpdr, dtype=float)
    x = np.array([at_limit.beta - reference.beta, 0.0, 0.0, at_limit.phi - reference.phi])
    A = np.array([[M[0, 0], -sign * abs(K_ar)], [M[1, 0], 1.0]])
    rhs = np.array([at_limit.delta_a - reference.delta_a + K[0] @ x, at_limit.delta_r - reference.delta_r + K[1] @ x])
    return abs(float(np.linalg.solve(A, rhs)[1]))


class ComplementaryFilter:
    """Actuator command from the raw demand.

    Parameters
    ----------
    settings : FilterSettings; mode : 'off' | 'rudder' | 'rudder_thrust'
    diff_thrust_limit_fraction : |delta_T| <= this x the thrust command (0.25 manoeuvres, 0.10 turbulence)
    K_ar : rudder gearing [-]; K_rt : thrust gearing [N/rad]
    rudder_share_max : limit of the rudder share [rad] (`rudder_share_limit`): the steady sideslip
        stays at the sideslip limit there (docs/controller-design.md K11)
    dt : tick [s]
    steady_aileron : the low-passed aileron demand up to this magnitude stays on the aileron [rad];
        only the rest goes to the rudder (0: the thesis' filter, all of it)
    """

    def __init__(self, settings, mode: str, diff_thrust_limit_fraction: float, K_ar: float, K_rt: float,
                 rudder_share_max: float, dt: float, steady_aileron: float = 0.0):
        if mode not in MODES:
            raise ValueError(f"complementary filter mode '{mode}' unknown")
        self.mode = mode
        self.s_ar = settings.rudder_gearing_sign
        self.K_ar = abs(K_ar)
        self.K_rt = K_rt
        self.k_T = diff_thrust_limit_fraction
        self.r1_max = rudder_share_max
        self.a_steady = steady_aileron
        self.lp1 = LowPass(settings.aileron_to_rudder_time_constant_s, dt)
        self.lp2 = LowPass(settings.rudder_to_thrust_time_constant_s, dt)

    def step(self, d: Commands) -> Commands:
        """One tick: redistribute the aileron demand of ``d`` (its delta_T is ignored)."""
        if self.mode == "off":
            return d
        x1 = self.lp1.step(d.delta_a)
        kept, _ = clamp(x1, -self.a_steady, self.a_steady)
        a_hp = d.delta_a - x1 + kept
        r1_raw = self.s_ar * (x1 - kept) / self.K_ar
        r1, _ = clamp(r1_raw, -self.r1_max, self.r1_max)
        delta_a = a_hp + self.s_ar * self.K_ar * (r1_raw - r1)
        if self.mode == "rudder":
            return Commands(d.delta_e, delta_a, d.delta_r + r1, d.T_h, 0.0)
        x2 = self.lp2.step(r1)
        r_hp = r1 - x2
        t_raw = self.K_rt * x2
        lim = self.k_T * d.T_h
        dT, _ = clamp(t_raw, -lim, lim)
        return Commands(d.delta_e, delta_a, d.delta_r + r_hp + (t_raw - dT) / self.K_rt, d.T_h, dT)
