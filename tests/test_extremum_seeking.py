"""The extremum-seeking loop on a plant whose answer is known (thesis §7.3, L2261-L2369).

The separations follow their commands through first-order lags of different speed (so the two
axes lag differently at the dither frequency, as the lateral and vertical formation-hold do), and
the pitch is a quadratic bowl around a known optimum. The loop must find it from each side, learn
the lags, and stop there.
"""
import dataclasses
import math
from types import SimpleNamespace

import pytest

from fflight_ros.control.extremum_seeking import (
    DecoupledDemodulator,
    ExtremumSeeker,
    PerAxisDemodulator,
    SeparationDemodulator,
    load_es,
)
from fflight_ros.models.separation import Separation

DT = 0.02
THETA_TRIM = math.radians(4.43)


def _run(optimum, start, seconds=2400.0, statuses=None, **overrides):
    """(es, last status, final (eta, zeta), lags); ``statuses`` collects each tick's EsStatus.

    The plant has no pitch zones (Table 7.1's yellow and red rows are switched off), so the loop runs at
    the gains it has near the optimum in flight: the yellow zone's, the configured ones times
    ``fine_scale`` (L2358; docs/extremum-seeking.md S1)."""
    es_p = load_es()
    near = {"gain_eta_b_per_deg_s": es_p.gain_eta_b_per_deg_s * es_p.fine_scale,
            "gain_zeta_b_per_deg_s": es_p.gain_zeta_b_per_deg_s * es_p.fine_scale}
    p = dataclasses.replace(es_p, **{"objective": "pitch", "pitch_reference": "trim", **near, **overrides})
    p = dataclasses.replace(p, zones=dataclasses.replace(p.zones, optimum_pitch_deg=0.0, gain_pitch_deg=0.0))
    trim = SimpleNamespace(theta=THETA_TRIM, delta_e=0.0, T_h=0.0)
    es = ExtremumSeeker(p, None, trim, DT)
    eta, zeta = start
    tau = (12.0, 5.0)     # lateral slower than vertical
    schedule = SimpleNamespace(xi_b=10.0, eta_b=start[0], zeta_b=start[1])
    status = None
    for _ in range(int(seconds / DT)):
        # pitch decrease grows toward the optimum: 0.6 deg per b^2 of distance
        d2 = (eta - optimum[0]) ** 2 + (zeta - optimum[1]) ** 2
        wake_deg = 0.5 - 0.6 * d2 * 10.0           # the pitch the wake saves
        if p.objective == "pitch":
            theta, wake_alpha = THETA_TRIM - math.radians(wake_deg), 0.0
        else:   # the wake's saving arrives as the lift balance's angle of attack; the pitch stays at trim
            theta, wake_alpha = THETA_TRIM, math.radians(wake_deg)
        cmd, status = es.step(Separation(10.0, eta, zeta), theta, 0.0, 0.0, schedule, wake_alpha)
        if statuses is not None:
            statuses.append(status)
        eta += DT / tau[0] * (cmd[1] - eta)
        zeta += DT / tau[1] * (cmd[2] - zeta)
    return es, status, (eta, zeta), tau


@pytest.mark.parametrize("objective", ["pitch", "wake_lift"])
@pytest.mark.parametrize("start", [(1.45, -0.4), (1.45, 0.4), (1.05, 0.3), (1.4, 0.0)])
def test_finds_an_interior_optimum_from_every_side(start, objective):
    es, status, (eta, zeta), _ = _run((1.2, 0.1), start, objective=objective)
    assert status.mode in ("coarse", "fine")
    assert abs(status.eta_hat_b - 1.2) < 0.02 and abs(status.zeta_hat_b - 0.1) < 0.02


@pytest.mark.parametrize("periods, error_deg", [(3, 5.0), (2, 5.5)])
def test_learns_each_axis_lag(periods, error_deg):
    """Each axis' lag from the last synchronisation period, against the first-order lag at the dither:
    within 5 deg over the third period; over the second (the shipped two, S2) the 12 s lag's onset
    transient (e^(-30/12) = 8 %) is still in the window, measured 5.3 deg off, asserted at 5.5 so that a
    change is noticed (the default `separation` demodulation does not use the lags, S3)."""
    es, status, _, tau = _run((1.2, 0.1), (1.4, -0.3), seconds=300.0, sync_periods=periods)
    w = 2 * math.pi / 30.0
    for got, t in zip((status.phase_eta_rad, status.phase_zeta_rad), tau):
        assert abs(got - math.atan(w * t)) < math.radians(error_deg)   # first-order lag at the dither


