"""Lateral autopilot: DPDR law and cross-track control with its PID (thesis §5.2, §6.1.3).

The DPDR law (Eqs. 5.21-5.25) is full-state LQR feedback on (beta, p, r, phi) with a
2x2 input mixing of the roll and sideslip commands. The cross-track loops (Eq. 5.31)
are two cascaded P loops, y -> y-dot command -> bank command (saturated); in
formation a PID around them removes the wake side force's steady error (L1887),
reconstructed like the altitude PID (§6.1.3, L1868-L1938; docs/controller-design.md K3). y is positive to
starboard of the track.

The law's sideslip is a complementary blend (:func:`sideslip_blend`): the inertial sideslip
of the velocity over the ground, plus the low-passed difference of the air-data sideslip from
it, so the steady air-relative sideslip is kept and the gusts' fast part does not reach the
rudder (docs/controller-design.md K17).

In formation a roll-axis disturbance observer (:func:`roll_observer`) cancels with aileron the
roll acceleration the isolated model does not explain: a step of the wake's rolling moment is
otherwise a bank error the proportional law leaves to the 30 s cross-track loop, after the
follower has drifted (K18).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..models._jit import jitable
from .blocks import clamp, low_pass_step
from .gains import LateralGains

__all__ = ["LatMeasurement", "PARAMS", "sideslip_blend", "roll_model", "roll_observer", "lateral_law",
           "LateralAutopilot"]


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


#: the law's constants in :attr:`LateralAutopilot.params`, in order: the DPDR rows (K: beta, p, r, phi;
#: M: phi_c, beta_c) of aileron then rudder, the cross-track gains, the bank command limit, the trim,
#: the surfaces' limits, the sideslip blend's low-pass step 1 - exp(-dt / tau), the roll observer's
#: model row, low-pass T [s] and the steps of its low-pass and wash-out, the tick [s], and the switches
#: (1.0 on): cross-track PID, sideslip blend, roll observer
PARAMS = ("K_beta_a", "K_p_a", "K_r_a", "K_phi_a", "K_beta_r", "K_p_r", "K_r_r", "K_phi_r", "M_phi_a", "M_beta_a",
          "M_phi_r", "M_beta_r", "K_ydot", "K_y", "K_y_pid_p", "K_y_pid_i", "K_y_pid_d", "phi_c_max", "beta_trim",
          "phi_trim", "delta_a_trim", "delta_r_trim", "delta_a_min", "delta_a_max", "delta_r_min", "delta_r_max",
          "blend_step", "L_beta", "L_p", "L_r", "L_da", "L_dr", "T_observer", "observer_step", "washout_step", "dt",
          "pid", "blend", "observer")
(K_BETA_A, K_P_A, K_R_A, K_PHI_A, K_BETA_R, K_P_R, K_R_R, K_PHI_R, M_PHI_A, M_BETA_A, M_PHI_R, M_BETA_R, K_YDOT, K_Y,
 K_Y_PID_P, K_Y_PID_I, K_Y_PID_D, PHI_MAX, BETA_TRIM, PHI_TRIM, DA_TRIM, DR_TRIM, DA_MIN, DA_MAX, DR_MIN, DR_MAX,
 BLEND_STEP, L_BETA, L_P, L_R, L_DA, L_DR, T_OBS, OBS_STEP, WO_STEP, DT, PID, BLEND, OBSERVER) = range(len(PARAMS))
#: the states in :attr:`LateralAutopilot.x`: the cross-track integrator [m s], the sideslip blend's
#: low-pass [rad], the roll observer's low-passes of p [rad/s] and of the model [rad/s^2], its wash-out
X_Y, X_BLEND, X_OBS_P, X_OBS_M, X_OBS_WO = range(5)


@jitable
def sideslip_blend(c, x, beta_air, beta_inertial):
    """The law's sideslip [rad]: beta_hat = beta_i + LPF(beta_air - beta_i), LPF = 1 / (tau s + 1).

    Equivalently LPF(beta_air) + HPF(beta_i): the air data below 1/tau [rad/s], the inertial
    sideslip above. Off (the thesis' law, Eq. 5.21): the air data alone. c, x: the law's.
    """
    if c[BLEND] == 0.0:
        return beta_air
    x[X_BLEND] += c[BLEND_STEP] * ((beta_air - beta_inertial) - x[X_BLEND])
    return beta_inertial + x[X_BLEND]


@jitable
def roll_model(c, beta, p, r, da, dr):
    """The design model's roll acceleration [rad/s^2] for these deviations from the isolated trim."""
    return c[L_BETA] * beta + c[L_P] * p + c[L_R] * r + c[L_DA] * da + c[L_DR] * dr


@jitable
def roll_observer(c, x, beta, p, r, da, dr):
    """Roll-axis disturbance estimate [rad/s^2]: d = Q(s) [s p - (L_beta beta + L_p p + L_r r + L_da da +
    L_dr dr)], Q = 1 / (T s + 1), the roll acceleration the isolated linear model does not explain, washed out.

    The deviations from the isolated trim (da, dr the surfaces' actual positions); s p is taken through
    Q as (p - Q p) / T, so nothing is differentiated. The law cancels d with aileron, d / L_da.
    """
    x[X_OBS_P] += c[OBS_STEP] * (p - x[X_OBS_P])
    d = (p - x[X_OBS_P]) / c[T_OBS]
    x[X_OBS_M] += c[OBS_STEP] * (roll_model(c, beta, p, r, da, dr) - x[X_OBS_M])
    d = d - x[X_OBS_M]
    x[X_OBS_WO] += c[WO_STEP] * (d - x[X_OBS_WO])
    return d - x[X_OBS_WO]


@jitable
def lateral_law(c, x, y, ydot, beta, p, r, phi, aileron, rudder, beta_inertial, y_c, beta_c):
    """One tick of the lateral loops: (delta_a, delta_r commands [rad], phi command [rad], any limit active).

    c : PARAMS values (39,); x : the states (5,), advanced in place; the measurement as
    :class:`LatMeasurement`'s fields; y_c [m], beta_c [rad]: the commands.
    """
    pid = c[PID] != 0.0
    e_y = y_c - y
    r_y = c[K_Y_PID_I] * (x[X_Y] + c[K_Y_PID_P] * e_y - c[K_Y_PID_D] * ydot) if pid else y_c
    ydot_c = c[K_Y] * (r_y - y)
    phi_c, sat_phi = clamp(c[K_YDOT] * (ydot_c - ydot), -c[PHI_MAX], c[PHI_MAX])
    b = sideslip_blend(c, x, beta, beta_inertial)
    x0, x1, x2, x3 = b - c[BETA_TRIM], p, r, phi - c[PHI_TRIM]
    da = c[DA_TRIM] + c[M_PHI_A] * phi_c + c[M_BETA_A] * beta_c - (
        c[K_BETA_A] * x0 + c[K_P_A] * x1 + c[K_R_A] * x2 + c[K_PHI_A] * x3)
    dr = c[DR_TRIM] + c[M_PHI_R] * phi_c + c[M_BETA_R] * beta_c - (
        c[K_BETA_R] * x0 + c[K_P_R] * x1 + c[K_R_R] * x2 + c[K_PHI_R] * x3)
    if c[OBSERVER] != 0.0:
        # the model's sideslip is the air data: the rolling moment is the air-relative sideslip's,
        # so a gust's is explained, and only what the model lacks (the wake) is cancelled
        d = roll_observer(c, x, beta - c[BETA_TRIM], p, r, aileron - c[DA_TRIM], rudder - c[DR_TRIM])
        da -= d / c[L_DA]
    # anti-windup on the surfaces' actual positions: the raw demand may exceed a limit that the
    # complementary filter then relieves, which is not a saturation of this loop (§5.3, L1686-L1706)
    sat_a = not (c[DA_MIN] < aileron < c[DA_MAX])
    sat_r = not (c[DR_MIN] < rudder < c[DR_MAX])
    if pid and not (sat_phi or sat_a or sat_r):
        x[X_Y] += c[DT] * e_y
    return da, dr, phi_c, sat_phi or sat_a or sat_r


class LateralAutopilot:
    """Aileron and rudder commands from a cross-track command (and an optional sideslip command).

    Parameters
    ----------
    gains : LateralGains (config/gains.yaml); limits : autopilot limits (bank command)
    trim : TrimResult; aileron, rudder : ActuatorLimits; dt : tick [s]; pid : cross-track PID on
    sideslip_tau : the sideslip blend's time constant [s] (:func:`sideslip_blend`; 0: air data)
    roll_observer : the aileron also cancels :func:`roll_observer`'s estimate (gains roll_model,
        T_roll_observer, T_roll_observer_washout)

    The law (:func:`lateral_law`) runs on ``params`` (PARAMS) and the states ``x``, inside the
    autopilots' compiled steps (control.autopilot, control.formation_hold).
    """

    def __init__(self, gains: LateralGains, limits, trim, aileron, rudder, dt: float, pid: bool = True,
                 sideslip_tau: float = 0.0, roll_observer: bool = False):
        self.g = gains
        self.K = np.asarray(gains.K_dpdr, dtype=float)
        self.M = np.asarray(gains.M_dpdr, dtype=float)
        self.pid = pid
        self.trim = trim
        self.roll_observer = roll_observer
        (Ka, Kr), (Ma, Mr) = gains.K_dpdr, gains.M_dpdr
        values = {**dict(zip(PARAMS[K_BETA_A:K_PHI_R + 1], (*Ka, *Kr), strict=True)),
                  **dict(zip(PARAMS[M_PHI_A:M_BETA_R + 1], (*Ma, *Mr), strict=True)),
                  **{name: getattr(gains, name) for name in PARAMS[K_YDOT:K_Y_PID_D + 1]},
                  "phi_c_max": math.radians(limits.roll_command_max_deg), "beta_trim": trim.beta,
                  "phi_trim": trim.phi, "delta_a_trim": trim.delta_a, "delta_r_trim": trim.delta_r,
                  "delta_a_min": math.radians(aileron.min_deg), "delta_a_max": math.radians(aileron.max_deg),
                  "delta_r_min": math.radians(rudder.min_deg), "delta_r_max": math.radians(rudder.max_deg),
                  "blend_step": low_pass_step(sideslip_tau, dt) if sideslip_tau > 0.0 else 0.0,
                  **dict(zip(PARAMS[L_BETA:L_DR + 1], gains.roll_model, strict=True)),
                  "T_observer": gains.T_roll_observer, "observer_step": low_pass_step(gains.T_roll_observer, dt),
                  "washout_step": low_pass_step(gains.T_roll_observer_washout, dt), "dt": dt,
                  "pid": float(pid), "blend": float(sideslip_tau > 0.0), "observer": float(roll_observer)}
        self.params = np.array([values[name] for name in PARAMS], dtype=np.float64)
        self.x = np.zeros(5)

    x_y = property(lambda self: float(self.x[X_Y]), lambda self, v: self.x.__setitem__(X_Y, v),
                   doc="the cross-track integrator [m s]")

    def start_roll_observer(self, beta: float, p: float, r: float, da: float, dr: float) -> None:
        """At rest (deviations from the isolated trim): the estimate starts at the steady residual, washed out."""
        self.x[X_OBS_P] = p
        self.x[X_OBS_M] = roll_model(self.params, beta, p, r, da, dr)
        self.x[X_OBS_WO] = -self.x[X_OBS_M]
