"""von Karman turbulence (thesis L916-L918; docs/model-choices.md E1-E3)."""
import math

import numpy as np
import pytest

from fflight_ros.models.turbulence import FrozenField, Turbulence, forming_filters

TICKS_15_MIN = 45000  # 15 simulated minutes at 50 Hz


@pytest.mark.parametrize("level, sigma", [("light", 0.06), ("moderate", 1.3), ("severe", 4.7)])
@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_intensity_over_15_minutes(models, level, sigma, seed):
    """Sample std of u, v, w within 10 % of sigma (L916) over 15 minutes.

    Over 900 s with an integral time L/V = 3.2 s the sample std has a relative standard
    error of about 5 %, so a single 15-minute run can stray past 10 % (about 1 seed in 8 does).
    """
    turb = Turbulence(models.turbulence, level, 236.0, 59.7, 0.02, np.random.default_rng(seed))
    y = np.array([turb.step() for _ in range(TICKS_15_MIN)])
    std = y[:, :3].std(axis=0)
    assert np.all(np.abs(std / sigma - 1.0) < 0.10), std


def test_long_run_matches_the_forming_filters(models):
    """Three hours: the std converges to the forms' own variance (0.98 sigma, not exactly sigma).

    The MIL-F-8785C rational forms approximate the von Karman spectrum; their output
    variance from noise of power pi is the integral of |H|^2 over positive frequency.
    """
    sigma = 1.3
    filters = forming_filters(sigma, 762.0, 236.0, 59.7)
    w = np.logspace(-5, 4, 200001)
    expected = [math.sqrt(np.trapezoid(np.abs(filters[ch][0](1j * w)) ** 2, w)) for ch in "uvw"]
    assert all(0.97 * sigma < e < 0.99 * sigma for e in expected)
    turb = Turbulence(models.turbulence, "moderate", 236.0, 59.7, 0.02, np.random.default_rng(100))
    y = np.array([turb.step() for _ in range(12 * TICKS_15_MIN)])
    assert np.all(np.abs(y[:, :3].std(axis=0) / expected - 1.0) < 0.03)


def test_seeded_and_repeatable(models):
    def run(seed):
        t = Turbulence(models.turbulence, "light", 236.0, 59.7, 0.02, np.random.default_rng(seed))
        return np.array([t.step() for _ in range(2000)])
    assert np.array_equal(run(3), run(3))
    assert not np.array_equal(run(3), run(4))


def test_none_is_calm(models):
    t = Turbulence(models.turbulence, "none", 236.0, 59.7, 0.02, np.random.default_rng(1))
    assert not t.step().any()


def test_frozen_field_delay():
    f = FrozenField(0.02, 5.0)
    for k in range(300):
        f.push((float(k),) * 6)
    # newest sample is 299; 2.53 s ago = 126.5 ticks
    assert f.delayed(2.53)[0] == pytest.approx(299 - 126.5)
    assert f.delayed(0.0)[0] == 299.0
    # the ring holds 5 s and two samples: 5.02 s ago is the oldest kept, later than that is refused
    assert f.delayed(5.02)[0] == pytest.approx(299 - 251)
    with pytest.raises(ValueError, match="beyond the delay line"):
        f.delayed(5.04)


def _source(models, changes: dict):
    """A TurbulenceSource of hold_light with scenario ``changes`` (dotted keys)."""
    from fflight_ros.sim.components import RunSetup, TurbulenceSource
    return TurbulenceSource(RunSetup(models, models.config.scenario("hold_light", changes)))


def test_schedule_scales_one_frozen_field(models):
    """turbulence_schedule: the level changes at its tick, and the gusts are the one field (the same draws,
    the same filter states) scaled by the level's intensity: the forming filters are linear in sigma. A
    schedule that starts at the scenario's own level gives the unscheduled gusts bit for bit."""
    light, moderate, severe = (models.turbulence.sigma(x) for x in ("light", "moderate", "severe"))
    plain = _source(models, {"turbulence": "moderate"})
    same = _source(models, {"turbulence": "moderate", "turbulence_schedule": [{"time_s": 0.0, "level": "moderate"}]})
    changed = _source(models, {"turbulence": "light", "turbulence_schedule": [
        {"time_s": 10.0, "level": "severe"}, {"time_s": 20.0, "level": "none"}, {"time_s": 30.0, "level": "light"}]})
    for k in range(2000):
        g, g_same, g_changed = plain.step(k), same.step(k), changed.step(k)
        np.testing.assert_array_equal(g_same, g)
        scale = light if k < 500 or k >= 1500 else severe if k < 1000 else 0.0
        np.testing.assert_allclose(g_changed, g * (scale / moderate), rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize("schedule, message", [
    ([{"time_s": 20.0, "level": "severe"}, {"time_s": 10.0, "level": "light"}], "in time order"),
    ([{"time_s": 20.0, "level": "stormy"}], "turbulence_schedule\\[0\\].*level"),
    ({"time_s": 20.0}, "must be a list"),
])
def test_schedule_is_checked(models, schedule, message):
    from fflight_ros.config import ConfigError
    with pytest.raises(ConfigError, match=message):
        models.config.scenario("hold_light", {"turbulence_schedule": schedule})
