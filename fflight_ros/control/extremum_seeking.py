"""Extremum-seeking supervisor: find the minimum-pitch (minimum-thrust) separation (thesis Ch. 7).

The loop of Fig. 7.5, one piece each:

* the objective J [deg]: by default the angle of attack the wake's lift saves, from the follower's
  vertical force balance (models/lift_balance.py; docs/extremum-seeking.md S11); as in the thesis
  it can be the wake-induced pitch change delta_theta_w = Theta - Theta_z (Eq. 7.2), Theta_z the
  pitch an isolated-flight linear model predicts from the actuator commands (:class:`PitchObserver`,
  L2313-L2315);
* a slow circular dither on the separation commands, a_eta sin wt on eta and a_zeta sin(wt + pi/2)
  on zeta (L2270), added to the estimate of the optimum;
* the band-pass (3rd-order Butterworth, 0.5 w to 2 w) of the objective and of the flown separations;
* the demodulator, chosen at construction: by default against the band-passed separations
  (:class:`SeparationDemodulator`, the gradient in eta and zeta themselves, whatever the follower's
  lags and coupling between the axes), or as in the thesis each axis' dither delayed by its learned
  lag and low-passed (:class:`PerAxisDemodulator`, L2274; :class:`DecoupledDemodulator`);
* the estimate (eta_hat, zeta_hat), the gradient's integral (:class:`OptimumEstimate`);
* the logic controller, a state machine over :class:`Mode` (Table 7.1 and Fig. 7.9, the red row's
  inequality read as Theta < 3.9 deg): it engages in the green zone, learns the lags over the phase
  synchronisation, halves the gains when the mean pitch falls below 4.1 deg, stops at 3.9 deg or
  pinned on the no-fly boundary (held there by :class:`BoundaryHold`) and re-engages if the mean
  pitch rises again; it never commands the inner wake (eta < 1). A sudden rise of the objective (the
  wake has moved) or the follower drifting to the boundary steps the estimate outward and restarts
  the search with the phase synchronisation (docs/extremum-seeking.md S13). In rough air (the
  follower's vertical acceleration) the gradient is formed over three periods and the settling, the
  boundary margin, the wake-step test and the zones are scaled by the measured spread (S16).

Separations in wingspans, the objective in degrees, time in seconds.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from enum import Enum
from typing import NamedTuple

import numpy as np

from ..config import field_range, load
from ..models._jit import njit
from .blocks import DiscreteFilter, LowPass
from .rough_air import SevereAirParams

__all__ = ["Zones", "ESParams", "load_es", "PitchObserver", "EsStatus", "ExtremumSeeker", "band_pass", "eta_floor",
           "Mode", "MODES", "SeparationDemodulator", "PerAxisDemodulator", "DecoupledDemodulator",
           "OptimumEstimate", "BoundaryHold"]

#: the approach counts as settled once eta and zeta moved less than this over a dither period [b]
SETTLED_B = 0.01
#: the band noise is the least of the last this many periods' RMS (S16)
NOISE_PERIODS = 3
#: in turbulence, the zones' outward thresholds move this many standard deviations of the mean pitch (S16)
HYSTERESIS_SIGMAS = 2.0

@dataclass(frozen=True)
class Zones:
    """Table 7.1 boundaries (the red row's inequality read as Theta < 3.9 deg)."""

    no_fly_eta_b: float = field(metadata=field_range(0.0, 5.0))
    green_eta_max_b: float = field(metadata=field_range(0.0, 5.0))
    green_zeta_max_b: float = field(metadata=field_range(0.0, 5.0, lo_open=True))
    gain_pitch_deg: float = field(metadata=field_range(0.0, 10.0))
    optimum_pitch_deg: float = field(metadata=field_range(0.0, 10.0))


@dataclass(frozen=True)
class ESParams:
    """``config/extremum_seeking.yaml`` (scenarios may override any key)."""

    period_s: float = field(metadata=field_range(1.0, 600.0))
    amplitude_eta_b: float = field(metadata=field_range(0.0, 0.5))
    amplitude_zeta_b: float = field(metadata=field_range(0.0, 0.5))
    gain_eta_b_per_deg_s: float = field(metadata=field_range(0.0, 10.0))
    gain_zeta_b_per_deg_s: float = field(metadata=field_range(0.0, 10.0))
    sync_periods: int = field(metadata=field_range(2, 20))
    demodulation: str = field(metadata={"choices": ("separation", "decoupled", "per_axis")})
    objective: str = field(metadata={"choices": ("pitch", "wake_lift")})
    pitch_reference: str = field(metadata={"choices": ("isolated_model", "trim")})
    observer_washout_ratio: float = field(metadata=field_range(0.0, 1.0))
    fine_scale: float = field(metadata=field_range(0.0, 1.0, lo_open=True))
    fine_dither_scale: float = field(metadata=field_range(0.0, 1.0, lo_open=True))
    hold_margin_start_eta_b: float = field(metadata=field_range(0.0, 0.5))
    hold_margin_sigmas: float = field(metadata=field_range(0.0, 10.0))
    hold_margin_min_eta_b: float = field(metadata=field_range(0.0, 0.5))
    hold_sigma_periods: int = field(metadata=field_range(1, 1000))
    estimate_rate_max_b_s: float = field(metadata=field_range(0.0, 1.0, lo_open=True))
    reengage_margin_deg: float = field(metadata=field_range(0.0, 5.0))
    shift_rise_deg: float = field(metadata=field_range(0.0, 10.0, lo_open=True))
    shift_guard_eta_b: float = field(metadata=field_range(0.0, 0.5))
    shift_widen_eta_b: float = field(metadata=field_range(0.0, 1.0))
    turbulent_accel_m_s2: float = field(metadata=field_range(0.0, 100.0, lo_open=True))
    zones: Zones
    severe_air: SevereAirParams


def load_es(directory=None, overrides=None) -> ESParams:
    """ES parameters from ``config/extremum_seeking.yaml``."""
    return load(ESParams, "extremum_seeking.yaml", directory=directory, overrides=overrides)


class PitchObserver:
    """Open-loop isolated-flight pitch: the linear longitudinal model driven by the actuator commands.

    State [V, alpha, q, theta] deviations from the isolated trim; inputs (delta_e, T_h) commands
    minus trim, washed out (s / (s + w_wo)) so that Theta_z returns to the trim pitch in steady
    state, as L2250 says it is (docs/extremum-seeking.md S4). Returns Theta_z [rad].
    """

    def __init__(self, lin, trim, dt: float, washout_rad_s: float):
        self.trim = trim
        self.filter = [DiscreteFilter(lin.A_long, lin.B_long[:, [i]], np.eye(4)[3], 0.0, dt) for i in range(2)]
        self.washout = [LowPass(1.0 / washout_rad_s, dt) if washout_rad_s > 0 else None for _ in range(2)]
        self.u0 = (trim.delta_e, trim.T_h)

    def step(self, delta_e: float, T_h: float) -> float:
        theta = self.trim.theta
        for i, u in enumerate((delta_e, T_h)):
            du = u - self.u0[i]
            if self.washout[i] is not None:
                du -= self.washout[i].step(du)
            theta += self.filter[i].step(du)
        return theta

    def settle(self, delta_e: float, T_h: float) -> None:
        """Start the wash-outs at the current commands (no start-up step into the model)."""
        for i, u in enumerate((delta_e, T_h)):
            if self.washout[i] is not None:
                self.washout[i].value = u - self.u0[i]


class EsStatus(NamedTuple):
    """The EsStatus message's fields after the tick."""

    mode: str
    phase_eta_rad: float
    phase_zeta_rad: float
    gradient_eta: float         # (A_eta / 2) d(delta theta_w)/d(eta) [deg], A the dither amplitude in force
    gradient_zeta: float
    eta_hat_b: float
    zeta_hat_b: float
    objective_deg: float
    pitch_mean_deg: float
    dither_scale: float
    gain_scale: float


def eta_floor(params: ESParams, dither_scale: float = 1.0) -> float:
    """Lowest estimate [b] with the dither at ``dither_scale``: the no-fly boundary plus the dither,
    so the dithered path stays outside eta < 1 (a dither clipped at the boundary makes the follower
    dip below it; docs/extremum-seeking.md S9)."""
    return params.zones.no_fly_eta_b + dither_scale * params.amplitude_eta_b


def _butter_ss(order: int, band, btype: str):
    from scipy.signal import (
        butter,  # here, not at the top: nodes without ES start faster
        tf2ss,
    )
    b, a = butter(order, band, btype=btype, analog=True)
    return tf2ss(b, a)


def band_pass(period_s: float, dt: float) -> DiscreteFilter:
    """The objective's and the separations' band-pass: 3rd-order Butterworth from 0.5 w to 2 w,
    w = 2 pi / period_s [rad/s], discretised for the tick dt [s]."""
    w = 2.0 * math.pi / period_s
    return DiscreteFilter(*_butter_ss(3, [0.5 * w, 2.0 * w], "bandpass"), dt)


@njit
def _slide(prod, total, i, *row):
    """Put ``row`` into the ring ``prod`` at ``i`` and update its running sum ``total`` (both in
    place); returns the sum's items."""
    for j in range(len(row)):
        total[j] += row[j] - prod[i, j]
        prod[i, j] = row[j]
    return total[0], total[1], total[2], total[3], total[4], total[5]


class _PeriodMean:
    """Mean of the last ``n`` samples (fewer at the start), a ring and its running sum."""

    __slots__ = ("ring", "sum")

    def __init__(self, n: int):
        self.ring = deque(maxlen=n)
        self.sum = 0.0

    def step(self, x: float) -> float:
        if len(self.ring) == self.ring.maxlen:
            self.sum -= self.ring[0]
        self.ring.append(x)
        self.sum += x
        return self.sum / len(self.ring)


class BoundaryHold:
    """An optimum held on the no-fly boundary, dither off (S9): first at 1 + ``hold_margin_start_eta_b``,
    then, once per dither period, the command moved half the way that brings the flown eta's period
    mean to 1 + max(``hold_margin_sigmas`` sigma, ``hold_margin_min_eta_b``) [b]. sigma is the flown
    eta's standard deviation within a period, pooled over the last ``hold_sigma_periods`` periods after
    the first (the dither's decay): the slow settling the hold itself corrects is not spread, and the
    steps of the hold's first periods are forgotten."""

    __slots__ = ("params", "n", "k", "variances", "means", "s1", "s2", "total", "first_margin_b")

    def __init__(self, params: ESParams, n_period: int):
        self.params, self.n = params, n_period
        #: count the spread between the periods' means too (in turbulence, S16): the slow wander there
        #: is the follower's, not the hold's settling
        self.total = False
        self.first_margin_b = 0.0     # in turbulence: the margin the hold starts at [b]
        self.start()

    def start(self) -> float:
        """Reset the statistics; the estimate [b] to hold first."""
        self.k = 0
        self.s1 = self.s2 = 0.0
        self.variances = deque(maxlen=self.params.hold_sigma_periods)
        self.means = deque(maxlen=self.params.hold_sigma_periods)
        return self.params.zones.no_fly_eta_b + self.params.hold_margin_start_eta_b

    @property
    def sigma_b(self) -> float:
        if not self.variances:
            return 0.0
        between = float(np.var(self.means)) if self.total else 0.0
        return math.sqrt(sum(self.variances) / len(self.variances) + between)

    def margin_b(self) -> float:
        """The margin the flown eta is brought to [b]."""
        margin = max(self.params.hold_margin_sigmas * self.sigma_b, self.params.hold_margin_min_eta_b)
        if self.total and len(self.variances) < self.params.hold_sigma_periods:
            return max(margin, self.first_margin_b)     # in turbulence: a spread of a few periods says little
        return margin

    def step(self, eta: float, eta_hat: float) -> float:
        """The held estimate [b] after this tick's flown ``eta`` [b]."""
        self.k += 1
        if self.k <= self.n:
            return eta_hat
        d = eta - eta_hat                # about the command: sums of small numbers keep their digits
        self.s1 += d
        self.s2 += d * d
        if self.k % self.n:
            return eta_hat
        mean = self.s1 / self.n
        self.variances.append(max(self.s2 / self.n - mean * mean, 0.0))
        self.means.append(eta_hat + mean)
        self.s1 = self.s2 = 0.0
        z = self.params.zones
        target = z.no_fly_eta_b + self.margin_b()
        return min(max(eta_hat + 0.5 * (target - (eta_hat + mean)), z.no_fly_eta_b), z.green_eta_max_b)


class Mode(Enum):
    """The supervisor's modes: Table 7.1's zones as the states of its logic controller (Fig. 7.9).

    The value is the EsStatus message's ``mode`` string.
    """

    DISENGAGED = "disengaged"       # the scenario runs no ES (sim/components.SeparationCommander)
    APPROACH = "approach"           # flying the schedule until settled in the green zone
    PHASE_SYNC = "phase_sync"       # dither on, estimate still: learning each axis' lag (L2309-L2311)
    COARSE = "coarse"               # green zone: full gains and amplitudes
    FINE = "fine"                   # yellow zone (mean pitch below 4.1 deg): gains scaled (L2358)
    OPTIMUM_HOLD = "optimum_hold"   # red zone (below 3.9 deg) or stopped on the boundary: dither off
    LINK_LOST = "link_lost"         # stopped by the supervisor above while the air-to-air link is lost
    SEVERE_AIR = "severe_air"       # stopped by the supervisor above in severe turbulence (control/rough_air.py)


#: the modes' message strings, in the order plots stack them
MODES = tuple(m.value for m in Mode)
#: the modes in which the gradient is demodulated (the estimate moves in the seeking ones only)
SEEKING = frozenset({Mode.COARSE, Mode.FINE})
DEMODULATING = SEEKING | {Mode.PHASE_SYNC}
#: the modes in which a jump of the objective or the follower inside the boundary restarts the search
WATCHED = SEEKING | {Mode.OPTIMUM_HOLD}


class SeparationDemodulator:
    """Gradient in the flown separations (docs/extremum-seeking.md S3, the default).

    Over the last dither period, the quadrature components at the dither frequency of the band-passed
    objective (y ~ a sin wt + b cos wt) and of both band-passed separations give two real equations
    J = g_eta eta + g_zeta zeta for the gradient in the separations the follower actually flies: no
    lag enters, nor the follower's coupling between the axes (near eta = 1 a zeta command moves eta
    more than zeta). A one-period mean, a ring of products and its running sum, forms the components:
    it is free of the 2w ripple a low-pass leaves, which the ratio of two estimates would amplify.
    """

    def __init__(self, n_period: int, amplitudes_b: tuple[float, float]):
        self.n = n_period
        self.amplitudes_b = amplitudes_b
        self._prod = np.zeros((n_period, 6))
        self._sum = np.zeros(6)

    def restart(self) -> None:
        """Forget the window (its products are from before a stop or a wake shift)."""
        self._prod[:] = 0.0
        self._sum[:] = 0.0

    def step(self, y: float, y_eta: float, y_zeta: float, wt: float, k: int, dither_scale: float):
        """(A_eta g_eta / 2, A_zeta g_zeta / 2) [deg] at tick ``k``, dither phase ``wt`` [rad]; A the
        dither command amplitudes in force (``dither_scale`` times the configured ones)."""
        s, c = math.sin(wt), math.cos(wt)
        a, b, es, ec, zs, zc = _slide(self._prod, self._sum, k % self.n,
                                      y * s, y * c, y_eta * s, y_eta * c, y_zeta * s, y_zeta * c)
        det = es * zc - zs * ec
        norm = math.hypot(es, ec) * math.hypot(zs, zc)
        if norm < 1e-300:
            return (0.0, 0.0)
        # separations moving nearly in phase leave the axes indistinguishable: bound the gain
        det = math.copysign(max(abs(det), 0.2 * norm), det)
        g = ((a * zc - b * zs) / det, (es * b - ec * a) / det)      # [deg / b]
        half = 0.5 * dither_scale
        return (g[0] * half * self.amplitudes_b[0], g[1] * half * self.amplitudes_b[1])


class _LagDemodulator:
    """A demodulation referenced to the dither commands, each axis delayed by its learned lag
    ``phase`` (a list the phase synchronisation writes [rad]), low-passed (3rd-order Butterworth at w)."""

    def __init__(self, w: float, dt: float, phase: list):
        lpf = _butter_ss(3, w, "lowpass")
        self.lpf = (DiscreteFilter(*lpf, dt), DiscreteFilter(*lpf, dt))
        self.phase = phase

    def restart(self) -> None:
        """The low-passes forget by themselves."""


class PerAxisDemodulator(_LagDemodulator):
    """The thesis' demodulation (L2274): each axis multiplies by its own dither delayed by its lag.
    The other axis leaks in as sin(phi_zeta - phi_eta), which does not vanish when the lateral and
    vertical loops lag differently at the one dither frequency."""

    def step(self, y: float, y_eta: float, y_zeta: float, wt: float, k: int, dither_scale: float):
        """Gradient estimates (A_eta g_eta / 2, A_zeta g_zeta / 2) [deg] from the band-passed objective ``y``."""
        m = (math.sin(wt - self.phase[0]), math.cos(wt - self.phase[1]))
        return (self.lpf[0].step(y * m[0]), self.lpf[1].step(y * m[1]))


class DecoupledDemodulator(_LagDemodulator):
    """The command-referenced demodulation with the cross-talk of the two lags solved: each estimate
    carries only its own commanded axis."""

    def step(self, y: float, y_eta: float, y_zeta: float, wt: float, k: int, dither_scale: float):
        """Gradient estimates (A_eta g_eta / 2, A_zeta g_zeta / 2) [deg] from the band-passed objective ``y``."""
        a = self.lpf[0].step(y * math.sin(wt))
        b = self.lpf[1].step(y * math.cos(wt))
        pe, pz = self.phase
        # a = G_eta cos(pe) + G_zeta sin(pz);  b = -G_eta sin(pe) + G_zeta cos(pz)   (times 1/2)
        det = math.cos(pe - pz)
        # lags near 90 deg apart leave the axes indistinguishable: bound the inversion's gain
        det = math.copysign(max(abs(det), 0.2), det)
        return ((a * math.cos(pz) - b * math.sin(pz)) / det, (a * math.sin(pe) + b * math.cos(pe)) / det)


class OptimumEstimate:
    """The estimated optimum (eta, zeta) [b]: the gradient's integral (L2274), at most
    ``estimate_rate_max_b_s`` fast, kept in the green box and out of the inner wake."""

    __slots__ = ("params", "dt", "eta", "zeta")

    def __init__(self, params: ESParams, dt: float):
        self.params, self.dt = params, dt
        self.eta = self.zeta = 0.0

    def start(self, eta: float, zeta: float) -> None:
        """Start at the flown separation, clipped to the green box."""
        z = self.params.zones
        self.eta = min(max(eta, z.no_fly_eta_b), z.green_eta_max_b)
        self.zeta = min(max(zeta, -z.green_zeta_max_b), z.green_zeta_max_b)

    def integrate(self, grad, gain_scale: float, eta_min_b: float) -> None:
        """One tick down the gradient ``grad`` [deg] with the gains times ``gain_scale``; never below
        ``eta_min_b`` (the boundary plus the dither in force)."""
        p, z = self.params, self.params.zones
        # the estimate moves slowly (ES is the slowest of the three time scales, L2213); the bound
        # keeps a gust-driven spike of the objective from throwing the follower about
        r = p.estimate_rate_max_b_s * self.dt
        self.eta -= min(max(gain_scale * p.gain_eta_b_per_deg_s * grad[0] * self.dt, -r), r)
        self.zeta -= min(max(gain_scale * p.gain_zeta_b_per_deg_s * grad[1] * self.dt, -r), r)
        self.eta = min(max(self.eta, eta_min_b), z.green_eta_max_b)
        self.zeta = min(max(self.zeta, -z.green_zeta_max_b), z.green_zeta_max_b)


#: the demodulators referenced to the dither commands, by ``demodulation``
_LAG_DEMODULATORS = {"per_axis": PerAxisDemodulator, "decoupled": DecoupledDemodulator}


class ExtremumSeeker:
    """The ES loop of Fig. 7.5 and its logic controller (Table 7.1); ``step`` once per tick.

    Parameters
    ----------
    params : ESParams; lin : LinearModel of the isolated trim (the pitch observer's); trim : TrimResult
    dt : tick [s]
    """

    def __init__(self, params: ESParams, lin, trim, dt: float):
        p = self.params = params
        self.dt = dt
        self.w = 2.0 * math.pi / p.period_s
        self.n_period = n = int(round(p.period_s / dt))
        self.bpf_J, self.bpf_eta, self.bpf_zeta = (band_pass(p.period_s, dt) for _ in range(3))
        self.phase = [0.0, 0.0]
        if p.demodulation == "separation":
            self.demodulator = SeparationDemodulator(n, (p.amplitude_eta_b, p.amplitude_zeta_b))
        else:
            self.demodulator = _LAG_DEMODULATORS[p.demodulation](self.w, dt, self.phase)
        self.estimate = OptimumEstimate(p, dt)
        self.hold = BoundaryHold(p, n)
        self.observer = PitchObserver(lin, trim, dt, p.observer_washout_ratio * self.w) \
            if p.objective == "pitch" and p.pitch_reference == "isolated_model" else None
        self.theta_trim = trim.theta
        #: (dither scale, gain scale) in each mode; none in the others
        self._scales = {Mode.COARSE: (1.0, 1.0), Mode.FINE: (p.fine_dither_scale, p.fine_scale),
                        Mode.PHASE_SYNC: (1.0, 0.0)}
        self.mode = Mode.APPROACH
        self.dither_scale = self.gain_scale = 0.0
        self.grad = (0.0, 0.0)
        self.k_act = 0          # the tick the ES engaged (the dither's time origin)
        self._k = 0
        self._pitch = _PeriodMean(n)
        self._objective_mean = _PeriodMean(n)
        self._objective_square = _PeriodMean(n)
        #: the band-passed (eta, zeta)'s sums of squares over the current period, and their RMS over each of
        #: the last NOISE_PERIODS whole periods: the noise floor at the dither
        self._band_power = [0.0, 0.0]
        self._band_rms_periods: deque = deque(maxlen=NOISE_PERIODS)
        #: the flown eta's variance within each of the last NOISE_PERIODS periods [b^2], and the one-period
        #: mean pitch at each of their ends [deg]
        self._eta_variances: deque = deque(maxlen=NOISE_PERIODS)
        self._pitch_means: deque = deque(maxlen=NOISE_PERIODS)
        #: the follower's vertical acceleration and its square, period means over the approach: how rough the air is
        self._accel = (_PeriodMean(n), _PeriodMean(n))
        self.turbulent = False           # the air was rough when the search engaged (S16)
        self._track = np.zeros((2, n))   # last period's (eta, zeta), a ring (rows: fast reductions)
        self._n_track = 0
        self._sync: list = []            # the phase synchronisation's (t', y_J, y_eta, y_zeta)
        self._held_ticks = 0             # ticks a zone condition has held
        self._pinned = 0                 # ticks the estimate has been pinned on the boundary
        self._pin_zeta = 0.0
        self._fresh_from = 0             # tick from which the window holds only the current search
        self._boundary_hold = False
        self._pitch_hold = 0.0           # the mean pitch the search stopped at [deg]

    # ------------------------------------------------------------------ the tick (Fig. 7.5)
    def step(self, sep, theta: float, command_e: float, command_T: float, schedule, wake_alpha: float = 0.0,
             down_accel: float = 0.0):
        """Separation command (xi, eta, zeta) [b] and EsStatus for this tick.

        sep : the true separation (xi, eta, zeta) [b]; theta : measured pitch [rad];
        command_e, command_T : the follower's last actuator commands (observer);
        schedule : the scenario's separation command (used until ES engages, and for xi);
        wake_alpha : the angle of attack the wake's lift saves [rad] (models.lift_balance; the
        objective when ``objective`` is ``wake_lift``).
        down_accel : the follower's measured vertical acceleration [m/s^2]: its spread says how rough the air is.
        """
        self._k += 1
        J = self._objective(theta, command_e, command_T, wake_alpha)
        mean = math.degrees(self._pitch.step(theta))
        J_mean = self._objective_mean.step(J)
        J_square = self._objective_square.step(J * J) if self.turbulent else 0.0
        self._track[:, self._n_track % self.n_period] = (sep.eta, sep.zeta)
        self._n_track += 1
        if self.mode is Mode.APPROACH:
            rough = self._rough(down_accel)
            band = self._band_rms()
            if self._settled_in_green(sep, band, rough):
                self._engage(sep, J, band, rough)
        tp = (self._k - self.k_act) * self.dt
        y_J = self.bpf_J.step(J)
        y_eta, y_zeta = self.bpf_eta.step(sep.eta), self.bpf_zeta.step(sep.zeta)
        power = self._band_power
        power[0] += y_eta * y_eta
        power[1] += y_zeta * y_zeta
        if self._k % self.n_period == 0:
            self._end_period(mean)
        if self.mode is Mode.PHASE_SYNC:
            self._synchronise(tp, y_J, y_eta, y_zeta)
        elif self.mode in SEEKING:
            self._zone_transitions(mean)
        # after this tick's transitions: a moved wake or the follower inside the boundary widens
        # and re-learns (S13); else a stopped search may re-engage
        if self.mode in WATCHED and self._wake_moved(J, J_mean, J_square, sep.eta):
            self._widen(sep.eta)
        elif self.mode is Mode.OPTIMUM_HOLD:
            self._hold_step(sep.eta, mean)
        if self.mode in DEMODULATING:
            self.grad = self.demodulator.step(y_J, y_eta, y_zeta, self.w * tp, self._k, self.dither_scale)
            if self.gain_scale > 0.0:
                self.estimate.integrate(self.grad, self.gain_scale, self._eta_floor())
        return self._command(schedule, tp), self._status(J, mean)

    # ------------------------------------------------------------------ the loop's pieces
    def _objective(self, theta: float, command_e: float, command_T: float, wake_alpha: float) -> float:
        """J [deg]: minus the angle of attack the wake's lift saves (S11), or Eq. 7.2's
        delta theta_w = Theta - Theta_z."""
        if self.params.objective == "wake_lift":
            return -math.degrees(wake_alpha)
        theta_z = self.observer.step(command_e, command_T) if self.observer else self.theta_trim
        return math.degrees(theta - theta_z)

    def _command(self, schedule, tp: float) -> tuple[float, float, float]:
        """The schedule until engaged; then the estimate plus the circular dither (L2270), never
        commanding the inner wake."""
        if self.mode is Mode.APPROACH:
            return (schedule.xi_b, schedule.eta_b, schedule.zeta_b)
        p = self.params
        d_eta = self.dither_scale * p.amplitude_eta_b * math.sin(self.w * tp)
        d_zeta = self.dither_scale * p.amplitude_zeta_b * math.cos(self.w * tp)
        return (schedule.xi_b, max(self.estimate.eta + d_eta, p.zones.no_fly_eta_b), self.estimate.zeta + d_zeta)

    def _status(self, J: float, mean: float) -> EsStatus:
        return EsStatus(self.mode.value, self.phase[0], self.phase[1], self.grad[0], self.grad[1],
                        self.estimate.eta, self.estimate.zeta, J, mean, self.dither_scale, self.gain_scale)

    def _eta_floor(self) -> float:
        return eta_floor(self.params, self.dither_scale) + self._noise_margin_b()

    def _noise_margin_b(self) -> float:
        """In turbulence the dithered path and the hold's start keep ``hold_margin_sigmas`` of the flown
        eta's spread further out: its standard deviation within a period (the dither's motion included),
        pooled over the last NOISE_PERIODS (S16); in calmer air nothing."""
        if not self.turbulent or not self._eta_variances:
            return 0.0
        return self.params.hold_margin_sigmas * math.sqrt(sum(self._eta_variances) / len(self._eta_variances))

    def _rough(self, down_accel: float) -> bool:
        """The vertical acceleration's [m/s^2] standard deviation over the last period above
        ``turbulent_accel_m_s2``: the air is rough (S16)."""
        a_mean = self._accel[0].step(down_accel)
        variance = self._accel[1].step(down_accel * down_accel) - a_mean * a_mean
        return variance > self.params.turbulent_accel_m_s2 ** 2

    def _end_period(self, mean: float) -> None:
        """Once a dither period: the period's band RMS, the flown eta's variance, the mean pitch [deg]."""
        self._band_rms_periods.append(tuple(math.sqrt(x / self.n_period) for x in self._band_power))
        self._band_power[:] = (0.0, 0.0)
        self._eta_variances.append(float(self._track[0].var()))
        self._pitch_means.append(mean)

    def _band_rms(self):
        """The band noise (eta, zeta) [b]: the least RMS of the band-passed separations over each of the
        last NOISE_PERIODS periods, so that a one-off transient (the approach's) is not counted as noise;
        None until that many periods have passed."""
        if len(self._band_rms_periods) < NOISE_PERIODS:
            return None
        return tuple(min(v) for v in zip(*self._band_rms_periods))

    # ------------------------------------------------------------------ the logic controller (Table 7.1)
    def _enter(self, mode: Mode) -> None:
        # an optimum on the no-fly boundary: without the dither it is held at a margin the flown eta's
        # spread sets, not one dither amplitude out (S9)
        self._boundary_hold = mode is Mode.OPTIMUM_HOLD and self.estimate.eta <= self._eta_floor() + 1e-9
        if self._boundary_hold:
            self.hold.first_margin_b = max(self.params.hold_margin_start_eta_b, self._noise_margin_b())
            self.estimate.eta = max(self.hold.start(), self.params.zones.no_fly_eta_b + self.hold.first_margin_b)
        self.mode = mode
        self._held_ticks = 0
        self._pinned = 0        # a new mode's boundary stop needs a full pinned period of its own
        self.dither_scale, self.gain_scale = self._scales.get(mode, (0, 0))

    def _stop(self, mean: float) -> None:
        """The optimum is reached: hold the estimate, remembering the mean pitch [deg] it stopped at."""
        self._enter(Mode.OPTIMUM_HOLD)
        self._pitch_hold = mean

    def _held(self, condition: bool) -> bool:
        """True once ``condition`` has held for a full dither period (soft boundaries, L2341)."""
        self._held_ticks = self._held_ticks + 1 if condition else 0
        return self._held_ticks >= self.n_period

    def _settled_in_green(self, sep, band, rough: bool) -> bool:
        """In the green zone and the approach settled, so the phase synchronisation sees the dither and
        not the approach transient: moved < 0.01 b over a period, or in ``rough`` air (the vertical
        acceleration's spread above ``turbulent_accel_m_s2``) the two half-periods' means within 0.01 b
        plus twice the band noise ``band`` (S16)."""
        z = self.params.zones
        green = z.no_fly_eta_b < sep.eta < z.green_eta_max_b and abs(sep.zeta) < z.green_zeta_max_b
        if not green or self._n_track < self.n_period:
            return False
        if np.all(np.ptp(self._track, axis=1) < SETTLED_B):
            return True
        if not rough or band is None:
            return False
        ring = np.roll(self._track, -(self._n_track % self.n_period), axis=1)   # oldest first
        half = self.n_period // 2
        drift = np.abs(ring[:, half:].mean(axis=1) - ring[:, :half].mean(axis=1))
        return bool(np.all(drift < SETTLED_B + 2.0 * np.array(band)))

    def _engage(self, sep, J: float, band, rough: bool) -> None:
        """Approach -> phase synchronisation: the estimate starts where the follower flies; in ``rough`` air
        (with a band noise ``band`` (eta, zeta) [b] measured) the search runs as in turbulence (S16)."""
        self.turbulent = self.hold.total = rough and band is not None
        if self.turbulent and isinstance(self.demodulator, SeparationDemodulator):
            # a gradient over NOISE_PERIODS periods: the noise averages down (S16)
            self.demodulator = SeparationDemodulator(NOISE_PERIODS * self.n_period, self.demodulator.amplitudes_b)
        self.estimate.start(sep.eta, sep.zeta)
        self.k_act = self._k
        for f, u in ((self.bpf_J, J), (self.bpf_eta, sep.eta), (self.bpf_zeta, sep.zeta)):
            f.settle(u)
        self._enter(Mode.PHASE_SYNC)

    def _synchronise(self, tp: float, y_J: float, y_eta: float, y_zeta: float) -> None:
        """Collect the band-passed signals; after ``sync_periods`` periods learn the lags and seek."""
        self._sync.append((tp, y_J, y_eta, y_zeta))
        if len(self._sync) >= self.params.sync_periods * self.n_period:
            self._learn_phases()
            self._enter(Mode.COARSE)

    def _zone_transitions(self, mean: float) -> None:
        """Coarse and fine: a stop pinned on the boundary, or the mean pitch [deg] crossing Table 7.1's
        4.1 deg (gains scaled) and 3.9 deg (stop) for a full period."""
        z = self.params.zones
        if self._pinned_on_boundary():
            self._stop(mean)
        elif self.mode is Mode.COARSE and self._held(mean < z.gain_pitch_deg):
            self._enter(Mode.FINE)
        elif self.mode is Mode.FINE:
            if mean > z.gain_pitch_deg + self._pitch_hysteresis_deg():
                if self._held(True):
                    self._enter(Mode.COARSE)
            elif self._held(mean < z.optimum_pitch_deg - self._pitch_hysteresis_deg()):
                self._stop(mean)

    def _pinned_on_boundary(self) -> bool:
        """The optimum inside eta >= 1 sits on the no-fly boundary: an estimate pinned there for a full
        period, the gradient still pointing inward and zeta (the coordinate still free) no longer
        moving, is converged as surely as the 3.9 deg margin (S9)."""
        pinned = (self.estimate.eta <= self._eta_floor() + 1e-9 and self.grad[0] > 0.0
                  and self._k >= self._fresh_from)
        self._pinned = self._pinned + 1 if pinned else 0
        if self._pinned == 1:
            self._pin_zeta = self.estimate.zeta
        if self._pinned >= self.n_period and abs(self.estimate.zeta - self._pin_zeta) >= SETTLED_B:
            self._pinned = 0        # zeta still on its way: a new window
        return self._pinned >= self.n_period

    def _wake_moved(self, J: float, J_mean: float, J_square: float, eta: float) -> bool:
        """The objective jumped above its period mean (the wake has moved), or the follower is inside
        the no-fly boundary's guard (S13). In turbulence the jump must also clear ``hold_margin_sigmas``
        of the objective's spread over the period (mean square ``J_square``; S16)."""
        p = self.params
        spread = math.sqrt(max(J_square - J_mean * J_mean, 0.0)) if self.turbulent else 0.0
        rise = p.shift_rise_deg + p.hold_margin_sigmas * spread
        return J > J_mean + rise or eta < p.zones.no_fly_eta_b + p.shift_guard_eta_b

    def _widen(self, eta: float) -> None:
        """Step the estimate outward of the larger of itself and the flown ``eta`` [b], then learn the
        phases in the new wake before seeking again."""
        z = self.params.zones
        self.estimate.eta = min(max(self.estimate.eta, eta) + self.params.shift_widen_eta_b, z.green_eta_max_b)
        self._sync = []
        self._restart_window()
        self._enter(Mode.PHASE_SYNC)

    def _hold_step(self, eta: float, mean: float) -> None:
        """Optimum hold: keep a boundary stop at its margin; re-engage if the mean pitch [deg] rises
        past 3.9 deg and past where it settled (S8)."""
        z = self.params.zones
        if self._boundary_hold:
            self.estimate.eta = self.hold.step(eta, self.estimate.eta)
        rise = max(z.optimum_pitch_deg, self._pitch_hold + self.params.reengage_margin_deg)
        rise += self._pitch_hysteresis_deg()
        if self._held(mean > rise):
            self._enter(Mode.FINE if mean < z.gain_pitch_deg else Mode.COARSE)
            # the window's products are from before the stop (and before whatever moved the wake) (S12)
            self._restart_window()

    def _pitch_hysteresis_deg(self) -> float:
        """In turbulence the mean pitch's wanderings must not flip the zones: a return to the green zone
        or a re-engagement needs HYSTERESIS_SIGMAS standard deviations of the one-period mean pitch over
        the last NOISE_PERIODS periods more, the stop on the 3.9 deg margin as many less (S16); in calmer
        air nothing."""
        if not self.turbulent or len(self._pitch_means) < 2:
            return 0.0
        return HYSTERESIS_SIGMAS * float(np.std(self._pitch_means))

    def _restart_window(self) -> None:
        """Start the demodulation afresh; a stop on the boundary waits until its window is full (S12)."""
        self.demodulator.restart()
        self._fresh_from = self._k + self.n_period

    def _learn_phases(self) -> None:
        """Each axis' lag from the last period of the synchronisation: the signed quadrature of its
        band-passed separation against its own dither (S2; Eq. 7.3's arccos cannot tell lead from lag)."""
        rows = np.array(self._sync[-self.n_period:])   # columns: t', y_J, y_eta, y_zeta
        arg = self.w * rows[:, 0]
        s, c = np.sin(arg), np.cos(arg)
        # each axis' dither and its quadrature: eta's sin wt, zeta's cos wt = sin(wt + pi/2)
        for i, (y, dither, quadrature) in enumerate(((rows[:, 2], s, c), (rows[:, 3], c, -s))):
            I, Q = float(y @ dither), float(y @ quadrature)
            self.phase[i] = math.atan2(-Q, I)
