"""Gain design from the specifications (thesis Ch. 5-6; docs/controller-design.md).

The thesis prints no gains. Every loop is designed here on the linearized Condition
One model with python-control, in the thesis' order: the DQ law by pole placement,
climb rate and auto-thrust together (they are coupled, L1207), altitude P then PID,
the DPDR law by LQR with input mixing, the cross-track velocity and separation loops
and the lateral PID, and the xi-hold gain as a fraction of the ultimate gain. The
cascade is assembled with ``control.interconnect`` from the laws of
:mod:`fflight_ros.control.longitudinal` and :mod:`fflight_ros.control.lateral`.
Gains are chosen by minimising the distance to the specified settling time with
scipy.optimize, subject to the overshoot bound; each loop's achieved poles, damping
and settling time are reported against its spec.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import control as ct
import numpy as np
from scipy.optimize import minimize, minimize_scalar

from ..config import FflightError, as_data, field_range, load
from ..models.linearize import dutch_roll_index, linearize
from .gains import AllocationGains, Gains, LateralGains, LongitudinalGains, XiHoldGains, partial

__all__ = ["DesignSpecs", "LoopReport", "AllocationReport", "design", "load_specs", "longitudinal_loop",
           "lateral_loop", "roll_disturbance_loop", "allocation_bounds", "allocate", "write_gains"]

_T_LONG = np.linspace(0.0, 600.0, 3001)
_T_MID = np.linspace(0.0, 300.0, 3001)
_T_FAST = np.linspace(0.0, 60.0, 3001)

#: a designed loop meets its spec when it settles within this fraction of the specified time ...
SETTLING_TOLERANCE = 0.1
#: ... and overshoots at most this many percentage points above the specified bound (the
#: overshoot is read off a sampled step response)
OVERSHOOT_MARGIN_PCT = 0.5
#: the overshoot bound [%] of the loops specified with none: cross-track velocity and P, the roll step
NO_OVERSHOOT_PCT = 0.5
#: the DPDR roll step's settling time [s]: the thesis' "about 4 s"
_ROLL_SETTLING_S = 4.0
#: where Nelder-Mead starts the climb-rate and auto-thrust search (K_zdot [1/s], K_v_p [N s/m],
#: K_v_i [1/s]; in log space): the order of each gain for the 747 at cruise, so that the simplex
#: starts inside the stable region
_CLIMB_AUTOTHRUST_START = {"K_zdot": 0.3, "K_v_p": 3.0e4, "K_v_i": 0.04}


@dataclass(frozen=True)
class _DQSpec:
    short_period_poles: tuple[tuple[float, float], tuple[float, float]] = field(metadata=field_range())
    integrator_pole: float = field(metadata=field_range(None, 0.0))


@dataclass(frozen=True)
class _TimeSpec:
    settling_time_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    max_overshoot_pct: float = field(metadata=field_range(0.0, 100.0))
    pid_zero_lead: float = field(default=1.2, metadata=field_range(1.0, 5.0))


@dataclass(frozen=True)
class _DPDRSpec:
    max_state_deg: float = field(metadata=field_range(0.0, None, lo_open=True))
    max_input_deg: float = field(metadata=field_range(0.0, None, lo_open=True))
    roll_per_sideslip: float = field(metadata=field_range(-30.0, 30.0))
    dutch_roll_decay_rate_1_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    roll_observer_time_constant_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    roll_observer_washout_s: float = field(metadata=field_range(0.0, None, lo_open=True))


@dataclass(frozen=True)
class _CrossTrackSpec:
    velocity_settling_time_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    settling_time_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    max_overshoot_pct: float = field(metadata=field_range(0.0, 100.0))
    pid_zero_lead: float = field(metadata=field_range(1.0, 5.0))


@dataclass(frozen=True)
class _FormationSpec:
    xi_settling_time_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    xi_max_overshoot_pct: float = field(metadata=field_range(0.0, 100.0))
    xi_rate_time_s: float = field(metadata=field_range(0.0, None))


@dataclass(frozen=True)
class _AllocationSpec:
    steady_aileron_travel_fraction: float = field(metadata=field_range(0.0, 1.0))
    diff_thrust_limit_fraction: float = field(metadata=field_range(0.0, 1.0))


@dataclass(frozen=True)
class DesignSpecs:
    """``config/design.yaml``."""

    dq: _DQSpec
    climb_rate: _TimeSpec
    autothrust: _TimeSpec
    altitude: _TimeSpec
    dpdr: _DPDRSpec
    cross_track: _CrossTrackSpec
    formation: _FormationSpec
    allocation: _AllocationSpec


def load_specs(directory=None) -> DesignSpecs:
    """Design specifications from ``config/design.yaml``."""
    return load(DesignSpecs, "design.yaml", directory=directory)


@dataclass
class LoopReport:
    """What one designed loop achieves, against its spec."""

    loop: str
    spec: str
    poles: list
    damping: float
    settling_time_s: float
    overshoot_pct: float
    ok: bool

    def line(self) -> str:
        poles = ", ".join(f"{p.real:+.3f}{p.imag:+.3f}j" for p in self.poles[:4])
        return (f"{self.loop:<22s} t_s {self.settling_time_s:7.1f} s  OS {self.overshoot_pct:5.1f} %  "
                f"zeta {self.damping:5.2f}  {'ok ' if self.ok else 'MISS'}  spec: {self.spec}  poles: {poles}")


def _damping(poles) -> float:
    """Damping of the dominant (slowest) pole pair; for two real poles the equivalent zeta."""
    poles = sorted(poles, key=lambda p: abs(p))
    p = poles[0]
    if abs(p.imag) > 1e-9:
        return -p.real / abs(p)
    reals = [q.real for q in poles if abs(q.imag) <= 1e-9][:2]
    if len(reals) < 2:
        return 1.0
    return -(reals[0] + reals[1]) / (2.0 * math.sqrt(reals[0] * reals[1]))


def _meets(ts: float, os_: float, ts_spec: float, os_max: float) -> bool:
    """The acceptance rule: settling time ``ts`` [s] within SETTLING_TOLERANCE of ``ts_spec`` and
    overshoot ``os_`` [%] within OVERSHOOT_MARGIN_PCT of ``os_max``."""
    return abs(ts - ts_spec) <= SETTLING_TOLERANCE * ts_spec and os_ <= os_max + OVERSHOOT_MARGIN_PCT


def _info(sys, T):
    """(5 % settling time [s], overshoot [%]) of the unit step; inf for a response that never settles."""
    try:
        info = ct.step_info(sys, T=T, SettlingTimeThreshold=0.05)
    except (IndexError, ValueError):
        return math.inf, math.inf
    return float(info["SettlingTime"]), float(info["Overshoot"])


# ---------------------------------------------------------------------------- longitudinal

def _lon(scratch: dict, **trial) -> LongitudinalGains:
    """The longitudinal gains designed so far (``scratch``) with a ``trial``'s, the rest NaN."""
    return partial(LongitudinalGains, {**scratch, **trial})