def test_never_commands_the_inner_wake():
    """An optimum inside eta < 1 (the wake's real one is at 0.78): the estimate dithers one amplitude
    outside the boundary, so the dithered path never crosses it, and, stopped there, is held with the
    dither off, first the start margin outside it, then (no spread in this plant) the least margin."""
    statuses = []
    es, status, (eta, _), _ = _run((0.78, 0.0), (1.3, 0.2), statuses=statuses)
    assert status.mode == "optimum_hold"          # pinned on the boundary = converged
    dithering = [s for s in statuses if s.mode in ("coarse", "fine")]
    assert min(s.eta_hat_b - s.dither_scale * es.params.amplitude_eta_b for s in dithering) >= 1.0 - 1e-12
    first = next(s for s in statuses if s.mode == "optimum_hold")
    assert first.eta_hat_b == pytest.approx(es.params.zones.no_fly_eta_b + es.params.hold_margin_start_eta_b)
    assert status.dither_scale == 0.0
    assert eta == pytest.approx(es.params.zones.no_fly_eta_b + es.params.hold_margin_min_eta_b, abs=1e-4)


@pytest.mark.parametrize("sigma_b", [0.0005, 0.004])
def test_boundary_hold_keeps_the_flown_mean_sigmas_outside(sigma_b):
    """The hold on the boundary brings the flown eta's mean to 1 + max(3 sigma, 0.005) [b], sigma its
    spread within a period, whatever offset the flown eta keeps from the command (here 0.003 b inward
    and a 12 s lag)."""
    import numpy as np

    from fflight_ros.control.extremum_seeking import BoundaryHold
    p = load_es()
    n = int(round(p.period_s / DT))
    hold = BoundaryHold(p, n)
    eta_hat = hold.start()
    eta, rng, flown = eta_hat, np.random.default_rng(1), []
    for _ in range(40 * n):
        eta += DT / 12.0 * (eta_hat - 0.003 - eta)
        sample = eta + sigma_b * rng.standard_normal()
        eta_hat = hold.step(sample, eta_hat)
        flown.append(sample)
    assert hold.sigma_b == pytest.approx(sigma_b, rel=0.05)
    target = 1.0 + max(p.hold_margin_sigmas * sigma_b, p.hold_margin_min_eta_b)
    assert np.mean(flown[-10 * n:]) == pytest.approx(target, abs=0.1 * sigma_b + 1e-4)


def test_per_axis_demodulation_leaks_between_axes():
    """A purely lateral gradient seen through unequal lags (161 and 114 deg, the formation-hold loops' at
    the 30 s dither): the thesis' per-axis demodulation (L2274) leaks it into the zeta estimate by
    sin(phi_zeta - phi_eta); the decoupled one keeps zeta's at zero."""
    w = 2 * math.pi / 30.0
    lags = [math.radians(161.0), math.radians(114.0)]
    got = {}
    for name, demodulator in (("decoupled", DecoupledDemodulator), ("per_axis", PerAxisDemodulator)):
        demod = demodulator(w, DT, lags)
        n = int(30.0 / DT)
        grads = [demod.step(math.sin(w * k * DT - lags[0]), 0.0, 0.0, w * k * DT, k, 1.0) for k in range(20 * n)]
        got[name] = [sum(g[i] for g in grads[-n:]) / n for i in range(2)]
    eta, zeta = got["decoupled"]
    assert eta == pytest.approx(0.5, rel=0.02) and abs(zeta) < 0.01
    eta, zeta = got["per_axis"]
    assert eta == pytest.approx(0.5, rel=0.02) and zeta == pytest.approx(0.5 * math.sin(lags[1] - lags[0]), abs=0.02)


def test_separation_demodulation_sees_through_the_axes_coupling():
    """Near eta = 1 a zeta command moves eta more than zeta (the wake's rolling moment changes with zeta;
    measured here 0.66 against 0.36 b per b at (1.02, -0.15)). Referenced to the flown separations the
    demodulation returns the gradient (1.4, -1.1) deg/b exactly; referenced to the commands with each
    axis' own lag (decoupled) the zeta command's effect on eta is read as a zeta gradient of the wrong sign."""
    w = 2 * math.pi / 30.0
    g = (1.4, -1.1)

    def signals(t):
        eta = 0.4 * math.sin(w * t - 2.6) + 0.6 * math.cos(w * t - 2.0)
        zeta = 0.05 * math.sin(w * t - 2.0) + 0.36 * math.cos(w * t - 2.25)
        return g[0] * eta + g[1] * zeta, eta, zeta

    p = load_es()
    n = int(round(p.period_s / DT))
    demodulators = {"separation": SeparationDemodulator(n, (p.amplitude_eta_b, p.amplitude_zeta_b)),
                    "decoupled": DecoupledDemodulator(w, DT, [2.6, 2.25])}   # each commanded axis' own lag
    got = {}
    for mode, demod in demodulators.items():
        for k in range(6 * n):
            grad = demod.step(*signals(k * DT), w * k * DT, k, 1.0)
        got[mode] = grad
    half = 0.5 * p.amplitude_eta_b, 0.5 * p.amplitude_zeta_b
    assert got["separation"] == pytest.approx((g[0] * half[0], g[1] * half[1]), rel=1e-6)
    assert got["decoupled"][1] > 0.0


