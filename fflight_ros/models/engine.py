"""Turbofan engine model "EMUS" (thesis Ch. 2, L286-L561; docs/model-choices.md C3) and its fuel flow.

Per engine: an open-loop set-point controller turns the thrust command into the
fuel-flow command of the steady-state map; the fuel-flow actuator saturates and
rate-limits it; a gain schedule K(T) = T / W_f,ss(T) on the output thrust feeds
a second-order thrust transfer function with one zero,

    T(s) / u(s) = omega_n^2 (s / Z_n + 1) / (s^2 + 2 zeta_n omega_n s + omega_n^2),

with separate acceleration and deceleration parameter sets (dual model, L516), and
a thrust slew-rate limiter on the output. The thesis' parameter values lived in
lost figures (docs/model-choices.md C3): the fuel map is fitted through the thesis' two operating
points (L2158-L2162), the dynamics are documented placeholders (config/engine.yaml).
The linear part is discretised exactly (zero-order hold) once per tick length.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config import ConfigError, field_range, load
from ._jit import njit
from .discrete import zoh
from .thrust import combine, distribute

__all__ = ["ThrustDynamics", "EngineParams", "ENGINE_CONSTANTS", "ENGINE_STATE", "engine_vector", "engine_state",
           "engine_step", "engine_pair_step", "Engine", "EngineSet", "load_engine"]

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
    """(Ad, Bd) of one parameter set for a tick of ``dt`` [s], and the continuous (A, B)."""
    w, z, zn = d.natural_frequency_rad_s, d.damping, d.zero_rad_s
    A = np.array([[-2.0 * z * w, 1.0], [-w * w, 0.0]])
    B = np.array([[w * w / zn], [w * w]])
    Ad, Bd = zoh(A, B, dt)
    return Ad, Bd, A, B


#: the per-tick constants of an engine (``engine_vector``): the acceleration set's (Ad, Bd) as
#: a11 a12 a21 a22 b1 b2, the deceleration set's, then the limits per tick and the fuel map
ENGINE_CONSTANTS = ("acc_a11", "acc_a12", "acc_a21", "acc_a22", "acc_b1", "acc_b2",
                    "dec_a11", "dec_a12", "dec_a21", "dec_a22", "dec_b1", "dec_b2",
                    "thrust_min_N", "thrust_max_N", "slew_N_per_tick", "fuel_rate_kg_s_per_tick",
                    "switch_deadband_N", "fuel_flow_offset_kg_s", "fuel_flow_per_kN_kg_s",
                    "fuel_flow_min_kg_s", "fuel_flow_max_kg_s")
(_DEC_SET, _TMIN, _TMAX, _SLEW, _WRATE, _BAND, _FF0, _FF_KN, _WMIN, _WMAX) = (6, *range(12, 21))
#: one engine's state: the thrust filter's two states, fuel flow [kg/s], thrust [N], the set in use
ENGINE_STATE = ("x1", "x2", "fuel_flow_kg_s", "thrust_N", "decelerating")
_X1, _X2, _FF, _THR, _DEC = range(len(ENGINE_STATE))


def engine_vector(params: EngineParams, dt: float) -> np.ndarray:
    """The ENGINE_CONSTANTS vector of ``params`` for a tick of ``dt`` [s]."""
    sets = []
    for d in (params.acceleration, params.deceleration):
        Ad, Bd, _, _ = _zoh(d, dt)
        sets += [*Ad.ravel(), Bd[0, 0], Bd[1, 0]]
    return np.array([*sets, params.thrust_min_kN * 1e3, params.thrust_max_kN * 1e3,
                     params.thrust_slew_kN_s * 1e3 * dt, params.fuel_flow_rate_kg_s2 * dt,
                     params.switch_deadband_kN * 1e3, params.fuel_flow_offset_kg_s,
                     params.fuel_flow_per_kN_kg_s, params.fuel_flow_min_kg_s, params.fuel_flow_max_kg_s])


def engine_state(params: EngineParams, thrust_N: float) -> np.ndarray:
    """The ENGINE_STATE of an engine in steady state at ``thrust_N`` (clamped to its range)."""
    T = min(max(thrust_N, params.thrust_min_kN * 1e3), params.thrust_max_kN * 1e3)
    d = params.acceleration
    w, z, zn = d.natural_frequency_rad_s, d.damping, d.zero_rad_s
    # steady state of the observable form: x1 = u, x2 = (2 zeta w - w^2/Z) u
    return np.array([T, (2.0 * z * w - w * w / zn) * T, params.fuel_flow_ss(T), T, 0.0])


@njit
def engine_step(e, s, thrust_command_N):
    """Advance engine state ``s`` (ENGINE_STATE, in place) one tick; returns the thrust [N].

    e : ndarray, ENGINE_CONSTANTS (``engine_vector``).
    """
    Tc = min(max(thrust_command_N, e[_TMIN]), e[_TMAX])
    # set-point controller and fuel-flow actuator
    wfc = min(max(e[_FF0] + e[_FF_KN] * Tc * 1e-3, e[_WMIN]), e[_WMAX])
    s[_FF] += min(max(wfc - s[_FF], -e[_WRATE]), e[_WRATE])
    # gain schedule on the output thrust: unity DC gain at the fuel-flow's steady thrust
    T = s[_THR]
    u = T / (e[_FF0] + e[_FF_KN] * T * 1e-3) * s[_FF]
    if u > s[_X1] + e[_BAND]:
        s[_DEC] = 0.0
    elif u < s[_X1] - e[_BAND]:
        s[_DEC] = 1.0
    o = _DEC_SET if s[_DEC] > 0.0 else 0
    x1, x2 = s[_X1], s[_X2]
    s[_X1] = e[o] * x1 + e[o + 1] * x2 + e[o + 4] * u
    s[_X2] = e[o + 2] * x1 + e[o + 3] * x2 + e[o + 5] * u
    # thrust slew-rate limiter on the output
    s[_THR] = T + min(max(s[_X1] - T, -e[_SLEW]), e[_SLEW])
    return s[_THR]


@njit
def engine_pair_step(e, s, T_hc, delta_Tc):
    """Both sides of the engine set (``s``, shape (2, 5): port, starboard) one tick; actual (T_h, delta_T) [N]."""
    # Eq. 3.6, then its inverse (thrust.distribute / combine)
    tp = engine_step(e, s[0], 0.25 * (T_hc - delta_Tc))
    ts = engine_step(e, s[1], 0.25 * (T_hc + delta_Tc))
    return tp + tp + ts + ts, (ts + ts) - (tp + tp)


class Engine:
    """One engine. ``step(thrust_command_N)`` advances a tick; ``thrust`` [N], ``fuel_flow`` [kg/s].

    ``state``: its ENGINE_STATE array (a row of an EngineSet's, or its own).
    """

    __slots__ = ("params", "e", "state")

    def __init__(self, params: EngineParams, dt: float, thrust_N: float, state=None):
        self.params = params
        self.e = engine_vector(params, dt)
        self.state = np.empty(len(ENGINE_STATE)) if state is None else state
        self.reset(thrust_N)

    def reset(self, thrust_N: float) -> None:
        """Put the engine in steady state at ``thrust_N`` (clamped to its range)."""
        self.state[:] = engine_state(self.params, thrust_N)

    def step(self, thrust_command_N: float) -> float:
        """Advance one tick (of the dt the engine was discretised for); returns the thrust [N]."""
        return float(engine_step(self.e, self.state, thrust_command_N))

    @property
    def thrust(self) -> float:
        return float(self.state[_THR])

    @property
    def fuel_flow(self) -> float:
        return float(self.state[_FF])


class EngineSet:
    """The four engines (port outer, port inner, starboard inner, starboard outer), Eq. 3.6.

    Eq. 3.6 gives both engines of a side the same command, and they start alike, so one
    engine model per side stands for the pair: the same numbers at half the cost.
    ``states``, shape (2, 5): the port and starboard ENGINE_STATE rows; ``e`` their constants.
    """

    __slots__ = ("port", "starboard", "states", "e")

    def __init__(self, params: EngineParams, dt: float, T_h: float, delta_T: float = 0.0):
        port, _, stbd, _ = distribute(T_h, delta_T)
        self.states = np.empty((2, len(ENGINE_STATE)))
        self.port = Engine(params, dt, port, self.states[0])
        self.starboard = Engine(params, dt, stbd, self.states[1])
        self.e = self.port.e

    def step(self, T_hc: float, delta_Tc: float) -> tuple[float, float]:
        """Advance a tick with commanded totals; returns actual (T_h, delta_T) [N]."""
        Th, dT = engine_pair_step(self.e, self.states, T_hc, delta_Tc)
        return float(Th), float(dT)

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
