"""Leader wake acting on the follower: Bizinos single-horseshoe model (thesis §3.8, Eqs. 3.16-3.18).

The leader's wake is two counter-rotating line vortices at +/- (pi/8) b about its
track, at its altitude, with a Burnham-Hallock core of radius mu b. The follower's
wing, fin and tailplane are each a horseshoe vortex; integrating the up- and
sidewash over their bound vortices gives four influence factors that depend only
on the (effective) separation (eta, zeta), normalised by the span b:
eta > 0 = follower to the leader's starboard, zeta > 0 = follower below.

Two corrections to the printed Eq. 3.16-3.17 (docs/model-choices.md): the squared
A(eta, zeta) in sigma_jk and in the last term of tau_jk, and the tail volume
coefficients in place of the "V_T", "V_f" symbols. :func:`influence_quadrature`
computes the same four integrals numerically; tests check the closed forms against it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..config import field_range, load
from ._jit import jitable, njit

__all__ = [
    "WakeParams", "WakeGeometry", "geometry_of", "Influence", "WakeLoads", "Increments",
    "influence", "influence_quadrature", "wake_loads", "increments", "in_vortex_core",
    "circulation", "load_wake", "vortex_lines",
]

_Q = math.pi / 4.0      # leader bound-vortex span / b: vortices at +/- pi/8
_E = math.pi / 8.0
# Python's pi ** n, fixed here: compiled code would form its own powers, a last bit apart
_PI2 = math.pi ** 2
_PI3 = math.pi ** 3


def vortex_lines(length_b: float, eta_b: float = 0.0, zeta_b: float = 0.0) -> tuple:
    """The leader's horseshoe vortex as three segments, each two (xi, eta, zeta) [b] points (an
    ndarray of it is (3, 2, 3)): the bound vortex across the leader (xi = 0, eta from -pi/8 to pi/8)
    and the two trailing vortices from its ends ``length_b`` aft; the whole wake moved by (eta_b, zeta_b).
    Floats, not arrays: the viewer draws it every few ticks, and numpy costs more on six points."""
    port, starboard = (0.0, -_E + eta_b, zeta_b), (0.0, _E + eta_b, zeta_b)
    return ((port, starboard), (port, (length_b, port[1], zeta_b)), (starboard, (length_b, starboard[1], zeta_b)))


@dataclass(frozen=True)
class WakeParams:
    """``config/wake.yaml`` (Table A.3).

    ``follower_lift``: which follower C_L enters dC_D and dC_n (docs/model-choices.md D4):
    ``isolated`` (default, no algebraic loop) or ``total`` (with dC_L).
    """

    core_radius_b: float = field(metadata=field_range(0.0, 0.5, lo_open=True))
    downwash_gradient: float = field(metadata=field_range(0.0, 1.0))
    cg_position_mac: float = field(metadata=field_range(-1.0, 2.0))
    ac_position_mac: float = field(metadata=field_range(-1.0, 2.0))
    section_lift_slope_per_rad: float = field(metadata=field_range(0.0, None, lo_open=True))
    follower_lift: str = field(default="isolated", metadata={"choices": ("isolated", "total")})


class WakeGeometry(NamedTuple):
    """Non-dimensional follower geometry used by Eq. 3.16-3.17 (derived from the airframe)."""

    mu: float          # core radius / b
    zeta_f: float      # tailfin span b_f / b (b_f = twice the fin height)
    zeta_v: float      # fin root height z_v / b (negative = above)
    eta_h: float       # tailplane span b_h / b
    tail_volume: float  # S_T l_T / (S c)
    fin_volume: float   # S_f l_f / (S b)
    aspect_ratio: float
    fin_area_ratio: float  # S_f / S
    a1: float           # tailplane lift slope [1/rad]
    cl_alpha: float     # section lift slope [1/rad]
    one_minus_deps: float
    h_minus_h0: float
    total_lift: bool

    @classmethod
    def build(cls, airframe, params: WakeParams) -> "WakeGeometry":
        g = airframe.geometry
        return cls(
            mu=params.core_radius_b,
            zeta_f=2.0 * g.tailfin_height_m / g.span_m,
            zeta_v=g.tailfin_root_z_m / g.span_m,
            eta_h=g.tailplane_span_m / g.span_m,
            tail_volume=g.tailplane_area_m2 * g.tailplane_arm_m / (g.wing_area_m2 * g.mac_m),
            fin_volume=g.tailfin_area_m2 * g.tailfin_arm_m / (g.wing_area_m2 * g.span_m),
            aspect_ratio=g.aspect_ratio,
            fin_area_ratio=g.tailfin_area_m2 / g.wing_area_m2,
            a1=g.tailplane_lift_slope_per_rad,
            cl_alpha=params.section_lift_slope_per_rad,
            one_minus_deps=1.0 - params.downwash_gradient,
            h_minus_h0=params.cg_position_mac - params.ac_position_mac,
            total_lift=params.follower_lift == "total",
        )

    def vector(self) -> np.ndarray:
        """The geometry as a kernel takes it, shape (13,) (total_lift as 0.0 / 1.0; `geometry_of` inverts
        it): a compiled call takes a named tuple about 1.5 us slower than an array."""
        return np.array(self, dtype=np.float64)


@jitable
def geometry_of(v) -> WakeGeometry:
    """The WakeGeometry of its `WakeGeometry.vector` ``v`` (13,)."""
    return WakeGeometry(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12] != 0.0)


class Influence(NamedTuple):
    """Influence factors of Eq. 3.16: wing sigma_jk, tau_jk; fin sigma_jkf; tailplane sigma_jkw."""

    sigma_jk: float
    tau_jk: float
    sigma_jkf: float
    sigma_jkw: float


class WakeLoads(NamedTuple):
    """Eq. 3.17 increments for a given leader C_L, split so the follower's own C_L^k enters at run time.

    dC_D = dCD_per_CLk * C_L^k and dC_n = dCn_fixed + dCn_per_CLk * C_L^k; the
    others are fixed for the separation. ``total_lift`` says whether C_L^k includes dC_L.
    """

    dCD_per_CLk: float
    dCL: float
    dCY: float
    dCl: float
    dCm: float
    dCn_fixed: float
    dCn_per_CLk: float
    total_lift: bool

    def vector(self) -> np.ndarray:
        """The loads as the dynamics kernel takes them, shape (8,) (total_lift as 0.0 / 1.0)."""
        return np.array(self, dtype=np.float64)


class Increments(NamedTuple):
    """The six coefficient increments on the follower (stability axes, Eq. 3.18)."""

    dCL: float
    dCD: float
    dCY: float
    dCl: float
    dCm: float
    dCn: float


NO_WAKE = WakeLoads(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False)


@njit
def _A(y: float, z: float, mu2: float) -> float:
    return y * y + z * z + mu2


@njit
def influence(eta: float, zeta: float, geo: WakeGeometry) -> Influence:
    """Closed-form influence factors (Eq. 3.16, with the squares restored) at (eta, zeta) [b]."""
    mu2 = geo.mu * geo.mu
    A0 = _A(eta, zeta, mu2)
    Am, Ap = _A(eta - _Q, zeta, mu2), _A(eta + _Q, zeta, mu2)
    sigma = math.log(Am * Ap / (A0 * A0))
    c = math.sqrt(zeta * zeta + mu2)
    tau = (-2.0 * c * (math.atan((eta - _Q) / c) + math.atan((eta + _Q) / c) - 2.0 * math.atan(eta / c))
           - _E * math.log(Ap / Am) - eta * sigma)
    zr = zeta + geo.zeta_v
    zt = zr - _E * geo.zeta_f
    sigma_f = (math.log(_A(eta - _E, zr, mu2) / _A(eta - _E, zt, mu2))
               - math.log(_A(eta + _E, zr, mu2) / _A(eta + _E, zt, mu2)))
    h = _E * geo.eta_h
    sigma_w = math.log(_A(eta - _E - h, zeta, mu2) * _A(eta + _E + h, zeta, mu2)
                       / (_A(eta - _E + h, zeta, mu2) * _A(eta + _E - h, zeta, mu2)))
    return Influence(sigma, tau, sigma_f, sigma_w)


def _upwash(y: float, z: float, mu2: float) -> float:
    """Normalised upwash sum_s s d_y / A of both leader vortices (their Biot-Savart field, thesis §3.8, L810-L836)."""
    return (y - _E) / _A(y - _E, z, mu2) - (y + _E) / _A(y + _E, z, mu2)


def _sidewash(y: float, z: float, mu2: float) -> float:
    return z / _A(y - _E, z, mu2) - z / _A(y + _E, z, mu2)


def influence_quadrature(eta: float, zeta: float, geo: WakeGeometry) -> Influence:
    """The four influence factors by numerical quadrature of the induced field (scipy.integrate.quad)."""
    from scipy.integrate import quad

    mu2 = geo.mu * geo.mu
    opts = {"epsabs": 1e-13, "epsrel": 1e-12, "limit": 200}
    pts = [p for p in (-_E, _E) if eta - _E < p < eta + _E] or None
    sigma = -2.0 * quad(lambda y: _upwash(y, zeta, mu2), eta - _E, eta + _E, points=pts, **opts)[0]
    tau = -2.0 * quad(lambda y: (y - eta) * _upwash(y, zeta, mu2), eta - _E, eta + _E, points=pts, **opts)[0]
    zr = zeta + geo.zeta_v
    sigma_f = 2.0 * quad(lambda z: _sidewash(eta, z, mu2), zr - _E * geo.zeta_f, zr, **opts)[0]
    h = _E * geo.eta_h
    pts_w = [p for p in (-_E, _E) if eta - h < p < eta + h] or None
    sigma_w = -2.0 * quad(lambda y: _upwash(y, zeta, mu2), eta - h, eta + h, points=pts_w, **opts)[0]
    return Influence(sigma, tau, sigma_f, sigma_w)


@njit
def wake_loads(eta: float, zeta: float, CL_leader: float, geo: WakeGeometry) -> WakeLoads:
    """Eq. 3.17 (corrected) at effective separation (eta*, zeta*) for leader lift coefficient C_L^j."""
    f = influence(eta, zeta, geo)
    pi = math.pi
    AR = geo.aspect_ratio
    k_drag = 2.0 * CL_leader / (_PI3 * AR)          # times C_L^k
    k_lift = geo.cl_alpha * CL_leader / (2.0 * _PI2 * AR)
    k_fin = 2.0 * CL_leader / (pi * AR * geo.zeta_f)
    dCL = -k_lift * f.sigma_jk
    dCm = (dCL * geo.h_minus_h0
           + geo.tail_volume * 2.0 * geo.a1 * CL_leader / (_PI3 * geo.eta_h * AR) * geo.one_minus_deps * f.sigma_jkw)
    return WakeLoads(
        dCD_per_CLk=k_drag * f.sigma_jk,
        dCL=dCL,
        dCY=geo.fin_area_ratio * k_fin * f.sigma_jkf,
        dCl=k_lift * f.tau_jk,
        dCm=dCm,
        dCn_fixed=-geo.fin_volume * k_fin * f.sigma_jkf,
        dCn_per_CLk=k_drag * f.tau_jk,
        total_lift=geo.total_lift,
    )


def increments(loads: WakeLoads, CL_follower_isolated: float) -> Increments:
    """The six increments for the follower's isolated C_L (Eq. 3.18 input)."""
    CLk = CL_follower_isolated + (loads.dCL if loads.total_lift else 0.0)
    return Increments(loads.dCL, loads.dCD_per_CLk * CLk, loads.dCY, loads.dCl, loads.dCm,
                      loads.dCn_fixed + loads.dCn_per_CLk * CLk)


def in_vortex_core(eta: float, zeta: float, geo: WakeGeometry) -> bool:
    """True if the follower's CG lies within a core radius of either leader vortex."""
    return min(math.hypot(eta - s, zeta) for s in (-_E, _E)) < geo.mu


def circulation(airspeed_m_s: float, span_m: float, CL_leader: float, aspect_ratio: float) -> float:
    """Leader circulation Gamma_j = 2 V b C_L / (pi AR) [m^2/s].

    Kutta-Joukowski over the bound vortex's span pi b / 4 (L218).
    """
    return 2.0 * airspeed_m_s * span_m * CL_leader / (math.pi * aspect_ratio)


def load_wake(directory=None, overrides=None) -> WakeParams:
    """Wake parameters from ``config/wake.yaml``."""
    return load(WakeParams, "wake.yaml", directory=directory, overrides=overrides)