def test_severe_air_is_recognised_fast_and_left_only_after_a_calm_minute():
    """control/rough_air.py (docs/extremum-seeking.md S17), on white gusts of the two aircraft (every fifth
    tick the leader's missing, as over a lossy link): moderate air (1.3 m/s, config/turbulence.yaml) is never
    severe; severe air (4.7 m/s) reaching the leader at 100 s and the follower 2.5 s later is recognised on
    the first tick the RMS over the last 2 s of the samples passed (computed here) exceeds 3 m/s, before
    the follower meets it; light air (0.06 m/s) from 200 s is called calm on the first tick the last 60 s's RMS is below
    2.5 m/s, and stays so."""
    import numpy as np

    from fflight_ros.control.extremum_seeking import load_es
    from fflight_ros.control.rough_air import SevereAirWatch
    dt = 0.02
    watch = SevereAirWatch(load_es().severe_air, dt)
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 400.0, dt)

    def level(t_meet):
        return np.where(t_meet < 100.0, 1.3, np.where(t_meet < 200.0, 4.7, 0.06))

    leader = rng.standard_normal((t.size, 3)) * level(t)[:, None]
    follower = rng.standard_normal((t.size, 3)) * level(t - 2.5)[:, None]
    linked = np.arange(t.size) % 5 != 0
    severe = np.array([watch.step([f, g] if ok else [f]) for f, g, ok in zip(follower, leader, linked)])
    squares = (follower ** 2).sum(axis=1) + linked * (leader ** 2).sum(axis=1)
    counts = 3 + 3 * linked

    def rms(window_s):
        n = int(round(window_s / dt))
        c_sq, c_n = np.concatenate([[0.0], np.cumsum(squares)]), np.concatenate([[0], np.cumsum(counts)])
        return t[n - 1:], np.sqrt((c_sq[n:] - c_sq[:-n]) / (c_n[n:] - c_n[:-n]))

    assert not severe[t < 100.0].any()
    on = t[np.flatnonzero(severe)[0]]
    off = t[np.flatnonzero(severe)[-1] + 1]
    ts, short = rms(2.0)
    assert on == ts[(ts >= 100.0) & (short > 3.0)][0] and on < 102.0
    assert severe[(t >= on) & (t < 200.0)].all()
    ts, long = rms(60.0)
    calm = ts[(ts >= 200.0) & (long < 2.5)][0]
    assert off == calm and 230.0 < off < 260.0 and not severe[t >= off].any()


def test_a_gust_is_the_inertial_velocity_minus_the_air_relative_one():
    """models.aerodynamics.gust_velocity inverts air_data: air data of (u, v, w) - gust give the gust back."""
    from fflight_ros.models.aerodynamics import air_data, gust_velocity
    u, v, w, gust = 250.0, 3.0, 12.0, (1.5, -4.0, 2.5)
    air = air_data(u - gust[0], v - gust[1], w - gust[2])
    assert gust_velocity(u, v, w, *air) == pytest.approx(gust, abs=1e-9)


def test_severe_air_pools_only_plausible_linked_gusts(models):
    """The supervisor pools the linked leader's gust with the follower's only when the frame arrived and its
    air data pass the receiver's ranges (config/link.yaml): a corrupted alpha (NaN or 1e9, models/link.py)
    is not read as a gust."""
    from fflight_ros.models.link import LinkFrame
    from fflight_ros.sim.components import RunSetup, SeparationCommander
    from fflight_ros.sim.scenario import load_scenario
    s = RunSetup(models, load_scenario("es_severe"))
    commander = SeparationCommander(s)
    leader, follower = s.initial_reports
    ok = LinkFrame(True, "none", 0, leader)
    assert len(commander._gusts(follower, ok)) == 2
    for bad in (ok._replace(received=False), ok._replace(state=leader._replace(alpha_rad=float("nan"))),
                ok._replace(state=leader._replace(alpha_rad=1.0e9)), None):
        assert len(commander._gusts(follower, bad)) == 1