def _lat(scratch: dict, **trial) -> LateralGains:
    """The lateral gains designed so far (``scratch``) with a ``trial``'s, the rest NaN."""
    return partial(LateralGains, {**scratch, **trial})


def _long_plant(lin, V):
    """Outputs v, alpha, q, zdot (down +, V(alpha - theta)), zddot (V(alpha_dot - q)); inputs de, T."""
    A, B = lin.A_long, lin.B_long
    C = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, V, 0, -V]], dtype=float)
    D = np.zeros((4, 2))
    C = np.vstack([C, V * (A[1, :] - np.array([0, 0, 1.0, 0]))])
    D = np.vstack([D, V * B[1, :]])
    return ct.ss(A, B, C, D, inputs=["de", "T"], outputs=["v", "alpha", "q", "zdot", "zddot"], name="plant")


def longitudinal_loop(lin, V, g: LongitudinalGains, outer: str = "climb"):
    """The closed longitudinal cascade (linear) with gains ``g``.

    outer = 'climb': inputs (zdot_c, v_c), outputs (v, zdot); 'altitude': inputs (r_z, v_c)
    with the P loop; 'altitude_pid': (z_c, v_c) with the PID around it; both output (v, zdot, z).
    """
    dq = ct.ss([[0.0]], [[0.0, 0.0, -1.0, 1.0]], [[-g.K_zddot_i]],
               [[-g.K_alpha, -g.K_q, 0.0, g.K_zddot_f]],
               inputs=["alpha", "q", "zddot", "zddot_c"], outputs=["de"], name="dq")
    climb = ct.ss([], [], [], [[g.K_zdot, -g.K_zdot]], inputs=["zdot_c", "zdot"], outputs=["zddot_c"],
                  name="climb")
    at = ct.ss([[0.0]], [[1.0, -1.0]], [[g.K_v_p * g.K_v_i]], [[0.0, -g.K_v_p]],
               inputs=["v_c", "v"], outputs=["T"], name="autothrust")
    blocks = [_long_plant(lin, V), dq, climb, at]
    inputs, outputs = ["zdot_c", "v_c"], ["v", "zdot"]
    if outer in ("altitude", "altitude_pid"):
        outputs = ["v", "zdot", "z"]
        blocks.append(ct.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["zdot"], outputs=["z"], name="zint"))
        blocks.append(ct.ss([], [], [], [[g.K_z, -g.K_z]], inputs=["r_z", "z"], outputs=["zdot_c"],
                            name="altitude"))
        if outer == "altitude_pid":
            # r_z = K_zi (x_zi + K_zp e - K_zd zdot), x_zi' = e = z_c - z
            Ki, Kp, Kd = g.K_z_pid_i, g.K_z_pid_p, g.K_z_pid_d
            blocks.append(ct.ss([[0.0]], [[1.0, -1.0, 0.0]], [[Ki]], [[Ki * Kp, -Ki * Kp, -Ki * Kd]],
                                inputs=["z_c", "z", "zdot"], outputs=["r_z"], name="pid"))
            inputs = ["z_c", "v_c"]
        else:
            inputs = ["r_z", "v_c"]
    return ct.interconnect(blocks, inputs=inputs, outputs=outputs)


