"""Turbofan engine model "EMUS" (thesis Ch. 2, digest §7.3) and its fuel flow.

Per engine: an open-loop set-point controller turns the thrust command into the
fuel-flow command of the steady-state map; the fuel-flow actuator saturates and
rate-limits it; a gain schedule K(T) = T / W_f,ss(T) on the output thrust feeds
a second-order thrust transfer function with one zero,

    T(s) / u(s) = omega_n^2 (s / Z_n + 1) / (s^2 + 2 zeta_n omega_n s + omega_n^2),

with separate acceleration and deceleration parameter sets (dual model, L516), and
a thrust slew-rate limiter on the output. The thesis' parameter values lived in
lost figures (gap G6): the fuel map is fitted through the thesis' two operating
points (L2158-L2162), the dynamics are documented placeholders (config/engine.yaml).
The linear part is discretised exactly (zero-order hold) once per tick length.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config import ConfigError, field_range, load
from .thrust import combine, distribute

__all__ = ["ThrustDynamics", "EngineParams", "Engine", "EngineSet", "load_engine"]

_POS = field_range(0.0, None, lo_open=True)


@dataclass(frozen=True)
class ThrustDynamics:
    """One parameter set of the second-order thrust response."""

    natural_frequency_rad_s: float = field(metadata=_POS)
    damping: float = field(metadata=_POS)
    zero_rad_s: float = field(metadata=_POS)


@dataclass(frozen=True)
class EngineParams:
    """``config/engine.yaml``; per-engine values."""

    fuel_flow_offset_kg_s: float = field(metadata=field_range(0.0))
    fuel_flow_per_kN_kg_s: float = field(metadata=_POS)
    fuel_flow_min_kg_s: float = field(metadata=field_range(0.0))
    fuel_flow_max_kg_s: float = field(metadata=_POS)
    fuel_flow_rate_kg_s2: float = field(metadata=_POS)
    thrust_min_kN: float = field(metadata=field_range(0.0))
    thrust_max_kN: float = field(metadata=_POS)
    thrust_slew_kN_s: float = field(metadata=_POS)
    switch_deadband_kN: float = field(metadata=field_range(0.0))
    acceleration: ThrustDynamics
    deceleration: ThrustDynamics

    def check(self) -> None:
        if self.thrust_min_kN >= self.thrust_max_kN:
            raise ConfigError("'thrust_min_kN' must be below 'thrust_max_kN'")
        if self.fuel_flow_min_kg_s >= self.fuel_flow_max_kg_s:
            raise ConfigError("'fuel_flow_min_kg_s' must be below 'fuel_flow_max_kg_s'")

    def fuel_flow_ss(self, thrust_N: float) -> float:
        """Steady-state fuel flow [kg/s] for a thrust [N]."""
        return self.fuel_flow_offset_kg_s + self.fuel_flow_per_kN_kg_s * thrust_N * 1e-3

    def thrust_ss(self, fuel_flow_kg_s: float) -> float:
        """Steady-state thrust [N] for a fuel flow [kg/s] (inverse map)."""
        return (fuel_flow_kg_s - self.fuel_flow_offset_kg_s) / self.fuel_flow_per_kN_kg_s * 1e3


def _zoh(d: ThrustDynamics, dt: float):
    w, z, zn = d.natural_frequency_rad_s, d.damping, d.zero_rad_s
    A = np.array([[-2.0 * z * w, 1.0], [-w * w, 0.0]])
    B = np.array([[w * w / zn], [w * w]])
    from scipy.signal import cont2discrete  # here, not at the top: nodes without engines start faster
    Ad, Bd, *_ = cont2discrete((A, B, np.eye(2), np.zeros((2, 1))), dt, method="zoh")
    return tuple(float(v) for v in Ad.ravel()), (float(Bd[0, 0]), float(Bd[1, 0])), (A, B)


class Engine:
    """One engine. ``step(thrust_command_N, dt)`` advances a tick; ``thrust`` [N], ``fuel_flow`` [kg/s]."""

    __slots__ = ("p", "dt", "_acc", "_dec", "_set", "x1", "x2", "fuel_flow", "thrust",
                 "_tmin", "_tmax", "_slew", "_wrate", "_band")

    def __init__(self, params: EngineParams, dt: float, thrust_N: float):
        self.p = params
        self.dt = dt
        self._acc = _zoh(params.acceleration, dt)
        self._dec = _zoh(params.deceleration, dt)
        self._tmin, self._tmax = params.thrust_min_kN * 1e3, params.thrust_max_kN * 1e3
        self._slew = params.thrust_slew_kN_s * 1e3 * dt
        self._wrate = params.fuel_flow_rate_kg_s2 * dt
        self._band = params.switch_deadband_kN * 1e3
        self.reset(thrust_N)

    def reset(self, thrust_N: float) -> None:
        """Put the engine in steady state at ``thrust_N`` (clamped to its range)."""
        T = min(max(thrust_N, self._tmin), self._tmax)
        self.thrust = self.x1 = T
        self.fuel_flow = self.p.fuel_flow_ss(T)
        self._set = self._acc
        A, B = self._set[2]
        # steady state of the observable form: x1 = u, x2 = (2 zeta w - w^2/Z) u
        self.x2 = (-A[0, 0] - B[0, 0]) * T

    def step(self, thrust_command_N: float) -> float:
        """Advance one tick (of the dt the engine was discretised for); returns the thrust [N]."""
        p = self.p
        Tc = min(max(thrust_command_N, self._tmin), self._tmax)
        # set-point controller and fuel-flow actuator
        wfc = min(max(p.fuel_flow_ss(Tc), p.fuel_flow_min_kg_s), p.fuel_flow_max_kg_s)
        dw = min(max(wfc - self.fuel_flow, -self._wrate), self._wrate)
        self.fuel_flow += dw
        # gain schedule on the output thrust: unity DC gain at the fuel-flow's steady thrust
        T = self.thrust
        u = T / p.fuel_flow_ss(T) * self.fuel_flow
        if u > self.x1 + self._band:
            self._set = self._acc
        elif u < self.x1 - self._band:
            self._set = self._dec
        (a11, a12, a21, a22), (b1, b2), _ = self._set
        x1, x2 = self.x1, self.x2
        self.x1 = a11 * x1 + a12 * x2 + b1 * u
        self.x2 = a21 * x1 + a22 * x2 + b2 * u
        # thrust slew-rate limiter on the output
        self.thrust = T + min(max(self.x1 - T, -self._slew), self._slew)
        return self.thrust


class EngineSet:
    """The four engines (port outer, port inner, starboard inner, starboard outer), Eq. 3.6.

    Eq. 3.6 gives both engines of a side the same command, and they start alike, so one
    engine model per side stands for the pair: the same numbers at half the cost.
    """

    __slots__ = ("port", "starboard")

    def __init__(self, params: EngineParams, dt: float, T_h: float, delta_T: float = 0.0):
        port, _, stbd, _ = distribute(T_h, delta_T)
        self.port = Engine(params, dt, port)
        self.starboard = Engine(params, dt, stbd)

    def step(self, T_hc: float, delta_Tc: float) -> tuple[float, float]:
        """Advance a tick with commanded totals; returns actual (T_h, delta_T) [N]."""
        port, _, stbd, _ = distribute(T_hc, delta_Tc)
        tp, ts = self.port.step(port), self.starboard.step(stbd)
        return combine((tp, tp, ts, ts))

    @property
    def thrusts(self) -> tuple[float, float, float, float]:
        """Per-engine thrust [N]: port outer, port inner, starboard inner, starboard outer."""
        tp, ts = self.port.thrust, self.starboard.thrust
        return tp, tp, ts, ts

    @property
    def output(self) -> tuple[float, float]:
        """Actual (T_h, delta_T) [N]."""
        return combine(self.thrusts)

    @property
    def fuel_flow(self) -> float:
        """Total fuel flow of the four engines [kg/s] (L700)."""
        return 2.0 * (self.port.fuel_flow + self.starboard.fuel_flow)


def load_engine(directory=None, overrides=None) -> EngineParams:
    """Engine parameters from ``config/engine.yaml``."""
    return load(EngineParams, "engine.yaml", directory=directory, overrides=overrides)
