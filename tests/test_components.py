"""Engines, actuators, dynamics and separation components."""
import math

import numpy as np
import pytest

from fflight_ros.models.actuators import Actuator
from fflight_ros.models.aircraft import Aircraft, Commands, State
from fflight_ros.models.dynamics import NO_GUST, NO_WAKE_VECTOR, derivatives
from fflight_ros.models.engine import Engine, EngineSet
from fflight_ros.models.separation import course, effective, ned_velocity, separation, state_course, time_separation
from fflight_ros.models.thrust import combine, distribute, thrust_gains


def test_engine_step_response(models):
    dt = 0.02
    eng = Engine(models.engine, dt, 44e3)
    T = [eng.step(40e3) for _ in range(int(60 / dt))]
    assert T[-1] == pytest.approx(40e3, rel=1e-4)
    # the set-point controller and the gain schedule settle the fuel flow on the map at that thrust
    assert eng.fuel_flow == pytest.approx(models.engine.fuel_flow_ss(40e3), rel=1e-4)
    slew = models.engine.thrust_slew_kN_s * 1e3 * dt
    assert max(abs(b - a) for a, b in zip([44e3] + T, T)) <= slew + 1e-9
    eng = Engine(models.engine, dt, 44e3)
    assert all(eng.step(44e3) == pytest.approx(44e3, rel=1e-12) for _ in range(100))  # steady at trim


def test_engine_saturates_command(models):
    eng = Engine(models.engine, 0.02, 44e3)
    for _ in range(5000):
        eng.step(1e9)
    assert eng.thrust == pytest.approx(models.engine.thrust_max_kN * 1e3, rel=1e-3)
    assert eng.fuel_flow <= models.engine.fuel_flow_max_kg_s


def test_engine_set_differential(models):
    es = EngineSet(models.engine, 0.02, 176e3, 20e3)
    assert es.output == pytest.approx((176e3, 20e3))
    assert es.fuel_flow == pytest.approx(2 * models.engine.fuel_flow_ss(39e3) + 2 * models.engine.fuel_flow_ss(49e3))
    assert combine(distribute(100.0, 10.0)) == pytest.approx((100.0, 10.0))


def test_actuator_limits(models):
    a = Actuator(models.airframe.actuators.aileron, lag_enabled=False)
    pos = [a.step(math.radians(50), 0.02) for _ in range(100)]
    assert max(pos) == pytest.approx(math.radians(20))
    assert pos[0] == pytest.approx(math.radians(40) * 0.02)  # 40 deg/s rate limit


def test_thrust_gains_match_table_a2(models):
    g = thrust_gains(models.airframe.engines)
    # the C1 load set (docs/model-choices.md) evaluated from Table A.2 outside this code
    assert g.M_Th == pytest.approx(2.3605, abs=1e-4)
    assert g.L_dT == pytest.approx(-16.496, abs=1e-3)
    assert g.N_dT == pytest.approx(-16.396, abs=1e-3)


def test_alpha_dot_solution_is_consistent(models, leader):
    """alpha-dot returned equals (U Wdot - W Udot)/(U^2 + W^2) of the derivative it returns."""
    x = np.array(leader.state())
    x[2] += 3.0
    x[4] = 0.01
    xdot, adot = derivatives(models.plant.c, x, np.array(leader.controls), NO_GUST, NO_WAKE_VECTOR)
    U, W = x[0], x[2]
    assert adot == pytest.approx((U * xdot[2] - W * xdot[0]) / (U * U + W * W), rel=1e-12)


def test_trimmed_leader_holds_cruise(models, leader):
    ac = Aircraft(models.plant, models.airframe, models.engine, leader, 0.02)
    for _ in range(3000):  # 60 s
        x = ac.step(Commands(*leader.controls))
    assert abs(x[11]) < 0.05 and abs(x[0] - leader.state()[0]) < 1e-3


def test_separation_signs():
    # leader north-bound at origin; follower 10 b behind, 1 b to starboard, 0.5 b below
    b = 59.7
    s = separation((0, 0, 0), 0.0, (-10 * b, 1 * b, 0.5 * b), b)
    assert s == pytest.approx((10.0, 1.0, 0.5))
    s = separation((0, 0, 0), math.pi / 2, (0.0, -10 * b, 0.0), b)  # leader east-bound
    assert s == pytest.approx((10.0, 0.0, 0.0))
    e = effective(s, 1.0, -2.0, 236.0)
    assert e.eta == pytest.approx(-10.0 / 236.0) and e.zeta == pytest.approx(20.0 / 236.0)
    assert time_separation(10.0, b, 236.0) == pytest.approx(2.530, abs=1e-3)