def _design_dq(lin, V, spec):
    A, B = lin.A_long, lin.B_long
    Asp, Bsp = A[1:3, 1:3], B[1:3, 0:1]
    Cz = V * (Asp[0, :] - np.array([0.0, 1.0]))
    Dz = V * Bsp[0, 0]
    Aa = np.block([[Asp, np.zeros((2, 1))], [-Cz[None, :], np.zeros((1, 1))]])
    Ba = np.vstack([Bsp, [[-Dz]]])
    poles = [complex(*p) for p in spec.short_period_poles] + [spec.integrator_pole]
    K = ct.place(Aa, Ba, poles)[0]
    g = {"K_alpha": float(K[0]), "K_q": float(K[1]), "K_zddot_i": float(K[2]),
         "K_zddot_f": float(K[2] / spec.integrator_pole)}    # the design's scratch: the gains so far
    achieved = np.linalg.eigvals(Aa - Ba @ K[None, :])
    sp = max(achieved, key=lambda p: p.imag)
    ok = all(min(abs(a - p) for a in achieved) < 1e-6 for p in poles)
    return g, LoopReport("DQ (pole placement)", f"poles {poles[0]:.3f}, {spec.integrator_pole}", list(achieved),
                         -sp.real / abs(sp), float("nan"), float("nan"), ok)


def _design_climb_and_autothrust(lin, V, g, climb, at):
    def cost(p):
        trial = dict(g, K_zdot=math.exp(p[0]), K_v_p=math.exp(p[1]), K_v_i=math.exp(p[2]))
        sys = longitudinal_loop(lin, V, _lon(trial))
        if np.max(np.linalg.eigvals(sys.A).real) >= 0.0:
            return 1e3
        ts1, os1 = _info(sys[1, 0], _T_MID)
        ts2, os2 = _info(sys[0, 1], _T_LONG)
        return (((ts1 - climb.settling_time_s) / climb.settling_time_s) ** 2
                + ((ts2 - at.settling_time_s) / at.settling_time_s) ** 2
                + max(0.0, os1 - climb.max_overshoot_pct) ** 2 + max(0.0, os2 - at.max_overshoot_pct) ** 2)

    res = minimize(cost, np.log(list(_CLIMB_AUTOTHRUST_START.values())), method="Nelder-Mead",
                   options={"xatol": 1e-3, "fatol": 1e-7, "maxiter": 400})
    g = dict(g, K_zdot=math.exp(res.x[0]), K_v_p=math.exp(res.x[1]), K_v_i=math.exp(res.x[2]))
    sys = longitudinal_loop(lin, V, _lon(g))
    poles = list(np.linalg.eigvals(sys.A))
    ts1, os1 = _info(sys[1, 0], _T_MID)
    ts2, os2 = _info(sys[0, 1], _T_LONG)
    reps = [
        LoopReport("climb rate", f"t_s {climb.settling_time_s:g} s, OS < {climb.max_overshoot_pct:g} %", poles,
                   _damping(poles), ts1, os1, _meets(ts1, os1, climb.settling_time_s, climb.max_overshoot_pct)),
        LoopReport("auto-thrust", f"t_s {at.settling_time_s:g} s, OS < {at.max_overshoot_pct:g} %", poles,
                   _damping(poles), ts2, os2, _meets(ts2, os2, at.settling_time_s, at.max_overshoot_pct)),
    ]
    return g, reps


def _scalar_design(make, ts_target, os_max, T, lo, hi):
    """Gain in [lo, hi] (log scale) whose step settles nearest ts_target with overshoot <= os_max."""
    def cost(p):
        sys = ct.ss(make(math.exp(p)))
        if np.max(np.linalg.eigvals(sys.A).real) >= 0.0:
            return 1e3
        ts, os_ = _info(sys, T)
        return ((ts - ts_target) / ts_target) ** 2 + max(0.0, os_ - os_max) ** 2

    res = minimize_scalar(cost, bounds=(math.log(lo), math.log(hi)), method="bounded",
                          options={"xatol": 1e-4})
    return math.exp(res.x)


