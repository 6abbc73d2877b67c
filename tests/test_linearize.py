"""Linear models and modes (thesis §4.2, L1093-L1164; docs/model-choices.md F3)."""
import pytest

from fflight_ros.models.linearize import identify_modes, linearize

# poles of the isolated Cond. One linear model from an independent derivation (docs/model-choices.md F3)
REFERENCE = {
    "short_period": complex(-0.372, 0.886),
    "phugoid": complex(-0.00313, 0.0685),
    "dutch_roll": complex(-0.0689, 1.001),
    "roll": complex(-0.510, 0.0),
    "spiral": complex(-0.0108, 0.0),
}


def test_isolated_modes(models, leader):
    modes = identify_modes(linearize(models.plant, leader, models.span))
    for name, ref in REFERENCE.items():
        poles = [complex(*p) for p in modes[name]]
        assert all(p.real < 0 for p in poles), name  # L1100-L1104: all stable, spiral too
        top = max(poles, key=lambda p: p.imag)
        assert abs(top - ref) <= 0.02 * abs(ref) + 1e-4, (name, top, ref)
    assert sum(len(v) for v in modes.values()) == 8


def _wake_roll_growth(models, eta):
    tr = models.follower_trim(eta, 0.0)
    modes = identify_modes(linearize(models.plant, tr, models.span, models.wake_at, (eta, 0.0)))
    return max((p[0] for p in modes["wake_roll"]), default=-1.0), modes


def test_follower_wake_roll_mode(models):
    # L1148: the spiral breaks up and becomes unstable deeper in the wake
    growth = [_wake_roll_growth(models, eta)[0] for eta in (2.0, 1.4, 1.0)]
    assert growth[0] > 0 and growth[0] < growth[1] < growth[2]
    _, modes = _wake_roll_growth(models, 1.0)
    assert pytest.approx(0.25, abs=0.05) == max(p[0] for p in modes["wake_roll"])  # independent derivation: +0.253
    assert all(p[0] < 0 for p in modes["short_period"] + modes["phugoid"])  # longitudinal stable at zeta 0
