"""Small discrete blocks shared by the control laws: saturation, rate limiter, first-order low-pass."""
from __future__ import annotations

import math

__all__ = ["clamp", "RateLimiter", "LowPass"]


def clamp(value: float, lo: float, hi: float) -> tuple[float, bool]:
    """``value`` limited to [lo, hi], and whether the limit was active."""
    if value > hi:
        return hi, True
    if value < lo:
        return lo, True
    return value, False


class RateLimiter:
    """Output follows the input at most ``rate`` [unit/s]; starts at ``initial``."""

    __slots__ = ("step_max", "value")

    def __init__(self, rate: float, dt: float, initial: float):
        self.step_max = rate * dt
        self.value = initial

    def step(self, target: float) -> float:
        self.value += min(max(target - self.value, -self.step_max), self.step_max)
        return self.value


class LowPass:
    """1 / (tau s + 1), discretised exactly for an input held over the tick; HPF = input - output."""

    __slots__ = ("a", "value")

    def __init__(self, tau: float, dt: float, initial: float = 0.0):
        self.a = 1.0 - math.exp(-dt / tau)
        self.value = initial

    def step(self, u: float) -> float:
        self.value += self.a * (u - self.value)
        return self.value