def _pid_zeros(p_loop_poles, lead: float):
    """(K_p, K_d) putting the PID's complex zero pair just in front of the slowest complex pole pair.

    The thesis places the zeros "close to, but in front of the complex pole pair, and in line
    with the pole pair breakaway point" (L1492, L1911): here at ``lead`` times that pair.
    The PID is K_i (K_d s^2 + K_p s + 1) / s.
    """
    pairs = [p for p in p_loop_poles if p.imag > 1e-9]
    if not pairs:
        raise FflightError("PID design: the P loop has no complex pole pair to place the zeros at")
    z = lead * min(pairs, key=abs)
    mag2 = abs(z) ** 2
    return float(-2.0 * z.real / mag2), float(1.0 / mag2)


def _design_altitude(lin, V, g, spec):
    Kz = _scalar_design(lambda k: longitudinal_loop(lin, V, _lon(g, K_z=k), "altitude")[2, 0],
                        spec.settling_time_s, spec.max_overshoot_pct, _T_LONG, 1e-3, 1.0)
    g = dict(g, K_z=Kz)
    p_sys = longitudinal_loop(lin, V, _lon(g), "altitude")
    ts_p, os_p = _info(p_sys[2, 0], _T_LONG)
    p_poles = list(np.linalg.eigvals(p_sys.A))

    kp, kd = _pid_zeros(p_poles, spec.pid_zero_lead)
    ki = _scalar_design(lambda k: longitudinal_loop(lin, V, _lon(g, K_z_pid_i=k, K_z_pid_p=kp, K_z_pid_d=kd),
                                                    "altitude_pid")[2, 0],
                        spec.settling_time_s, spec.max_overshoot_pct, _T_LONG, 1e-4, 10.0)
    g = dict(g, K_z_pid_i=ki, K_z_pid_p=kp, K_z_pid_d=kd)
    sys = longitudinal_loop(lin, V, _lon(g), "altitude_pid")
    ts, os_ = _info(sys[2, 0], _T_LONG)
    poles = list(np.linalg.eigvals(sys.A))
    spec_txt = f"t_s {spec.settling_time_s:g} s, OS < {spec.max_overshoot_pct:g} %"
    return g, [
        LoopReport("altitude P", spec_txt, p_poles, _damping(p_poles), ts_p, os_p,
                   ts_p <= (1.0 + SETTLING_TOLERANCE) * spec.settling_time_s
                   and os_p <= spec.max_overshoot_pct + OVERSHOOT_MARGIN_PCT),
        LoopReport("altitude PID", spec_txt, poles, _damping(poles), ts, os_,
                   _meets(ts, os_, spec.settling_time_s, spec.max_overshoot_pct)),
    ]


# ---------------------------------------------------------------------------- lateral

def lateral_loop(lin, g: LateralGains, outer: str = "velocity", *, gravity: float):
    """The closed lateral cascade (linear), cross-track y [m] starboard +, with gains ``g``.

    outer = 'dpdr': inputs (phi_c, beta_c), outputs (phi, beta); 'velocity': input ydot_c;
    'track': input r_y (P loop); 'track_pid': input y_c. Outputs ydot (and y for the track loops).
    ``gravity`` [m/s^2] turns bank into the track's turn rate.
    """
    A, B = lin.A_lat, lin.B_lat[:, :2]
    K = np.array(g.K_dpdr)
    M = np.array(g.M_dpdr)
    plant = ct.ss(A, B, np.eye(4), np.zeros((4, 2)), inputs=["da", "dr"],
                  outputs=["beta", "p", "r", "phi"], name="plant")
    dpdr = ct.ss([], [], [], np.hstack([M, -K]), inputs=["phi_c", "beta_c", "beta", "p", "r", "phi"],
                 outputs=["da", "dr"], name="dpdr")
    blocks = [plant, dpdr]
    if outer == "dpdr":
        return ct.interconnect(blocks, inputs=["phi_c", "beta_c"], outputs=["phi", "beta"])
    # yddot = g phi (Eq. 5.26); beta_c = 0
    blocks.append(ct.ss([[0.0]], [[gravity]], [[1.0]], [[0.0]], inputs=["phi"], outputs=["ydot"], name="turn"))
    blocks.append(ct.ss([], [], [], [[g.K_ydot, -g.K_ydot], [0.0, 0.0]], inputs=["ydot_c", "ydot"],
                        outputs=["phi_c", "beta_c"], name="velocity"))
    inputs, outputs = ["ydot_c"], ["ydot"]
    if outer in ("track", "track_pid"):
        outputs = ["ydot", "y"]
        blocks.append(ct.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["ydot"], outputs=["y"], name="yint"))
        blocks.append(ct.ss([], [], [], [[g.K_y, -g.K_y]], inputs=["r_y", "y"], outputs=["ydot_c"],
                            name="track"))
        inputs = ["r_y"]
        if outer == "track_pid":
            Ki, Kp, Kd = g.K_y_pid_i, g.K_y_pid_p, g.K_y_pid_d
            blocks.append(ct.ss([[0.0]], [[1.0, -1.0, 0.0]], [[Ki]], [[Ki * Kp, -Ki * Kp, -Ki * Kd]],
                                inputs=["y_c", "y", "ydot"], outputs=["r_y"], name="pid"))
            inputs = ["y_c"]
    return ct.interconnect(blocks, inputs=inputs, outputs=outputs)


