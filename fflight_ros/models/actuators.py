"""Control-surface actuators: saturation, rate limit, optional first-order lag (Table A.4).

The thesis implements saturation and rate limits only (L755); the lag time
constants are listed to justify time-scale separation and are switched on with
``lag_enabled``. One tick holds the command constant (zero-order hold).
"""
from __future__ import annotations

import math

__all__ = ["Actuator", "SurfaceActuators"]


class Actuator:
    """One surface. Position [rad]; ``step(command, dt)`` returns the new position.

    The lag (if any) is discretised exactly for the held command, then the move
    is rate-limited and the position saturated.
    """

    __slots__ = ("lo", "hi", "rate", "tau", "position")

    def __init__(self, limits, lag_enabled: bool, position: float = 0.0):
        self.lo = math.radians(limits.min_deg)
        self.hi = math.radians(limits.max_deg)
        self.rate = math.radians(limits.rate_deg_s)
        self.tau = limits.time_constant_s if lag_enabled else 0.0
        self.position = min(max(position, self.lo), self.hi)

    def step(self, command: float, dt: float) -> float:
        target = min(max(command, self.lo), self.hi)
        if self.tau > 0.0:
            target = target + (self.position - target) * math.exp(-dt / self.tau)
        max_move = self.rate * dt
        move = min(max(target - self.position, -max_move), max_move)
        self.position = min(max(self.position + move, self.lo), self.hi)
        return self.position


class SurfaceActuators:
    """Elevator, aileron and rudder actuators of one aircraft."""

    __slots__ = ("elevator", "aileron", "rudder")

    def __init__(self, actuators, positions=(0.0, 0.0, 0.0)):
        lag = actuators.lag_enabled
        self.elevator = Actuator(actuators.elevator, lag, positions[0])
        self.aileron = Actuator(actuators.aileron, lag, positions[1])
        self.rudder = Actuator(actuators.rudder, lag, positions[2])

    def step(self, delta_e_c: float, delta_a_c: float, delta_r_c: float, dt: float):
        """Advance one tick; returns (delta_e, delta_a, delta_r) [rad]."""
        return (self.elevator.step(delta_e_c, dt), self.aileron.step(delta_a_c, dt),
                self.rudder.step(delta_r_c, dt))

    @property
    def positions(self) -> tuple[float, float, float]:
        return self.elevator.position, self.aileron.position, self.rudder.position
