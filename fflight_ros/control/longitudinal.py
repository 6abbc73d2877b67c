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

from .blocks import clamp
from .gains import LongitudinalGains

__all__ = ["LongMeasurement", "LongitudinalAutopilot"]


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
    """

    def __init__(self, gains: LongitudinalGains, limits, trim, elevator, thrust_range_N, dt: float, pid: bool = True):
        self.g = gains
        self.dt = dt
        self.pid = pid
        self.zddot_max = limits.zddot_command_max_m_s2
        self.zdot_max = limits.zdot_command_max_m_s
        self.de_lim = (math.radians(elevator.min_deg), math.radians(elevator.max_deg))
        self.T_lim = thrust_range_N
        self.trim = trim
        self.x_dq = 0.0     # integral of the normal-acceleration error [m/s]
        self.x_v = 0.0      # integral of the airspeed error [m]
        self.x_z = 0.0      # integral of the altitude error [m s]

    def step(self, m: LongMeasurement, z_c: float, airspeed_c: float):
        """One tick: returns (delta_e command [rad], T_h command [N], any limit active)."""
        g, tr, dt = self.g, self.trim, self.dt
        e_z = z_c - m.z
        if self.pid:
            r_z = g.K_z_pid_i * (self.x_z + g.K_z_pid_p * e_z - g.K_z_pid_d * m.zdot)
        else:
            r_z = z_c
        zdot_c, sat_zdot = clamp(g.K_z * (r_z - m.z), -self.zdot_max, self.zdot_max)
        zddot_c, sat_zddot = clamp(g.K_zdot * (zdot_c - m.zdot), -self.zddot_max, self.zddot_max)
        de = (tr.delta_e - g.K_alpha * (m.alpha - tr.alpha) - g.K_q * m.q
              - g.K_zddot_i * self.x_dq + g.K_zddot_f * zddot_c)
        de, sat_cmd = clamp(de, *self.de_lim)
        sat_de = sat_cmd or not (self.de_lim[0] < m.elevator < self.de_lim[1])
        v = m.airspeed - tr.airspeed
        T = tr.T_h + g.K_v_p * (g.K_v_i * self.x_v - v)
        T, sat_T = clamp(T, *self.T_lim)
        # conditional integration: frozen while a limit in the loop or an inner loop is active
        if not (sat_de or sat_zddot):
            self.x_dq += dt * (zddot_c - m.zddot)
        if self.pid and not (sat_de or sat_zddot or sat_zdot):
            self.x_z += dt * e_z
        if not sat_T:
            self.x_v += dt * (airspeed_c - m.airspeed)
        return de, T, sat_de or sat_zddot or sat_zdot or sat_T