def _design_dpdr(lin, spec, gravity):
    A, B = lin.A_lat, lin.B_lat[:, :2]
    q = 1.0 / math.radians(spec.max_state_deg) ** 2
    r = 1.0 / math.radians(spec.max_input_deg) ** 2
    K, _, _ = ct.lqr(A, B, q * np.eye(4), r * np.eye(2))
    K = np.asarray(K)
    Acl = A - B @ K
    C = np.array([[0, 0, 0, 1.0], [1.0, 0, 0, 0]])  # (phi, beta)
    G0 = -C @ np.linalg.solve(Acl, B)
    M = np.linalg.solve(G0, np.array([[1.0, spec.roll_per_sideslip], [0.0, 1.0]]))
    # G0: steady (phi, beta) per unit aileron / rudder added after the DPDR law, the cross-track
    # loop open (the filter's rudder limit needs it closed: complementary_filter.rudder_share_limit)
    g = {"K_dpdr": K.tolist(), "M_dpdr": M.tolist(), "G0_dpdr": G0.tolist()}
    poles = list(np.linalg.eigvals(Acl))
    zeta = min(-p.real / abs(p) for p in poles)   # least-damped closed-loop lateral pole
    # L1584's "damping from 0.015 to 1.4", read off the pole map of Fig. 5.23a: the Dutch-roll pair's
    # decay rate -Re(p) [1/s] (a damping ratio cannot exceed 1 for an oscillatory pair; docs K16)
    dr = dutch_roll_index(poles)
    if dr is None:
        raise FflightError("DPDR design: the closed loop has no oscillatory (Dutch-roll) pair")
    decay = -poles[dr].real
    sys = lateral_loop(lin, _lat(g), "dpdr", gravity=gravity)
    ts_roll, os_roll = _info(sys[0, 0], _T_FAST)
    target = spec.dutch_roll_decay_rate_1_s
    return g, LoopReport("DPDR (LQR)", f"Q 1/{spec.max_state_deg:g} deg^2, R 1/{spec.max_input_deg:g} deg^2; "
                         f"roll step t_s about {_ROLL_SETTLING_S:g} s, no overshoot; Dutch roll -Re p {decay:.2f} 1/s "
                         f"(about {target:g}, L1584)", poles, zeta, ts_roll, os_roll,
                         ts_roll <= (1.0 + SETTLING_TOLERANCE) * _ROLL_SETTLING_S and os_roll <= NO_OVERSHOOT_PCT
                         and abs(decay - target) <= SETTLING_TOLERANCE * target)


def roll_disturbance_loop(lin, g: LateralGains, observer: bool = True):
    """The DPDR loop (linear) with the roll-axis disturbance observer if ``observer``: inputs
    (phi_c, a p-dot disturbance [rad/s^2], a rolling moment per roll inertia), output phi. States:
    beta, p, r, phi and the observer's two low-passes and wash-out (control.lateral.roll_observer)."""
    A, B = lin.A_lat, lin.B_lat[:, :2]
    K, M0 = np.array(g.K_dpdr), np.array(g.M_dpdr)[:, 0]
    n = 7 if observer else 4
    F = np.zeros((2, n))            # u = F x + M0 phi_c: the law, less the observer's estimate
    F[:, :4] = -K
    if observer:
        To, Tw = g.T_roll_observer, g.T_roll_observer_washout
        row = np.asarray(g.roll_model, dtype=float)     # L_beta, L_p, L_r, L_da, L_dr
        d = np.zeros(n)                                     # d = (p - lp_p) / T_o - lp_m
        d[1], d[4], d[5] = 1.0 / To, -1.0 / To, -1.0
        F[0] -= (d - np.eye(n)[6]) / row[3]
    Aa = np.zeros((n, n))
    Ba = np.zeros((n, 2))
    Aa[:4, :4] = A
    Aa[:4] += B @ F
    Ba[:4, 0] = B @ M0
    Ba[1, 1] = 1.0
    if observer:
        Aa[4, 1], Aa[4, 4] = 1.0 / To, -1.0 / To                       # lp_p
        model = np.zeros(n)
        model[:3] = row[:3]
        Aa[5] = (model + row[3] * F[0] + row[4] * F[1]) / To
        Aa[5, 5] -= 1.0 / To                                           # lp_m
        Ba[5, 0] = (row[3] * M0[0] + row[4] * M0[1]) / To
        Aa[6] = d / Tw
        Aa[6, 6] -= 1.0 / Tw                                           # wash-out
    C = np.zeros((1, n))
    C[0, 3] = 1.0
    return ct.ss(Aa, Ba, C, np.zeros((1, 2)), inputs=["phi_c", "pdot_d"], outputs=["phi"])


