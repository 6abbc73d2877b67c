"""The least-thrust allocation of the wake's roll trim (docs/extremum-seeking.md S14): the trim of least
thrust over aileron, sideslip and differential thrust, and the complementary filter that realises it."""
import json
import math

import numpy as np
import pytest

from fflight_ros.control.complementary_filter import ComplementaryFilter
from fflight_ros.control.design import allocate, allocation_bounds
from fflight_ros.models.aircraft import Commands
from fflight_ros.models.trim import TrimError, parse_fixed, trim

ETA, ZETA = 1.005, 0.0          # the ES hold in still air (docs/extremum-seeking.md S9)


@pytest.fixture(scope="module")
def best(models):
    return allocate(models, ETA, ZETA)


def _saving(models, result) -> float:
    return 100.0 * (1.0 - result.T_h / models.leader_trim.T_h)


def test_least_thrust_trim_is_a_trim_within_its_limits(models, best):
    """The allocation is an exact trim (the six equations to 1e-6, as every trim), inside the aileron's
    steady share, the sideslip limit (1.5 deg, L2029) and |delta_T| <= 10 % of thrust (L2410)."""
    spec = models.config.design.allocation
    bounds = allocation_bounds(models, spec)
    assert best.residual <= 1e-6
    for name, (lo, hi) in bounds.items():
        assert lo - 1e-9 <= getattr(best, name) <= hi + 1e-9, name
    assert abs(best.delta_T) <= spec.diff_thrust_limit_fraction * best.T_h * (1.0 + 1e-9)


def test_no_split_within_the_limits_needs_less_thrust(models, best):
    """Against a grid of trims with the aileron and differential thrust fixed inside the limits: none needs
    less thrust (to the solver's 1 N), and the aileron-free split of the thesis' filter needs more."""
    spec = models.config.design.allocation
    a_max = allocation_bounds(models, spec)["delta_a"][1]
    wake = models.wake_at(ETA, ZETA)
    for a in np.linspace(-a_max, a_max, 5):
        for f in (0.0, 0.05, spec.diff_thrust_limit_fraction):
            r = trim(models.plant, {"delta_a": float(a), "delta_T": f * best.T_h}, models.airspeed, wake=wake,
                     guess=best, level=models.level)
            if abs(r.beta) <= math.radians(1.5) and abs(r.delta_T) <= spec.diff_thrust_limit_fraction * r.T_h:
                assert r.T_h >= best.T_h - 1.0, (math.degrees(a), f)
    free = models.follower_trim(ETA, ZETA, fixed={"delta_a_deg": 0.0, "delta_T_kN": best.delta_T / 1e3})
    assert free.T_h > best.T_h


def test_allocation_at_the_hold_saves_24_percent(models, best):
    """The aileron costs no drag in Eq. 3.10, the sideslip (C_D_beta) and rudder (C_D_delta) do: the least-thrust
    split keeps the aileron at its steady share (6 deg) with delta_T on its 10 % limit, a sideslip of about one
    degree (the thesis', L2398), and saves 24.36 % at (1.005, 0) against 23.22 % with the aileron at 0
    (`fflight trim --eta 1.005 --allocate`; the thesis' 43 kN of 176 kN, L2412, is 24.4 %). Model values, as
    measured, so that a change is noticed."""
    a_max = allocation_bounds(models, models.config.design.allocation)["delta_a"][1]
    assert best.delta_a == pytest.approx(-a_max, abs=1e-6)
    assert abs(best.delta_T) == pytest.approx(0.10 * best.T_h, rel=1e-6)
    assert math.degrees(best.beta) == pytest.approx(1.08, abs=0.01)
    assert _saving(models, best) == pytest.approx(24.36, abs=0.01)


def test_shipped_allocation_is_the_design_point(models):
    """config/gains.yaml's steady aileron share is the least-thrust trim's at the filter's sideslip-limit
    point (1, 0) (config/autopilot.yaml)."""
    cf = models.config.autopilot.complementary_filter
    point = allocate(models, cf.sideslip_limit_eta_b, cf.sideslip_limit_zeta_b)
    assert models.config.gains.allocation.steady_aileron == pytest.approx(abs(point.delta_a), abs=1e-9)


def _filter(models, steady):
    settings = models.config.autopilot.complementary_filter
    return ComplementaryFilter(settings, "rudder_thrust", 0.10, 13.53, 1.116e6, math.radians(10.0), 0.02, steady)


@pytest.mark.parametrize("demand_deg, kept_deg", [(-10.0, -6.0), (-4.0, -4.0), (5.0, 5.0), (8.0, 6.0)])
def test_filter_keeps_the_steady_share_on_the_aileron(models, demand_deg, kept_deg):
    """A steady aileron demand settles on the aileron up to the allocated share (6 deg); only the rest goes
    to the rudder path. With no share (the thesis' filter) all of it goes."""
    share = math.radians(6.0)
    d = Commands(0.0, math.radians(demand_deg), 0.0, 150e3, 0.0)
    allocated, thesis = _filter(models, share), _filter(models, 0.0)
    for _ in range(60000):                      # 1200 s: twenty of the 60 s low-pass's time constants
        out, out0 = allocated.step(d), thesis.step(d)
    assert math.degrees(out.delta_a) == pytest.approx(kept_deg, abs=1e-6)
    assert math.degrees(out0.delta_a) == pytest.approx(0.0, abs=1e-6)
    assert (abs(out.delta_r) > 1e-9 or abs(out.delta_T) > 1e-6) == (abs(demand_deg) > 6.0)


def test_cli_prints_the_allocation(models, best, capsys):
    """`fflight trim --eta E --zeta Z --allocate` prints that trim and its saving; with --fix it refuses."""
    from fflight_ros.cli import main
    assert main(["trim", "--eta", str(ETA), "--zeta", str(ZETA), "--allocate", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["aileron_deg"] == pytest.approx(math.degrees(best.delta_a), abs=1e-9)
    assert printed["thrust_saving_pct"] == pytest.approx(_saving(models, best), abs=1e-9)
    assert main(["trim", "--eta", "1.0", "--allocate", "--fix", "beta_deg=1"]) == 2
    assert "--allocate" in capsys.readouterr().err


def test_least_thrust_trim_rejects_unknown_bounds(models):
    from fflight_ros.models.trim import min_thrust_trim
    with pytest.raises(TrimError, match="unknown trim variable 'gamma'"):
        min_thrust_trim(models.plant, models.airspeed, models.wake_at(ETA, ZETA), {"gamma": (0.0, 1.0)}, 0.1)
    assert parse_fixed({"delta_a_deg": -6.0})["delta_a"] == pytest.approx(math.radians(-6.0))
