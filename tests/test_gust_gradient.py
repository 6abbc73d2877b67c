"""Rotary gusts are the field's gradients with the right signs (thesis Eq. 3.20, L905-L916).

Body axes FRD, a point at body station r = (x, y, 0) [m] (x forward, y to starboard) of an
aircraft rotating at (p, q, r) moves with v_cg + omega x r = v_cg + (-r y, r x, p y - q x).
A frozen field with uniform gradients puts air there moving with
w_g0 + x dw_g/dX + y dw_g/dY (normal) and v_g0 + x dv_g/dX (lateral). Relative to the air:

    normal:  (W - w_g0) + y (p - dw_g/dY) - x (q + dw_g/dX)
    lateral: (V - v_g0) + x (r - dv_g/dX)

so the field acts on the aerodynamics exactly as a body rotation (p - dw_g/dY, q + dw_g/dX,
r - dv_g/dX). models/dynamics.py evaluates the aerodynamics at (P - p_g, Q - q_g, R - r_g),
hence p_g = dw_g/dY, q_g = -dw_g/dX, r_g = +dv_g/dX. Flying forward through a frozen field
at V, d/dX = (1/V) d/dt: q_g = -w_g_dot / V and r_g = +v_g_dot / V, which the forming filters
must give at frequencies below their rotary lags (pi V / 4b, pi V / 3b).
"""
import control
import numpy as np
import pytest

from fflight_ros.models.aerodynamics import K_CL_ad, K_Cm_ad
from fflight_ros.models.dynamics import NO_WAKE_VECTOR, derivatives
from fflight_ros.models.turbulence import forming_filters

GRADIENT_1_S = 0.002     # a uniform gradient [(m/s)/m]: 0.5 m/s across 250 m of flight


def _rotary_response_to_frozen_ramp(models, rate_channel, velocity_channel):
    """The rotary filter's steady output [rad/s] for a field with unit gradient along the flight.

    The velocity gust then grows as a ramp, gradient x V x t; the rotary filter is the
    velocity filter times its own lag and s/V, so it is driven by that ramp.
    """
    V, b = models.airspeed, models.span
    f = forming_filters(1.0, models.turbulence.scale_length_m, V, b)
    rotary = control.minreal(f[rate_channel][0] / f[velocity_channel][0], verbose=False)
    t = np.linspace(0.0, 30.0, 3001)               # 30 s: about 50 time constants of the lag
    ramp = GRADIENT_1_S * V * t
    return control.forced_response(rotary, t, ramp).outputs[-1]


def _angular_accelerations(models, rates=(0.0, 0.0, 0.0), gust_rates=(0.0, 0.0, 0.0)):
    """(P-dot, Q-dot, R-dot) [rad/s^2] at the isolated trim with body rates added and gust rates.

    The alpha-dot derivatives are zeroed: they respond to the body's own rotation through
    W-dot = ... + U Q (kinematics, not aerodynamics of the rates) and would mask the comparison.
    """
    c = models.plant.c.copy()
    c[K_CL_ad] = c[K_Cm_ad] = 0.0
    trim = models.leader_trim
    x = np.array(trim.state(position=(0.0, 0.0, 0.0), heading=0.0))
    x[3:6] += rates
    gust = np.array([0.0, 0.0, 0.0, *gust_rates])
    return derivatives(c, x, np.array(trim.controls), gust, NO_WAKE_VECTOR)[0][3:6]


def test_pitch_gust_is_minus_the_normal_gusts_gradient(models):
    q_g = _rotary_response_to_frozen_ramp(models, "q", "w")
    assert q_g == pytest.approx(-GRADIENT_1_S, rel=1e-3)
    field = _angular_accelerations(models, gust_rates=(0.0, q_g, 0.0))
    rotation = _angular_accelerations(models, rates=(0.0, GRADIENT_1_S, 0.0))
    assert abs(field[1]) > 1e-5                      # the comparison is not between two zeros
    assert field == pytest.approx(rotation, rel=1e-3, abs=1e-12)


def test_yaw_gust_is_the_lateral_gusts_gradient(models):
    r_g = _rotary_response_to_frozen_ramp(models, "r", "v")
    assert r_g == pytest.approx(GRADIENT_1_S, rel=1e-3)
    field = _angular_accelerations(models, gust_rates=(0.0, 0.0, r_g))
    rotation = _angular_accelerations(models, rates=(0.0, 0.0, -GRADIENT_1_S))
    assert abs(field[2]) > 1e-6
    assert field == pytest.approx(rotation, rel=1e-3, abs=1e-12)


def test_roll_gust_is_the_normal_gusts_spanwise_gradient(models):
    """p_g is its own random channel (Eq. 3.20's H_p); its meaning is dw_g/dY."""
    field = _angular_accelerations(models, gust_rates=(GRADIENT_1_S, 0.0, 0.0))
    rotation = _angular_accelerations(models, rates=(-GRADIENT_1_S, 0.0, 0.0))
    assert abs(field[0]) > 1e-5
    assert field == pytest.approx(rotation, rel=1e-9, abs=1e-12)
