"""Longitudinal autopilot: DQ law, climb rate, auto-thrust and altitude P / PID (thesis §5.1).

Innermost first (Fig. 5.1): the DQ law (pitch-rate damper + normal-acceleration
integral, Eq. 5.5) turns a normal-acceleration command into elevator; the climb-rate
loop (Eq. 5.9) commands normal acceleration; the altitude loop (P, then a PID around
it, Eqs. 5.18-5.20 as reconstructed in the controllers digest §2.4) commands climb
rate; auto-thrust (Eq. 5.15) holds airspeed in parallel. z is positive down
throughout (digest §0.3). Perturbations are taken from the trim. Integrators use
conditional integration (§5.3): frozen while a limit in their loop, or an inner loop,
is active. Stepped once per tick (forward Euler integrators).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..models._jit import njit
from .blocks import clamp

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


#: a law's constants, in the order of ``LongitudinalAutopilot.k``: its gains (config/gains.yaml) ...
GAINS = ("K_z_pid_i", "K_z_pid_p", "K_z_pid_d", "K_z", "K_zdot", "K_alpha", "K_q", "K_zddot_i", "K_zddot_f",
         "K_v_p", "K_v_i")
(_KZI, _KZP, _KZD, _KZ, _KZDOT, _KA, _KQ, _KDQI, _KDQF, _KVP, _KVI,
 # ... then the command bounds, the elevator and thrust limits, the trim and the tick
 _ZDOT_MAX, _ZDDOT_MAX, _DE_LO, _DE_HI, _T_LO, _T_HI, _DE0, _ALPHA0, _V0, _T0, _DT) = range(22)
#: the integrators, in the order of ``LongitudinalAutopilot.x``
_X_DQ, _X_V, _X_Z = range(3)


@njit
def _step(k, x, pid, z, zdot, zddot, airspeed, alpha, q, elevator, z_c, airspeed_c):
    """One tick of the law (constants ``k``, integrators ``x`` updated in place): (delta_e, T_h, any limit)."""
    e_z = z_c - z
    if pid:
        r_z = k[_KZI] * (x[_X_Z] + k[_KZP] * e_z - k[_KZD] * zdot)
    else:
        r_z = z_c
    zdot_c, sat_zdot = clamp(k[_KZ] * (r_z - z), -k[_ZDOT_MAX], k[_ZDOT_MAX])
    zddot_c, sat_zddot = clamp(k[_KZDOT] * (zdot_c - zdot), -k[_ZDDOT_MAX], k[_ZDDOT_MAX])
    de = (k[_DE0] - k[_KA] * (alpha - k[_ALPHA0]) - k[_KQ] * q
          - k[_KDQI] * x[_X_DQ] + k[_KDQF] * zddot_c)
    de, sat_cmd = clamp(de, k[_DE_LO], k[_DE_HI])
    sat_de = sat_cmd or not (k[_DE_LO] < elevator < k[_DE_HI])
    v = airspeed - k[_V0]
    T = k[_T0] + k[_KVP] * (k[_KVI] * x[_X_V] - v)
    T, sat_T = clamp(T, k[_T_LO], k[_T_HI])
    # conditional integration: frozen while a limit in the loop or an inner loop is active
    if not (sat_de or sat_zddot):
        x[_X_DQ] += k[_DT] * (zddot_c - zddot)
    if pid and not (sat_de or sat_zddot or sat_zdot):
        x[_X_Z] += k[_DT] * e_z
    if not sat_T:
        x[_X_V] += k[_DT] * (airspeed_c - airspeed)
    return de, T, sat_de or sat_zddot or sat_zdot or sat_T


class LongitudinalAutopilot:
    """Elevator and thrust commands from altitude and airspeed commands.

    Parameters
    ----------
    gains : dict (config/gains.yaml)
    limits : autopilot limits (zddot, zdot command bounds)
    trim : TrimResult (the operating point the gains were designed at)
    elevator : ActuatorLimits; thrust_range_N : (min, max) total thrust
    dt : tick [s]
    pid : use the altitude PID around the P loop

    The law itself is ``_step`` (compiled): its constants ``k`` are packed here once, its
    integrators are ``x`` (x_dq, x_v, x_z).
    """

    def __init__(self, gains: dict, limits, trim, elevator, thrust_range_N, dt: float, pid: bool = True):
        self.g = gains
        self.dt = dt
        self.pid = pid
        self.zddot_max = limits.zddot_command_max_m_s2
        self.zdot_max = limits.zdot_command_max_m_s
        self.de_lim = (math.radians(elevator.min_deg), math.radians(elevator.max_deg))
        self.T_lim = thrust_range_N
        self.trim = trim
        self.k = np.array([*(gains[name] for name in GAINS), self.zdot_max, self.zddot_max, *self.de_lim,
                           *self.T_lim, trim.delta_e, trim.alpha, trim.airspeed, trim.T_h, dt], dtype=float)
        self.x = np.zeros(3)

    # the integrators by name (the bumpless start sets them)
    x_dq = property(lambda self: float(self.x[_X_DQ]), lambda self, v: self.x.__setitem__(_X_DQ, v),
                    doc="integral of the normal-acceleration error [m/s]")
    x_v = property(lambda self: float(self.x[_X_V]), lambda self, v: self.x.__setitem__(_X_V, v),
                   doc="integral of the airspeed error [m]")
    x_z = property(lambda self: float(self.x[_X_Z]), lambda self, v: self.x.__setitem__(_X_Z, v),
                   doc="integral of the altitude error [m s]")

    def step(self, m: LongMeasurement, z_c: float, airspeed_c: float):
        """One tick: returns (delta_e command [rad], T_h command [N], any limit active)."""
        return _step(self.k, self.x, self.pid, m.z, m.zdot, m.zddot, m.airspeed, m.alpha, m.q, m.elevator,
                     z_c, airspeed_c)
