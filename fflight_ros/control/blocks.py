"""Small discrete blocks shared by the control laws: saturation, rate limiter, low-pass, LTI filter."""
from __future__ import annotations

import math

from ..models._jit import jitable, njit
from ..models.discrete import zoh

__all__ = ["clamp", "rate_limited", "low_pass_step", "LowPass", "DiscreteFilter"]


@jitable
def clamp(value: float, lo: float, hi: float) -> tuple[float, bool]:
    """``value`` limited to [lo, hi], and whether the limit was active."""
    if value > hi:
        return hi, True
    if value < lo:
        return lo, True
    return value, False


@jitable
def rate_limited(value: float, target: float, step_max: float) -> float:
    """A rate limiter's next output: ``value`` moved toward ``target`` by at most ``step_max``
    (the rate [unit/s] times the tick [s])."""
    return value + min(max(target - value, -step_max), step_max)


def low_pass_step(tau: float, dt: float) -> float:
    """The step a of 1 / (tau s + 1) over ``dt`` [s] for an input held over it, exactly:
    y += a (u - y), a = 1 - exp(-dt / tau) (tau [s] > 0)."""
    return 1.0 - math.exp(-dt / tau)


class LowPass:
    """1 / (tau s + 1), discretised exactly for an input held over the tick; HPF = input - output."""

    __slots__ = ("a", "value")

    def __init__(self, tau: float, dt: float, initial: float = 0.0):
        self.a = low_pass_step(tau, dt)
        self.value = initial

    def step(self, u: float) -> float:
        self.value += self.a * (u - self.value)
        return self.value


@njit
def _lti_step(Ad, Bd, C, D, x, u):
    """y = C x + D u of this tick; the state ``x`` advanced in place to Ad x + Bd u (a SISO filter)."""
    y = C @ x + D * u
    x[:] = Ad @ x + Bd * u
    return y


class DiscreteFilter:
    """A continuous LTI filter (A, B, C, D), SISO, discretised exactly for an input held over the tick.

    ``step(u)`` returns y_k = C x_k + D u_k and advances x; ``settle(u)`` puts the state at the
    steady state of a constant input (a Butterworth band-pass then starts at zero output).
    """

    __slots__ = ("Ad", "Bd", "C", "D", "x")

    def __init__(self, A, B, C, D, dt: float):
        import numpy as np
        Ad, Bd = zoh(A, B, dt)
        # contiguous copies: the compiled step takes one array layout
        self.Ad, self.Bd = np.ascontiguousarray(Ad), np.ascontiguousarray(Bd[:, 0])
        self.C, self.D = np.ascontiguousarray(np.atleast_2d(C)[0]), float(np.atleast_2d(D)[0, 0])
        self.x = np.zeros(Ad.shape[0])

    def step(self, u: float) -> float:
        return float(_lti_step(self.Ad, self.Bd, self.C, self.D, self.x, u))

    def settle(self, u: float) -> None:
        import numpy as np
        self.x = np.linalg.solve(np.eye(len(self.x)) - self.Ad, self.Bd * u)