def _design_roll_observer(lin, g, spec):
    """Roll-axis disturbance observer (docs/controller-design.md K18): its model is the design
    model's p-dot row, its time constant and wash-out the spec's; reported against the law alone
    by the bank a rolling-moment step leaves."""
    row = [*lin.A_lat[1, :3], *lin.B_lat[1, :2]]
    g = dict(g, roll_model=[float(v) for v in row], T_roll_observer=spec.roll_observer_time_constant_s,
             T_roll_observer_washout=spec.roll_observer_washout_s)
    # the bank a unit step of roll acceleration has built 5 s on (the law alone: its steady 0.63 rad)
    T = np.linspace(0.0, 5.0, 501)
    bank = {o: float(ct.step_response(roll_disturbance_loop(lin, _lat(g), o)[0, 1], T)[1][-1]) for o in (False, True)}
    sys = roll_disturbance_loop(lin, _lat(g))
    ts, os_ = _info(sys[0, 0], _T_FAST)
    poles = list(sys.poles())
    return g, LoopReport("roll observer", f"T {spec.roll_observer_time_constant_s:g} s, wash-out "
                         f"{spec.roll_observer_washout_s:g} s: bank 5 s after a unit roll-acceleration step "
                         f"{bank[True]:.3f} rad (the law alone {bank[False]:.3f}); roll step as DPDR",
                         poles, _damping(poles), ts, os_,
                         abs(bank[True]) < 0.5 * abs(bank[False]) and os_ <= NO_OVERSHOOT_PCT
                         and all(p.real < 0 for p in poles))


def _design_cross_track(lin, g, spec, gravity):
    Kyd = _scalar_design(lambda k: lateral_loop(lin, _lat(g, K_ydot=k), "velocity", gravity=gravity)[0, 0],
                         spec.velocity_settling_time_s, NO_OVERSHOOT_PCT, _T_MID, 1e-4, 1.0)
    g = dict(g, K_ydot=Kyd)
    v_sys = lateral_loop(lin, _lat(g), "velocity", gravity=gravity)
    ts_v, os_v = _info(v_sys[0, 0], _T_MID)
    Ky = _scalar_design(lambda k: lateral_loop(lin, _lat(g, K_y=k), "track", gravity=gravity)[1, 0],
                        spec.settling_time_s, NO_OVERSHOOT_PCT, _T_LONG, 1e-3, 2.0)
    g = dict(g, K_y=Ky)
    p_sys = lateral_loop(lin, _lat(g), "track", gravity=gravity)
    ts_p, os_p = _info(p_sys[1, 0], _T_LONG)

    kp, kd = _pid_zeros(list(np.linalg.eigvals(p_sys.A)), spec.pid_zero_lead)
    ki = _scalar_design(lambda k: lateral_loop(lin, _lat(g, K_y_pid_i=k, K_y_pid_p=kp, K_y_pid_d=kd),
                                               "track_pid", gravity=gravity)[1, 0],
                        spec.settling_time_s, spec.max_overshoot_pct, _T_LONG, 1e-4, 10.0)
    g = dict(g, K_y_pid_i=ki, K_y_pid_p=kp, K_y_pid_d=kd)
    sys = lateral_loop(lin, _lat(g), "track_pid", gravity=gravity)
    ts, os_ = _info(sys[1, 0], _T_LONG)
    reps = []
    for name, s, t, o, target, os_max in (
            ("cross-track velocity", v_sys, ts_v, os_v, spec.velocity_settling_time_s, NO_OVERSHOOT_PCT),
            ("cross-track P", p_sys, ts_p, os_p, spec.settling_time_s, NO_OVERSHOOT_PCT),
            ("cross-track PID", sys, ts, os_, spec.settling_time_s, spec.max_overshoot_pct)):
        poles = list(np.linalg.eigvals(s.A))
        reps.append(LoopReport(name, f"t_s {target:g} s, OS < {os_max:g} %", poles, _damping(poles), t, o,
                               _meets(t, o, target, os_max)))
    return g, reps