def test_course_and_velocity_over_the_ground(models, leader):
    """Eq. 3.14's Psi* (L798): heading plus the sideslip of the velocity states, the ground course.

    Level (phi = 0, theta = alpha) it is exactly Psi + beta; it is the angle of the NED velocity
    in general, and `ned_velocity` is the dynamics' position derivative; and a lateral gust, which
    changes the air-relative sideslip only, leaves it alone.
    """
    a, b_ = math.radians(4.4), math.radians(1.2)
    V, psi = 250.0, 0.3
    u, v, w = V * math.cos(a) * math.cos(b_), V * math.sin(b_), V * math.sin(a) * math.cos(b_)
    assert course(u, v, w, 0.0, a, psi) == pytest.approx(psi + b_, abs=1e-12)
    x = np.array(leader.state())
    x[0:3] = (u, v, w)
    x[6:9] = (math.radians(7.0), math.radians(2.0), psi)
    xdot, _ = derivatives(models.plant.c, x, np.array(leader.controls), NO_GUST, NO_WAKE_VECTOR)
    assert course(*x[0:3], *x[6:9]) == pytest.approx(math.atan2(xdot[10], xdot[9]), abs=1e-12)
    assert ned_velocity(*x[0:3], *x[6:9]) == pytest.approx(tuple(xdot[9:12]), abs=1e-9)
    ac = Aircraft(models.plant, models.airframe, models.engine, leader, 0.02)
    still, gusty = ac.measure(), ac.measure(np.array([0.0, 2.0, 0.0, 0.0, 0.0, 0.0]))
    assert gusty.beta_rad != pytest.approx(still.beta_rad, abs=1e-3)
    assert state_course(gusty) == state_course(still)


def test_zoh_is_cont2discrete_bit_for_bit():
    """models.discrete.zoh gives scipy.signal.cont2discrete(method="zoh")'s (Ad, Bd) exactly."""
    from scipy.signal import cont2discrete

    from fflight_ros.models.discrete import zoh
    rng = np.random.default_rng(7)
    for n, m in ((2, 1), (4, 1), (6, 1), (3, 2)):
        for _ in range(20):
            A, B = rng.normal(size=(n, n)), rng.normal(size=(n, m))
            Ad, Bd, *_ = cont2discrete((A, B, np.eye(n), np.zeros((n, m))), 0.02, method="zoh")
            ad, bd = zoh(A, B, 0.02)
            assert np.array_equal(ad, Ad) and np.array_equal(bd, Bd)


