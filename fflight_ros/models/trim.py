"""Trim: straight cruise of the isolated aircraft and of the follower in the wake (thesis §4.1).

The thesis imposes level flight as Theta = alpha (Eqs. 4.1-4.2, L930-L966) at the
selected airspeed with P = Q = R = 0 and solves X = Y = Z = L = M = N = 0. Theta = alpha
is level only without sideslip or bank; with both it is a descent of about phi beta [rad],
which gravity helps along (m g phi beta of thrust: 2 kN at phi 1.7, beta 1.5 deg). The
default trim is level, the flight-path angle zero (:func:`level_pitch`); ``level=False``
is Eqs. 4.1-4.2 as printed (docs/model-choices.md A3). Of the
eight quantities (alpha, delta_e, T_h, Phi, beta, delta_a, delta_r, delta_T) two
are fixed by the user (6-DOF; five for the 3-DOF Condition One) and the rest are
solved for with scipy.optimize.least_squares on the scaled residual. The
follower sees the wake loads of the leader's trim C_L at its separation.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config import FflightError
from .aerodynamics import stability_coefficients
from .dynamics import NO_GUST, Plant, derivatives
from .thrust import distribute
from .wake import NO_WAKE

__all__ = ["TRIM_VARIABLES", "TrimResult", "TrimError", "level_pitch", "trim", "min_thrust_trim", "parse_fixed"]

#: the trim quantities, with the unit the user gives them in and its factor to SI
TRIM_VARIABLES = {
    "alpha": ("deg", math.radians(1.0)),
    "delta_e": ("deg", math.radians(1.0)),
    "T_h": ("kN", 1e3),
    "phi": ("deg", math.radians(1.0)),
    "beta": ("deg", math.radians(1.0)),
    "delta_a": ("deg", math.radians(1.0)),
    "delta_r": ("deg", math.radians(1.0)),
    "delta_T": ("kN", 1e3),
}
_USER_KEYS = {f"{name}_{unit}": name for name, (unit, _) in TRIM_VARIABLES.items()}
_GUESS = {"alpha": math.radians(4.4), "delta_e": math.radians(0.5), "T_h": 176e3}


class TrimError(FflightError):
    """No trim exists for the request (or the solver did not find it)."""


@dataclass(frozen=True)
class TrimResult:
    """A trimmed flight condition, SI units and radians.

    ``CL`` is the isolated-part stability-axis lift coefficient (what the
    wake model takes as the aircraft's C_L); ``fuel_flow`` [kg/s] is the
    steady-state fuel flow of the four engines, or nan without an engine model.
    """

    airspeed: float
    alpha: float
    delta_e: float
    T_h: float
    phi: float
    beta: float
    delta_a: float
    delta_r: float
    delta_T: float
    theta: float
    CL: float
    fuel_flow: float
    residual: float

    def state(self, position=(0.0, 0.0, 0.0), heading: float = 0.0) -> list:
        """Full 12-state vector (dynamics.STATE_NAMES) at this trim."""
        V, a, b = self.airspeed, self.alpha, self.beta
        return [V * math.cos(a) * math.cos(b), V * math.sin(b), V * math.sin(a) * math.cos(b),
                0.0, 0.0, 0.0, self.phi, self.theta, heading, *map(float, position)]

    @property
    def controls(self) -> tuple:
        return (self.delta_e, self.delta_a, self.delta_r, self.T_h, self.delta_T)

    def report(self) -> dict:
        """The CLI/JSON contract: degrees, kN, kg/s."""
        d = math.degrees
        return {
            "alpha_deg": d(self.alpha), "theta_deg": d(self.theta), "elevator_deg": d(self.delta_e),
            "aileron_deg": d(self.delta_a), "rudder_deg": d(self.delta_r), "beta_deg": d(self.beta),
            "phi_deg": d(self.phi), "thrust_kN": self.T_h / 1e3, "diff_thrust_kN": self.delta_T / 1e3,
            "fuel_flow_kg_s": self.fuel_flow,
        }


def parse_fixed(fixed_user: dict) -> dict:
    """User-unit fixed values (e.g. ``{'beta_deg': 1.0}``) to SI by variable name."""
    out = {}
    for key, value in fixed_user.items():
        if key not in _USER_KEYS:
            raise TrimError(f"unknown trim variable '{key}' (choose from {', '.join(_USER_KEYS)})")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise TrimError(f"trim variable '{key}' must be a finite number, found {value!r}")
        name = _USER_KEYS[key]
        out[name] = float(value) * TRIM_VARIABLES[name][1]
    return out


def level_pitch(alpha: float, beta: float, phi: float) -> float:
    """Theta [rad] of level flight at alpha, beta, phi [rad]: the flight-path angle
    sin(gamma) = cos(a) cos(b) sin(theta) - (sin(phi) sin(b) + cos(phi) sin(a) cos(b)) cos(theta)
    is zero (Stevens and Lewis' rate-of-climb constraint with gamma = 0)."""
    return math.atan2(math.sin(phi) * math.sin(beta) + math.cos(phi) * math.sin(alpha) * math.cos(beta),
                      math.cos(alpha) * math.cos(beta))


def _pitch(values: dict, level: bool) -> float:
    return level_pitch(values["alpha"], values["beta"], values["phi"]) if level else values["alpha"]


def _residual(plant: Plant, V: float, values: dict, wake, level: bool):
    a, b = values["alpha"], values["beta"]
    x = np.array([V * math.cos(a) * math.cos(b), V * math.sin(b), V * math.sin(a) * math.cos(b),
                  0.0, 0.0, 0.0, values["phi"], _pitch(values, level), 0.0])
    u = np.array([values["delta_e"], values["delta_a"], values["delta_r"], values["T_h"], values["delta_T"]])
    xdot, _ = derivatives(plant.c, x, u, NO_GUST, wake)
    m = plant.m
    # forces in 1e5 N and moments in 1e6 N m, so all six weigh alike
    return np.array([m * xdot[0] / 1e5, m * xdot[1] / 1e5, m * xdot[2] / 1e5,
                     plant.Ixx * xdot[3] / 1e6, plant.Iyy * xdot[4] / 1e6, plant.Izz * xdot[5] / 1e6])


def trim(plant: Plant, fixed: dict, airspeed: float, wake=NO_WAKE, engine=None,
         guess: "TrimResult | None" = None, level: bool = True) -> TrimResult:
    """Solve a straight-cruise trim.

    Parameters
    ----------
    plant : Plant
    fixed : dict
        Variable name -> SI value (see TRIM_VARIABLES); two entries for a 6-DOF
        trim, five for the 3-DOF Condition One.
    airspeed : float
        True airspeed [m/s].
    wake : WakeLoads
        Wake loads on this aircraft (the follower), or NO_WAKE.
    engine : EngineParams, optional
        For the steady fuel flow.
    guess : TrimResult, optional
        Starting point (e.g. the isolated trim for the follower).
    level : bool
        Theta from :func:`level_pitch` (level flight); False: Theta = alpha (Eqs. 4.1-4.2).
    """
    unknown = [n for n in fixed if n not in TRIM_VARIABLES]
    if unknown:
        raise TrimError(f"unknown trim variable '{unknown[0]}'")
    free = [n for n in TRIM_VARIABLES if n not in fixed]
    if len(free) > 6:
        raise TrimError(f"a trim needs at least 2 fixed quantities, found {len(fixed)}")
    if len(free) < 3:
        raise TrimError(f"too many fixed quantities ({len(fixed)}): at most 5")
    values = _start(guess)
    values.update(fixed)
    wake = wake.vector()
    scale = np.array([1e5 if n in ("T_h", "delta_T") else 0.01 for n in free])

    def fun(z):
        values.update(zip(free, (z * scale).tolist()))
        return _residual(plant, airspeed, values, wake, level)

    from scipy.optimize import least_squares  # here, not at the top: nodes that never trim start faster
    sol = least_squares(fun, np.array([values[n] for n in free]) / scale, xtol=1e-15, ftol=1e-15,
                        gtol=1e-15, max_nfev=2000, method="lm")
    values.update(zip(free, (sol.x * scale).tolist()))
    res = float(np.max(np.abs(_residual(plant, airspeed, values, wake, level))))
    if not np.all(np.isfinite(sol.x)) or res > 1e-6:
        raise TrimError(f"no trim found for fixed {_describe(fixed)} (residual {res:.3g})")
    if abs(values["alpha"]) > math.radians(30.0) or abs(values["phi"]) > math.radians(60.0) \
            or abs(values["beta"]) > math.radians(30.0):
        raise TrimError(f"no physical trim for fixed {_describe(fixed)} (attitude beyond 30 deg)")
    Vt, a, b = airspeed, values["alpha"], values["beta"]
    CL = stability_coefficients(plant.c, Vt, a, b, 0.0, 0.0, 0.0, 0.0,
                                values["delta_e"], values["delta_a"], values["delta_r"])[0]
    fuel = math.nan
    if engine is not None:
        fuel = float(sum(engine.fuel_flow_ss(t) for t in distribute(values["T_h"], values["delta_T"])))
    return TrimResult(airspeed=airspeed, theta=_pitch(values, level), CL=CL, fuel_flow=fuel, residual=res,
                      **{n: float(values[n]) for n in TRIM_VARIABLES})


def min_thrust_trim(plant: Plant, airspeed: float, wake, bounds: dict, diff_thrust_fraction: float,
                    engine=None, guess: "TrimResult | None" = None, level: bool = True) -> TrimResult:
    """The straight-cruise trim of least thrust: how the wake's rolling moment is best carried.

    Of the eight trim quantities none is fixed: scipy.optimize's SLSQP minimises T_h subject to the
    six trim equations, ``bounds`` and |delta_T| <= ``diff_thrust_fraction`` T_h. The optimum's
    aileron and differential thrust are then fixed and the trim solved again by :func:`trim`, so the
    result is as exact as any other trim.

    Parameters
    ----------
    plant : Plant; airspeed : true airspeed [m/s]; wake : WakeLoads on the follower (or NO_WAKE)
    bounds : dict
        Variable name (TRIM_VARIABLES) -> (low, high) in SI units and radians, e.g. the steady
        aileron's share of its travel and the sideslip limit.
    diff_thrust_fraction : float
        The differential-thrust limit, a fraction of the thrust [-].
    engine, guess, level : as for :func:`trim` (``guess``: where SLSQP starts; a trim is best).
    """
    from scipy.optimize import minimize  # here, not at the top: nodes that never trim start faster
    unknown = [n for n in bounds if n not in TRIM_VARIABLES]
    if unknown:
        raise TrimError(f"unknown trim variable '{unknown[0]}'")
    names = list(TRIM_VARIABLES)
    scale = np.array([1e5 if n in ("T_h", "delta_T") else 0.01 for n in names])
    values = _start(guess)
    wake_vector = wake.vector()
    i_T, i_dT = names.index("T_h"), names.index("delta_T")

    def residual(z):
        return _residual(plant, airspeed, dict(zip(names, (z * scale).tolist())), wake_vector, level)

    lo = np.array([bounds.get(n, (-np.inf, np.inf))[0] for n in names]) / scale
    hi = np.array([bounds.get(n, (-np.inf, np.inf))[1] for n in names]) / scale
    x0 = np.clip(np.array([values[n] for n in names]) / scale, lo, hi)
    box = list(zip(lo.tolist(), hi.tolist()))
    # |delta_T| <= f T_h as two linear inequalities (both scaled alike)
    f = diff_thrust_fraction
    cons = [{"type": "eq", "fun": residual},
            {"type": "ineq", "fun": lambda z: f * z[i_T] - z[i_dT]},
            {"type": "ineq", "fun": lambda z: f * z[i_T] + z[i_dT]}]
    sol = minimize(lambda z: z[i_T], x0, method="SLSQP", bounds=box, constraints=cons,
                   options={"ftol": 1e-12, "maxiter": 500})
    if not sol.success or not np.all(np.isfinite(sol.x)):
        raise TrimError(f"no least-thrust trim found ({sol.message})")
    best = dict(zip(names, (sol.x * scale).tolist()))
    return trim(plant, {"delta_a": best["delta_a"], "delta_T": best["delta_T"]}, airspeed, wake=wake,
                engine=engine, guess=guess, level=level)


def _start(guess: "TrimResult | None") -> dict:
    """Where a trim solver starts: zero, the cruise guess, or ``guess``'s values (by variable name)."""
    values = {n: 0.0 for n in TRIM_VARIABLES}
    values.update(_GUESS)
    if guess is not None:
        values.update({n: getattr(guess, n) for n in TRIM_VARIABLES})
    return values


def _describe(fixed: dict) -> str:
    parts = []
    for name, value in fixed.items():
        unit, factor = TRIM_VARIABLES[name]
        parts.append(f"{name}_{unit}={value / factor:g}")
    return ", ".join(parts) or "nothing"