def _design_xi(lin, V, g, span, spec):
    """xi-hold: v_c = K_xi (xi b - xi_c) + K_xi T_xi_d xi' b, xi' b = -(v - v_leader) (L1799-L1818).

    Eq. 5.15 is the P law (T_xi_d = 0); the relative-speed term (T_xi_d = ``spec.xi_rate_time_s``,
    docs/controller-design.md K19) lets the loop settle in the thesis' 120 s within its overshoot.
    The thesis takes 0.125 of the experimentally found ultimate gain (Ziegler-Nichols, Eq. 6.1).
    Here the ultimate gain is the P law's linear gain margin, and K_xi is chosen for the
    specified settling and overshoot of xi; the report gives its fraction of the ultimate gain.
    """
    G_v = longitudinal_loop(lin, V, g, "climb")[0, 1]   # v_c -> v (strictly proper)
    A, B, C = (np.asarray(m) for m in (G_v.A, G_v.B, G_v.C))
    n = A.shape[0]
    # states (loop, e) with e' = v, e = -(xi b) as a perturbation; the P law feeds back e,
    # the rate term T_d e' = T_d v (the measured relative speed: no derivative is taken)
    A_e = np.block([[A, np.zeros((n, 1))], [C, np.zeros((1, 1))]])
    B_e = np.vstack([B, np.zeros((1, 1))])
    C_e = np.hstack([np.zeros((1, n)), [[1.0]]])
    gm, _, _, _ = ct.margin(ct.ss(A_e, B_e, C_e, 0.0))
    if not np.isfinite(gm):
        raise FflightError("xi-hold design: the loop has no ultimate gain (infinite gain margin)")
    T_d = spec.xi_rate_time_s
    C_fb = np.hstack([T_d * C, [[1.0]]])

    def closed(k):                                  # xi_c -> xi
        return ct.ss(A_e - k * B_e @ C_fb, k * B_e, C_e, 0.0)

    T = np.linspace(0.0, 1200.0, 6001)
    K_xi = _scalar_design(closed, spec.xi_settling_time_s, spec.xi_max_overshoot_pct, T, 1e-3 * gm, 2.0 * gm)
    g = XiHoldGains(K_xi=float(K_xi), K_xi_ultimate=float(gm), T_xi_d=float(T_d))
    ts, os_ = _info(closed(K_xi), T)
    poles = list(closed(K_xi).poles())
    return g, LoopReport("xi-hold", f"t_s {spec.xi_settling_time_s:g} s, OS < {spec.xi_max_overshoot_pct:g} %; "
                         f"K_xi = {K_xi / gm:.3f} x the P law's ultimate gain {gm:.4g} 1/s (thesis 0.125), "
                         f"relative-speed term T_xi_d {T_d:g} s",
                         poles, _damping(poles), ts, os_,
                         abs(ts - spec.xi_settling_time_s) <= SETTLING_TOLERANCE * spec.xi_settling_time_s
                         and os_ <= spec.xi_max_overshoot_pct)


def allocation_bounds(models, spec: _AllocationSpec) -> dict:
    """The least-thrust trim's bounds [rad]: the steady aileron's share of its travel and the
    complementary filter's sideslip limit (config/autopilot.yaml, L2029)."""
    ail = models.airframe.actuators.aileron
    a = spec.steady_aileron_travel_fraction * math.radians(min(ail.max_deg, -ail.min_deg))
    b = math.radians(models.config.autopilot.complementary_filter.sideslip_limit_deg)
    return {"delta_a": (-a, a), "beta": (-b, b)}


def allocate(models, eta: float, zeta: float, spec: _AllocationSpec | None = None):
    """The least-thrust trim of the follower at (eta, zeta) [b] under ``spec``'s limits
    (models/trim.min_thrust_trim): how its wake's rolling moment is best carried."""
    from ..models.trim import min_thrust_trim
    spec = spec or models.config.design.allocation
    return min_thrust_trim(models.plant, models.airspeed, models.wake_at(eta, zeta), allocation_bounds(models, spec),
                           spec.diff_thrust_limit_fraction, engine=models.engine,
                           guess=models.follower_trim(eta, zeta, "rudder"), level=models.level)


