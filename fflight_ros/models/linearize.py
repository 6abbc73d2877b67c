"""Numerical linearization about a trim and mode identification (thesis §4.2, Eqs. 4.4-4.14).

The full nonlinear derivative is differentiated by central differences about the
trim, in the thesis' polar states: longitudinal [V (m/s), alpha, q, theta] with
inputs [delta_e, T_h]; lateral [beta, p, r, phi] with inputs [delta_a, delta_r,
delta_T] (Eqs. 4.10-4.11). For the follower the wake is re-evaluated at every
perturbed position, and the separations join the state: zeta (longitudinal) and
psi, eta (lateral; the thesis carries eta-dot instead of psi, which only changes
coordinates, and neglects the sideslip in eta-dot, which this model keeps, docs/model-choices.md F1).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from .aerodynamics import air_data
from .dynamics import NO_GUST, Plant, derivatives
from .wake import NO_WAKE

__all__ = ["LinearModel", "linearize", "dutch_roll_index", "identify_modes"]

LONG_STATES = ("V", "alpha", "q", "theta")
LAT_STATES = ("beta", "p", "r", "phi")


class LinearModel(NamedTuple):
    """Decoupled state-space models (A, B as ndarrays) with their state names."""

    A_long: np.ndarray
    B_long: np.ndarray
    long_states: tuple
    A_lat: np.ndarray
    B_lat: np.ndarray
    lat_states: tuple


def _polar(x):
    """(V, alpha, beta, p, q, r, phi, theta, psi, N, E, D) from the body state."""
    return [*air_data(x[0], x[1], x[2]), *x[3:12]]


def _body(z):
    Vt, a, b = z[0], z[1], z[2]
    return [Vt * math.cos(a) * math.cos(b), Vt * math.sin(b), Vt * math.sin(a) * math.cos(b), *z[3:12]]


def linearize(plant: Plant, trim, span: float, wake_at: Callable | None = None,
              separation: tuple[float, float] | None = None) -> LinearModel:
    """Linear models about ``trim``.

    Parameters
    ----------
    plant : Plant
    trim : TrimResult
    span : float
        Wingspan [m], to express the separation states in spans.
    wake_at : callable (eta, zeta) -> WakeLoads, optional
        For the follower: the wake at a (perturbed) separation. The leader flies
        north at E = D = 0, so eta = E / b and zeta = D / b.
    separation : (eta, zeta) [b], with ``wake_at``
        The follower's separation the trim is for.
    """
    follower = wake_at is not None
    if follower != (separation is not None):
        raise ValueError("linearize: the follower needs both wake_at and its separation")
    eta0, zeta0 = separation if follower else (0.0, 0.0)
    x0 = trim.state(position=(0.0, eta0 * span, zeta0 * span))
    z0 = np.array(_polar(x0))
    u0 = np.array(trim.controls)

    def f(z, u):
        x = _body(z)
        wake = wake_at(x[10] / span, x[11] / span) if follower else NO_WAKE
        xdot, _ = derivatives(plant.c, np.array(x), u, NO_GUST, wake.vector())
        # polar-state derivative through the chain rule of _polar at x
        U, V, W = x[0], x[1], x[2]
        Vt2 = U * U + V * V + W * W
        Vt = math.sqrt(Vt2)
        Vdot = (U * xdot[0] + V * xdot[1] + W * xdot[2]) / Vt
        adot = (U * xdot[2] - W * xdot[0]) / (U * U + W * W)
        bdot = (xdot[1] * Vt - V * Vdot) / (Vt2 * math.sqrt(1.0 - V * V / Vt2))
        return np.array([Vdot, adot, bdot, *xdot[3:12]])

    # perturbation sizes: 1e-3 m/s, 1e-6 rad, 1e-3 m; 1e-6 rad and 1 N on the inputs
    hz = np.array([1e-3, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-3, 1e-3, 1e-3])
    hu = np.array([1e-6, 1e-6, 1e-6, 1.0, 1.0])
    A = np.column_stack([(f(z0 + e, u0) - f(z0 - e, u0)) / (2 * h) for e, h in zip(np.diag(hz), hz)])
    B = np.column_stack([(f(z0, u0 + e) - f(z0, u0 - e)) / (2 * h) for e, h in zip(np.diag(hu), hu)])
    # polar index: V0 a1 b2 p3 q4 r5 phi6 theta7 psi8 N9 E10 D11; inputs de0 da1 dr2 Th3 dT4
    il, ul = [0, 1, 4, 7], [0, 3]
    it, ut = [2, 3, 5, 6], [1, 2, 4]
    long_names, lat_names = LONG_STATES, LAT_STATES
    scale_l, scale_t = np.ones(4), np.ones(4)
    if follower:
        il, it = il + [11], it + [8, 10]
        long_names, lat_names = LONG_STATES + ("zeta",), LAT_STATES + ("psi", "eta")
        scale_l, scale_t = np.r_[scale_l, 1.0 / span], np.r_[scale_t, 1.0, 1.0 / span]
    # states in spans: x_s = S x  ->  A_s = S A S^-1, B_s = S B
    Al = (scale_l[:, None] * A[np.ix_(il, il)]) / scale_l[None, :]
    At = (scale_t[:, None] * A[np.ix_(it, it)]) / scale_t[None, :]
    return LinearModel(Al, scale_l[:, None] * B[np.ix_(il, ul)], long_names,
                       At, scale_t[:, None] * B[np.ix_(it, ut)], lat_names)


def _pairs(eigs):
    return [[float(e.real), float(e.imag)] for e in eigs]


def dutch_roll_index(eigs):
    """Index of the Dutch roll's upper eigenvalue among a lateral system's ``eigs``: the complex pair
    of largest frequency (None if there is none)."""
    upper = [i for i in range(len(eigs)) if eigs[i].imag > 1e-9]
    return max(upper, key=lambda i: eigs[i].imag) if upper else None


def identify_modes(model: LinearModel) -> dict:
    """Eigenvalues by mode: short_period, phugoid, dutch_roll, roll, spiral (lists of [re, im]).

    Longitudinal: the two poles of largest modulus are the short period, the rest
    the phugoid, except that with a zeta state the pole that moves zeta most is
    ``heave``. Lateral: the complex pair of largest frequency is the Dutch roll,
    the remaining pole of largest modulus (with its conjugate) the roll; the
    rest is the spiral (for the follower the spiral group the wake breaks it
    into, L1148) and its unstable members are listed again as ``wake_roll``.
    """
    out: dict = {}
    lam, vec = np.linalg.eig(model.A_long)
    order = list(np.argsort(-np.abs(lam)))
    sp, rest = order[:2], order[2:]
    if "zeta" in model.long_states:
        k = model.long_states.index("zeta")
        weight = np.abs(vec[k, :]) / np.linalg.norm(vec, axis=0)
        heave = max(rest, key=lambda i: weight[i])
        rest = [i for i in rest if i != heave]
        out["heave"] = _pairs(lam[[heave]])
    out["short_period"] = _pairs(lam[sp])
    out["phugoid"] = _pairs(lam[rest])

    lam, _ = np.linalg.eig(model.A_lat)
    idx = list(range(len(lam)))
    dr = dutch_roll_index(lam)
    taken = []
    if dr is not None:
        conj = min((i for i in idx if i != dr), key=lambda i: abs(lam[i] - np.conj(lam[dr])))
        taken = [dr, conj]
    rest = [i for i in idx if i not in taken]
    roll = max(rest, key=lambda i: abs(lam[i]))
    roll_set = [roll]
    if abs(lam[roll].imag) > 1e-9:
        roll_set.append(min((i for i in rest if i != roll), key=lambda i: abs(lam[i] - np.conj(lam[roll]))))
    spiral = [i for i in rest if i not in roll_set]
    out["dutch_roll"] = _pairs(lam[taken])
    out["roll"] = _pairs(lam[roll_set])
    out["spiral"] = _pairs(lam[spiral])
    if "eta" in model.lat_states:
        out["wake_roll"] = [p for p in out["spiral"] if p[0] > 0.0]
    return out
