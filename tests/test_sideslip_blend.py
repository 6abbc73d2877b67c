"""The DPDR law's sideslip measurement (docs/controller-design.md K17) and the gust injection option."""
import math

import numpy as np
import pytest

from fflight_ros.control import lateral
from fflight_ros.control.blocks import low_pass_step
from fflight_ros.models.aircraft import Aircraft

DT = 0.02


class SideslipBlend:
    """control.lateral.sideslip_blend on its own slots of the law's constants and states."""

    def __init__(self, tau: float, dt: float):
        self.c = np.zeros(len(lateral.PARAMS))
        self.c[lateral.BLEND] = float(tau > 0.0)
        self.c[lateral.BLEND_STEP] = low_pass_step(tau, dt) if tau > 0.0 else 0.0
        self.x = np.zeros(5)

    def step(self, beta_air: float, beta_inertial: float) -> float:
        return lateral.sideslip_blend(self.c, self.x, beta_air, beta_inertial)


def test_zero_time_constant_is_air_data():
    blend = SideslipBlend(0.0, DT)
    assert blend.step(0.01, -0.3) == 0.01


def test_equal_measurements_pass_exactly():
    """In still air the inertial and air-data sideslip agree, and so does the blend, at every tick."""
    blend = SideslipBlend(5.0, DT)
    for beta in np.linspace(-0.02, 0.03, 500):
        assert blend.step(float(beta), float(beta)) == float(beta)


def test_steady_air_data_offset_arrives_with_the_time_constant():
    """A steady difference (a crosswind's sideslip) reaches the law as 1 - exp(-t / tau)."""
    blend = SideslipBlend(5.0, DT)
    out = [blend.step(0.01, 0.0) for _ in range(int(5.0 / DT))]
    assert out[-1] == pytest.approx(0.01 * (1.0 - math.exp(-1.0)), rel=1e-9)


def test_gusts_at_dutch_roll_frequency_are_attenuated():
    """Air-data sideslip oscillating at 1 rad/s over a still inertial sideslip: |1 / (5 j + 1)| = 0.196."""
    blend = SideslipBlend(5.0, DT)
    t = np.arange(0.0, 120.0, DT)
    out = np.array([blend.step(0.01 * math.sin(w), 0.0) for w in t])
    assert np.abs(out[t > 60.0]).max() == pytest.approx(0.01 / math.sqrt(26.0), rel=0.02)


@pytest.mark.parametrize("sensed, expected_sign", [(False, 0.0), (True, -1.0)])
def test_gust_injection_moves_the_reported_rates(models, leader, sensed, expected_sign):
    """'aerodynamics': the gyros report the rigid body; 'states' (L916): the gust rates superimposed."""
    m = models
    ac = Aircraft(m.plant, m.airframe, m.engine, leader, m.integration.dt, sensed_gusts=sensed)
    gust = np.array([0.5, 0.4, 0.3, 0.01, 0.02, 0.03])
    calm, gusty = ac.measure(), ac.measure(gust)
    got = np.array([gusty.u_m_s, gusty.v_m_s, gusty.w_m_s, gusty.p_rad_s, gusty.q_rad_s, gusty.r_rad_s])
    ref = np.array([calm.u_m_s, calm.v_m_s, calm.w_m_s, calm.p_rad_s, calm.q_rad_s, calm.r_rad_s])
    assert got == pytest.approx(ref + expected_sign * gust, abs=1e-12)
    assert gusty.beta_rad == pytest.approx(math.asin((calm.v_m_s - 0.4) / gusty.airspeed_m_s), rel=1e-12)
