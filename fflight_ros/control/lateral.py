"""Lateral autopilot: DPDR law and cross-track control with its PID (thesis §5.2, §6.1.3).

The DPDR law (Eqs. 5.21-5.25) is full-state LQR feedback on (beta, p, r, phi) with a
2x2 input mixing of the roll and sideslip commands. The cross-track loops (Eq. 5.31)
are two cascaded P loops, y -> y-dot command -> bank command (saturated); in
formation a PID around them removes the wake side force's steady error (L1887),
reconstructed like the altitude PID (§6.1.3, L1868-L1938; docs/controller-design.md K3). y is positive to
starboard of the track.

The law's sideslip is a complementary blend (:class:`SideslipBlend`): the inertial sideslip
of the velocity over the ground, plus the low-passed difference of the air-data sideslip from
it, so the steady air-relative sideslip is kept and the gusts' fast part does not reach the
rudder (docs/controller-design.md K17).

In formation a roll-axis disturbance observer (:class:`RollObserver`) cancels with aileron the
roll acceleration the isolated model does not explain: a step of the wake's rolling moment is
otherwise a bank error the proportional law leaves to the 30 s cross-track loop, after the
follower has drifted (K18).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .blocks import LowPass, clamp
from .gains import LateralGains

__all__ = ["LatMeasurement", "SideslipBlend", "RollObserver", "LateralAutopilot"]


class LatMeasurement(NamedTuple):
    """y [m] starboard of the track, ydot [m/s], beta [rad] (air data), p, r [rad/s], phi [rad];
    aileron, rudder: actual positions [rad] (for anti-windup); beta_inertial [rad]: the sideslip
    of the velocity over the ground (asin(v / |V|) of the body velocities)."""

    y: float
    ydot: float
    beta: float
    p: float
    r: float
    phi: float
    aileron: float
    rudder: float
    beta_inertial: float


class SideslipBlend:
    """beta_hat = beta_i + LPF(beta_air - beta_i), LPF = 1 / (tau s + 1).

    Equivalently LPF(beta_air) + HPF(beta_i): the air data below 1/tau [rad/s], the inertial
    sideslip above. tau [s] = 0 passes the air data alone (the thesis' law, Eq. 5.21).
    """

    __slots__ = ("lp",)

    def __init__(self, tau: float, dt: float):
        self.lp = LowPass(tau, dt) if tau > 0.0 else None

    def step(self, beta_air: float, beta_inertial: float) -> float:
        """The law's sideslip of this tick [rad]."""
        if self.lp is None:
            return beta_air
        return beta_inertial + self.lp.step(beta_air - beta_inertial)


class RollObserver:
    """Roll-axis disturbance observer: d = Q(s) [s p - (L_beta beta + L_p p + L_r r + L_da da + L_dr dr)],
    Q = 1 / (T s + 1), the roll acceleration [rad/s^2] the isolated linear model does not explain.

    The model row is the design model's p-dot row (deviations from the isolated trim; da, dr the
    surfaces' actual positions); s p is taken through Q as (p - Q p) / T, so nothing is
    differentiated. The law cancels d with aileron, d / L_da.
    """

    __slots__ = ("row", "T", "lp_p", "lp_m", "wo")

    def __init__(self, row, T: float, T_washout: float, dt: float):
        self.row = tuple(float(v) for v in row)     # L_beta, L_p, L_r, L_da, L_dr
        self.T = T
        self.lp_p = LowPass(T, dt)
        self.lp_m = LowPass(T, dt)
        self.wo = LowPass(T_washout, dt)

    def _model(self, beta: float, p: float, r: float, da: float, dr: float) -> float:
        """The model's roll acceleration [rad/s^2] for these deviations."""
        Lb, Lp, Lr, Lda, Ldr = self.row
        return Lb * beta + Lp * p + Lr * r + Lda * da + Ldr * dr

    def step(self, beta: float, p: float, r: float, da: float, dr: float) -> float:
        """The disturbance estimate [rad/s^2] from this tick's deviations."""
        d = (p - self.lp_p.step(p)) / self.T - self.lp_m.step(self._model(beta, p, r, da, dr))
        return d - self.wo.step(d)

    def start(self, beta: float, p: float, r: float, da: float, dr: float) -> None:
        """At rest: the estimate starts at the steady residual, washed out."""
        self.lp_p.value = p
        self.lp_m.value = self._model(beta, p, r, da, dr)
        self.wo.value = -self.lp_m.value


class LateralAutopilot:
    """Aileron and rudder commands from a cross-track command (and an optional sideslip command).

    Parameters
    ----------
    gains : LateralGains (config/gains.yaml); limits : autopilot limits (bank command)
    trim : TrimResult; aileron, rudder : ActuatorLimits; dt : tick [s]; pid : cross-track PID on
    sideslip_tau : the sideslip blend's time constant [s] (:class:`SideslipBlend`; 0: air data)
    roll_observer : the aileron also cancels :class:`RollObserver`'s estimate (gains roll_model,
        T_roll_observer, T_roll_observer_washout)
    """

    def __init__(self, gains: LateralGains, limits, trim, aileron, rudder, dt: float, pid: bool = True,
                 sideslip_tau: float = 0.0, roll_observer: bool = False):
        self.g = gains
        self.K = np.asarray(gains.K_dpdr, dtype=float)
        self.M = np.asarray(gains.M_dpdr, dtype=float)
        # the same gains as rows of Python floats for the per-tick law: indexing an array gives
        # numpy scalars, whose arithmetic costs several times a float's (the values are the same)
        self._K_rows, self._M_rows = tuple(map(tuple, self.K.tolist())), tuple(map(tuple, self.M.tolist()))
        self.dt = dt
        self.pid = pid
        self.phi_max = math.radians(limits.roll_command_max_deg)
        self.da_lim = (math.radians(aileron.min_deg), math.radians(aileron.max_deg))
        self.dr_lim = (math.radians(rudder.min_deg), math.radians(rudder.max_deg))
        self.trim = trim
        self.x_y = 0.0
        self.sideslip = SideslipBlend(sideslip_tau, dt)
        self.roll_obs = RollObserver(gains.roll_model, gains.T_roll_observer,
                                     gains.T_roll_observer_washout, dt) if roll_observer else None

    def step(self, m: LatMeasurement, y_c: float, beta_c: float = 0.0):
        """One tick: returns (delta_a command, delta_r command [rad], phi command [rad], any limit active)."""
        g = self.g
        (Ka, Kr), (Ma, Mr) = self._K_rows, self._M_rows
        e_y = y_c - m.y
        r_y = g.K_y_pid_i * (self.x_y + g.K_y_pid_p * e_y - g.K_y_pid_d * m.ydot) if self.pid else y_c
        ydot_c = g.K_y * (r_y - m.y)
        phi_c, sat_phi = clamp(g.K_ydot * (ydot_c - m.ydot), -self.phi_max, self.phi_max)
        beta = self.sideslip.step(m.beta, m.beta_inertial)
        x = (beta - self.trim.beta, m.p, m.r, m.phi - self.trim.phi)
        da = self.trim.delta_a + Ma[0] * phi_c + Ma[1] * beta_c - (
            Ka[0] * x[0] + Ka[1] * x[1] + Ka[2] * x[2] + Ka[3] * x[3])
        dr = self.trim.delta_r + Mr[0] * phi_c + Mr[1] * beta_c - (
            Kr[0] * x[0] + Kr[1] * x[1] + Kr[2] * x[2] + Kr[3] * x[3])
        if self.roll_obs is not None:
            # the model's sideslip is the air data: the rolling moment is the air-relative sideslip's,
            # so a gust's is explained, and only what the model lacks (the wake) is cancelled
            d = self.roll_obs.step(m.beta - self.trim.beta, m.p, m.r, m.aileron - self.trim.delta_a,
                                   m.rudder - self.trim.delta_r)
            da -= d / self.roll_obs.row[3]
        # anti-windup on the surfaces' actual positions: the raw demand may exceed a limit that the
        # complementary filter then relieves, which is not a saturation of this loop (§5.3, L1686-L1706)
        sat_a = not (self.da_lim[0] < m.aileron < self.da_lim[1])
        sat_r = not (self.dr_lim[0] < m.rudder < self.dr_lim[1])
        if self.pid and not (sat_phi or sat_a or sat_r):
            self.x_y += self.dt * e_y
        return da, dr, phi_c, sat_phi or sat_a or sat_r
