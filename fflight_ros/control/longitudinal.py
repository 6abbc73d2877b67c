"""Longitudinal autopilot: DQ law, climb rate, auto-thrust and altitude P / PID (thesis §5.1).

Innermost first (Fig. 5.1): the DQ law (pitch-rate damper + normal-acceleration
integral, Eq. 5.5) turns a normal-acceleration command into elevator; the climb-rate
loop (Eq. 5.9) commands normal acceleration; the altitude loop (P, then a PID around
it, Eqs. 5.18-5.20, §5.1.4, L1428-L1515; docs/controller-design.md K3) commands climb
rate; auto-thrust (Eq. 5.15) holds airspeed in parallel. z is positive down
throughout, as the text uses it (L1293, L1349, L1483; the printed Eq. 5.6 has the sign up).
Perturbations are taken from the trim. Integrators use conditional integration (§5.3):
frozen while a limit in their loop, or an inner loop, is active. Stepped once per tick
(forward Euler integrators).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..models._jit import jitable
from .blocks import clamp
from .gains import LongitudinalGains

__all__ = ["LongMeasurement", "PARAMS", "longitudinal_law", "LongitudinalAutopilot"]


class LongMeasurement(NamedTuple):
    """What the longitudinal loops feed back (SI, down +).

    z : altitude variable [m] (down position, or zeta b in formation); zdot [m/s]; zddot [m/s^2];
    airspeed [m/s]; alpha [rad]; q [rad/s]; elevator: actual position [rad] (for anti-windup).
    """

    z: float
    zdot: float
    zddot: float
    airspeed: float
    alpha: float
    q: float
    elevator: float


#: the law's constants in :attr:`LongitudinalAutopilot.params`, in order: the gains, the trim the
#: gains refer to, the command limits, the tick [s], and 1.0 when the altitude PID is on
PARAMS = ("K_alpha", "K_q", "K_zddot_i", "K_zddot_f", "K_zdot", "K_v_p", "K_v_i", "K_z", "K_z_pid_p", "K_z_pid_i",
          "K_z_pid_d", "delta_e_trim", "alpha_trim", "airspeed_trim", "T_h_trim", "zdot_c_max", "zddot_c_max",
          "delta_e_min", "delta_e_max", "T_min", "T_max", "dt", "pid")
(K_ALPHA, K_Q, K_ZDDOT_I, K_ZDDOT_F, K_ZDOT, K_V_P, K_V_I, K_Z, K_Z_PID_P, K_Z_PID_I, K_Z_PID_D, DE_TRIM, ALPHA_TRIM,
 V_TRIM, T_TRIM, ZDOT_MAX, ZDDOT_MAX, DE_MIN, DE_MAX, T_MIN, T_MAX, DT, PID) = range(len(PARAMS))
#: the integrators in :attr:`LongitudinalAutopilot.x`: normal-acceleration error [m/s], airspeed error [m],
#: altitude error [m s]
X_DQ, X_V, X_Z = range(3)


@jitable
def longitudinal_law(c, x, z, zdot, zddot, airspeed, alpha, q, elevator, z_c, airspeed_c):
    """One tick of the longitudinal loops: (delta_e command [rad], T_h command [N], any limit active).

    c : PARAMS values (23,); x : the integrators (3,), advanced in place; the measurement as
    :class:`LongMeasurement`'s fields; z_c [m] and airspeed_c [m/s]: the commands.
    """
    pid = c[PID] != 0.0
    e_z = z_c - z
    if pid:
        r_z = c[K_Z_PID_I] * (x[X_Z] + c[K_Z_PID_P] * e_z - c[K_Z_PID_D] * zdot)
    else:
        r_z = z_c
    zdot_c, sat_zdot = clamp(c[K_Z] * (r_z - z), -c[ZDOT_MAX], c[ZDOT_MAX])
    zddot_c, sat_zddot = clamp(c[K_ZDOT] * (zdot_c - zdot), -c[ZDDOT_MAX], c[ZDDOT_MAX])
    de = (c[DE_TRIM] - c[K_ALPHA] * (alpha - c[ALPHA_TRIM]) - c[K_Q] * q
          - c[K_ZDDOT_I] * x[X_DQ] + c[K_ZDDOT_F] * zddot_c)
    de, sat_cmd = clamp(de, c[DE_MIN], c[DE_MAX])
    sat_de = sat_cmd or not (c[DE_MIN] < elevator < c[DE_MAX])
    v = airspeed - c[V_TRIM]
    T = c[T_TRIM] + c[K_V_P] * (c[K_V_I] * x[X_V] - v)
    T, sat_T = clamp(T, c[T_MIN], c[T_MAX])
    # conditional integration: frozen while a limit in the loop or an inner loop is active
    dt = c[DT]
    if not (sat_de or sat_zddot):
        x[X_DQ] += dt * (zddot_c - zddot)
    if pid and not (sat_de or sat_zddot or sat_zdot):
        x[X_Z] += dt * e_z
    if not sat_T:
        x[X_V] += dt * (airspeed_c - airspeed)
    return de, T, sat_de or sat_zddot or sat_zdot or sat_T


class LongitudinalAutopilot:
    """Elevator and thrust commands from altitude and airspeed commands.

    Parameters
    ----------
    gains : LongitudinalGains (config/gains.yaml)
    limits : autopilot limits (zddot, zdot command bounds)
    trim : TrimResult (the operating point the gains were designed at)
    elevator : ActuatorLimits; thrust_range_N : (min, max) total thrust
    dt : tick [s]
    pid : use the altitude PID around the P loop

    The law (:func:`longitudinal_law`) runs on ``params`` (PARAMS) and the integrators ``x``, inside
    the autopilots' compiled steps (control.autopilot, control.formation_hold).
    """

    def __init__(self, gains: LongitudinalGains, limits, trim, elevator, thrust_range_N, dt: float, pid: bool = True):
        self.g = gains
        self.pid = pid
        self.trim = trim
        values = {**{name: getattr(gains, name) for name in PARAMS[:K_Z_PID_D + 1]},
                  "delta_e_trim": trim.delta_e, "alpha_trim": trim.alpha, "airspeed_trim": trim.airspeed,
                  "T_h_trim": trim.T_h, "zdot_c_max": limits.zdot_command_max_m_s,
                  "zddot_c_max": limits.zddot_command_max_m_s2, "delta_e_min": math.radians(elevator.min_deg),
                  "delta_e_max": math.radians(elevator.max_deg), "T_min": thrust_range_N[0],
                  "T_max": thrust_range_N[1], "dt": dt, "pid": 1.0 if pid else 0.0}
        self.params = np.array([values[name] for name in PARAMS], dtype=np.float64)
        self.x = np.zeros(3)

    x_dq = property(lambda self: float(self.x[X_DQ]), lambda self, v: self.x.__setitem__(X_DQ, v),
                    doc="integral of the normal-acceleration error [m/s]")
    x_v = property(lambda self: float(self.x[X_V]), lambda self, v: self.x.__setitem__(X_V, v),
                   doc="integral of the airspeed error [m]")
    x_z = property(lambda self: float(self.x[X_Z]), lambda self, v: self.x.__setitem__(X_Z, v),
                   doc="integral of the altitude error [m s]")
