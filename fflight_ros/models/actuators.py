"""Control-surface actuators: saturation, rate limit, optional first-order lag (Table A.4).

The thesis implements saturation and rate limits only (L755); the lag time
constants are listed to justify time-scale separation and are switched on with
``lag_enabled``. One tick holds the command constant (zero-order hold).

An actuator is one row of a float64 array (``ACTUATOR_COLUMNS``), so that
:func:`move` runs compiled inside the aircraft's tick kernel as well as alone.
"""
from __future__ import annotations

import math

import numpy as np

from ._jit import njit

__all__ = ["ACTUATOR_COLUMNS", "move", "actuator_row", "Actuator", "SurfaceActuators"]

#: one actuator's row: limits [rad], rate [rad/s], lag decay per tick exp(-dt/tau) (0: no lag), position [rad]
ACTUATOR_COLUMNS = ("lo_rad", "hi_rad", "rate_rad_s", "decay", "position_rad")
_LO, _HI, _RATE, _DECAY, _POS = range(len(ACTUATOR_COLUMNS))


@njit
def move(a, command, dt):
    """Advance actuator row ``a`` (ACTUATOR_COLUMNS) one tick of ``dt`` [s] toward ``command`` [rad].

    The lag (if any) is discretised exactly for the held command, then the move is
    rate-limited and the position saturated. Updates ``a`` in place; returns the position.
    """
    lo, hi, position = a[_LO], a[_HI], a[_POS]
    target = min(max(command, lo), hi)
    if a[_DECAY] > 0.0:
        target = target + (position - target) * a[_DECAY]
    max_move = a[_RATE] * dt
    step = min(max(target - position, -max_move), max_move)
    a[_POS] = min(max(position + step, lo), hi)
    return a[_POS]


def actuator_row(limits, lag_enabled: bool, position: float, dt: float) -> np.ndarray:
    """The ACTUATOR_COLUMNS row of one surface (``limits``: an ActuatorLimits) at ``position`` [rad]."""
    lo, hi = math.radians(limits.min_deg), math.radians(limits.max_deg)
    tau = limits.time_constant_s if lag_enabled else 0.0
    decay = math.exp(-dt / tau) if tau > 0.0 else 0.0
    return np.array([lo, hi, math.radians(limits.rate_deg_s), decay, min(max(position, lo), hi)])


class Actuator:
    """One surface. Position [rad]; ``step(command, dt)`` returns the new position."""

    __slots__ = ("limits", "lag_enabled", "row")

    def __init__(self, limits, lag_enabled: bool, position: float = 0.0):
        self.limits, self.lag_enabled = limits, lag_enabled
        self.row = actuator_row(limits, lag_enabled, position, 1.0)

    @property
    def position(self) -> float:
        return float(self.row[_POS])

    def step(self, command: float, dt: float) -> float:
        if self.lag_enabled:  # the decay belongs to one tick length
            self.row[_DECAY] = actuator_row(self.limits, True, 0.0, dt)[_DECAY]
        return float(move(self.row, command, dt))


class SurfaceActuators:
    """Elevator, aileron and rudder actuators of one aircraft: ``rows``, shape (3, 5), for tick ``dt`` [s]."""

    __slots__ = ("rows", "dt")

    def __init__(self, actuators, positions=(0.0, 0.0, 0.0), dt: float = 0.02):
        lag = actuators.lag_enabled
        self.dt = dt
        self.rows = np.array([actuator_row(lim, lag, pos, dt) for lim, pos in
                              zip((actuators.elevator, actuators.aileron, actuators.rudder), positions)])

    def step(self, delta_e_c: float, delta_a_c: float, delta_r_c: float):
        """Advance one tick; returns (delta_e, delta_a, delta_r) [rad]."""
        r = self.rows
        return (float(move(r[0], delta_e_c, self.dt)), float(move(r[1], delta_a_c, self.dt)),
                float(move(r[2], delta_r_c, self.dt)))

    @property
    def positions(self) -> tuple[float, float, float]:
        return tuple(float(v) for v in self.rows[:, _POS])