@dataclass
class AllocationReport:
    """The roll-trim allocation at the filter's design point, against the aileron-free split."""

    eta_b: float
    zeta_b: float
    allocated: object       # TrimResult of least thrust
    aileron_free: object    # TrimResult with the aileron at 0 and the same differential thrust
    leader_thrust_N: float
    aileron_bound_deg: float
    loop: str = "roll-trim allocation"

    def line(self) -> str:
        a, f = self.allocated, self.aileron_free
        d = math.degrees
        saving = 100.0 * (1.0 - a.T_h / self.leader_thrust_N)
        free = 100.0 * (1.0 - f.T_h / self.leader_thrust_N)
        return (f"{self.loop:<22s} at ({self.eta_b:g}, {self.zeta_b:g}) b: "
                f"aileron {d(a.delta_a):+.2f} deg (bound {self.aileron_bound_deg:.2f}), "
                f"sideslip {d(a.beta):.2f} deg, rudder {d(a.delta_r):.2f} deg, "
                f"delta_T {a.delta_T / 1e3:.2f} kN ({100.0 * abs(a.delta_T) / a.T_h:.1f} % of thrust): saving "
                f"{saving:.2f} % against {free:.2f} % with the aileron at 0 (sideslip {d(f.beta):.2f} deg)")


def _design_allocation(models, spec: _AllocationSpec):
    """The steady aileron share of the complementary filter: the least-thrust trim's aileron at the
    point where the filter's sideslip limit is set (the thesis' optimum, K11)."""
    cf = models.config.autopilot.complementary_filter
    eta, zeta = cf.sideslip_limit_eta_b, cf.sideslip_limit_zeta_b
    best = allocate(models, eta, zeta, spec)
    free = models.follower_trim(eta, zeta, fixed={"delta_a_deg": 0.0, "delta_T_kN": best.delta_T / 1e3})
    bound = math.degrees(allocation_bounds(models, spec)["delta_a"][1])
    report = AllocationReport(eta, zeta, best, free, models.leader_trim.T_h, bound)
    return AllocationGains(steady_aileron=abs(best.delta_a)), report


def design(models, specs: DesignSpecs | None = None):
    """Design every gain; returns (Gains, list of LoopReport)."""
    specs = specs or models.config.design
    trim = models.leader_trim
    lin = linearize(models.plant, trim, models.span)
    V = trim.airspeed
    g, rep = _design_dq(lin, V, specs.dq)
    reports = [rep]
    g, reps = _design_climb_and_autothrust(lin, V, g, specs.climb_rate, specs.autothrust)
    reports += reps
    g, reps = _design_altitude(lin, V, g, specs.altitude)
    reports += reps
    longitudinal = LongitudinalGains(**g)
    gl, rep = _design_dpdr(lin, specs.dpdr, models.plant.g)
    reports.append(rep)
    gl, rep = _design_roll_observer(lin, gl, specs.dpdr)
    reports.append(rep)
    gl, reps = _design_cross_track(lin, gl, specs.cross_track, models.plant.g)
    reports += reps
    xi_hold, rep = _design_xi(lin, V, longitudinal, models.span, specs.formation)
    reports.append(rep)
    allocation, rep = _design_allocation(models, specs.allocation)
    reports.append(rep)
    return Gains(longitudinal, LateralGains(**_tuples(gl)), xi_hold, allocation), reports


def _tuples(values: dict) -> dict:
    """Lists (the design's matrices) as the tuples of a frozen gains class."""
    return {k: tuple(tuple(r) if isinstance(r, list) else r for r in v) if isinstance(v, list) else v
            for k, v in values.items()}


def write_gains(gains: Gains, reports, path) -> None:
    """Write config/gains.yaml atomically, each loop's achieved figures as comments."""
    import os
    import tempfile

    import yaml

    lines = ["# Controller gains derived by `fflight design` from config/design.yaml on the linearized",
             "# Condition One model (thesis Ch. 5-6 print no gains); one section per cascade",
             "# (control/gains.py names each gain). SI units and radians:",
             "# K_v_p [N/(m/s)]; K_v_i, K_zdot, K_z, K_y, K_xi [1/s]; K_ydot [rad/(m/s)];",
             "# K_dpdr [rad/rad, rad/(rad/s)]; T_roll_observer, T_roll_observer_washout, T_xi_d [s];",
             "# roll_model: L_beta, L_p, L_r [1/s^2, 1/s], L_da, L_dr [1/s^2] (the p-dot row of the model);",
             "# steady_aileron [rad]: the aileron's share of the wake's roll trim (the least-thrust trim).",
             "# Achieved (linear design model; the allocation on the nonlinear trim):"]
    lines += ["#   " + r.line() for r in reports]
    text = "\n".join(lines) + "\n" + yaml.safe_dump(as_data(gains), sort_keys=False, width=120)
    path = os.fspath(path)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", suffix=".yaml")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)