def test_nodes_without_filters_do_not_import_scipy_signal():
    """The leader's, the follower's, formation-hold's, the complementary filter's and the link's
    components are built without scipy.signal, whose import costs every such node process 0.5 s
    of CPU at start (docs/speed.md)."""
    import subprocess
    import sys
    code = ("import sys, numpy as np\n"
            "from fflight_ros.sim.setup import Models\n"
            "from fflight_ros.sim import components as C\n"
            "m = Models()\n"
            "s = C.RunSetup(m, m.config.scenario('es_nominal'))\n"
            "C.LeaderWithAutopilot(s).report(0, np.zeros(6))\n"
            "C.FollowerInWake(s).report(0, np.zeros(6), s.initial_reports[0])\n"
            "C.LinkedFormationHold(s); C.complementary_filter(s); C.Link(s)\n"
            "print('scipy.signal' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False", out.stderr[-2000:]


def _source(kernel):
    """A kernel's Python function, whether it is a numba dispatcher, its stand-in or plain."""
    return getattr(kernel, "py_func", None) or getattr(kernel, "__wrapped__", kernel)


def test_autopilot_kernels_take_the_state_fields_by_name():
    """The compiled steps get the AircraftState fields as positional arguments: their parameters carry the
    fields' names, in MEASURED's (and LEADER_MEASURED's) order."""
    import inspect

    from fflight_ros.control import autopilot, formation_hold
    own = list(autopilot.MEASURED)
    lead = ["leader_" + name for name in formation_hold.LEADER_MEASURED]
    assert set(autopilot.MEASURED + formation_hold.LEADER_MEASURED) <= set(State._fields)

    def params(fn):
        return list(inspect.signature(_source(fn)).parameters)
    assert params(formation_hold.hold_measurement)[1:] == own + lead
    assert params(formation_hold._hold_step)[6:10] == ["xi_b", "eta_b", "zeta_b", "retreat"]
    assert params(formation_hold._hold_step)[10:] == own + lead
    assert params(autopilot.conventional_measurement)[3:] == own
    assert params(autopilot._conventional_step)[9:] == own


def _flown(path, ticks: int, dt: float, start, velocity, chi: float):
    """Lay ``ticks`` points of a leader flying straight from ``start`` (N, E, D) [m] at ``velocity`` [m/s]
    on course ``chi`` [rad] into ``path``; returns the last position."""
    from fflight_ros.models.separation import lay_point
    p = np.asarray(start, dtype=float)
    for _ in range(ticks):
        p = p + dt * np.asarray(velocity)
        lay_point(path.rows[path.advance()], p, chi)
    return p


def test_wake_laid_along_the_leader_path():
    """docs/model-choices.md D10: eta and zeta from where the leader was t* earlier.

    On a straight path (any course, the trimmed history before tick 0 included) they equal Eq. 3.14's.
    When the leader's course turns by 5 mrad, Eq. 3.14's eta at xi = 10 b swings by xi times the turn at
    once (the wake 10 spans behind turning with the leader), the path frame's not at all until the
    leader's new track has been flown for t*."""
    from fflight_ros.models.separation import LeaderPath, from_path, lay_point, wake_point_ned
    from fflight_ros.models.turbulence import delayed_into
    dt, span, V, chi = 0.02, 59.7, 236.0, 0.7
    vel = (V * math.cos(chi), V * math.sin(chi), 0.0)
    t_star = time_separation(10.0, span, V)
    path = LeaderPath(dt, 4.0 * t_star, (0.0, 0.0, 0.0), vel, chi)

    def both(leader_ned, track, fol):
        laid = np.empty(5)
        assert delayed_into(path.rows, path.newest, len(path.rows), t_star / dt, laid)
        sep = separation(leader_ned, track, fol, span)
        return sep, from_path(laid, fol, sep.xi, span)

    fol = wake_point_ned((0.0, 0.0, 0.0), chi, 10.0, 1.05, -0.1, span)
    # tick 0: the leader's point laid, the trimmed history behind it
    lay_point(path.rows[path.advance()], (0.0, 0.0, 0.0), chi)
    exact, laid = both((0.0, 0.0, 0.0), chi, fol)
    assert tuple(laid) == pytest.approx(tuple(exact), abs=1e-9) and exact == pytest.approx((10.0, 1.05, -0.1))
    here = _flown(path, 500, dt, (0.0, 0.0, 0.0), vel, chi)
    fol = wake_point_ned(here, chi, 10.0, 1.05, -0.1, span)
    exact, laid = both(here, chi, fol)
    assert tuple(laid) == pytest.approx(tuple(exact), abs=1e-9)
    turned = chi + 0.005
    exact, laid = both(here, turned, fol)
    assert exact.eta - 1.05 == pytest.approx(10.0 * 0.005, rel=1e-3)
    assert laid.eta == pytest.approx(1.05, abs=1e-9)
    vel2 = (V * math.cos(turned), V * math.sin(turned), 0.0)
    here = _flown(path, int(round(t_star / dt)) + 2, dt, here, vel2, turned)
    fol = wake_point_ned(here, turned, 10.0, 1.05, -0.1, span)
    exact, laid = both(here, turned, fol)
    assert laid.eta == pytest.approx(exact.eta, abs=2e-4) and laid.zeta == pytest.approx(exact.zeta, abs=1e-9)


def test_path_frame_changes_nothing_in_still_air(models):
    """In still air the leader flies straight: the follower's separation and wake loads with
    ``wake_frame: path`` equal Eq. 3.14's over an approach with the ES supervisor (es_nominal, 60 s)."""
    import dataclasses

    from fflight_ros.sim.runner import Formation
    from fflight_ros.sim.scenario import load_scenario
    scen = load_scenario("es_nominal")
    track, path = Formation(models, scen), Formation(models, dataclasses.replace(scen, wake_frame="path"))
    worst = 0.0
    for _ in range(3000):
        a, b_ = track.tick().follower, path.tick().follower
        assert a.sep.xi == b_.sep.xi
        worst = max(worst, abs(a.sep.eta - b_.sep.eta), abs(a.sep.zeta - b_.sep.zeta))
        assert a.wake.dCl == pytest.approx(b_.wake.dCl, abs=1e-7)
    assert worst < 1e-6
