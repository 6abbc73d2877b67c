"""Gain design re-run from config/design.yaml: each loop against the thesis' specs (thesis Ch. 5-6)."""
import dataclasses
import math
import warnings

import control as ct
import numpy as np
import pytest

from fflight_ros.config import config_dir
from fflight_ros.control.design import _info, design, lateral_loop
from fflight_ros.control.gains import load_gains
from fflight_ros.models.linearize import dutch_roll_index, linearize


@pytest.fixture(scope="module")
def designed(models):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        gains, reports = design(models)
    return gains, {r.loop: r for r in reports}


def test_dq_poles(designed):
    _, rep = designed
    poles = sorted(rep["DQ (pole placement)"].poles, key=lambda p: p.imag)
    # Table 5.1 (L1264-L1267): -0.899 +/- 0.442i, integrator -0.125
    assert abs(poles[0] - complex(-0.899, -0.442)) < 1e-6 and abs(poles[2] - complex(-0.899, 0.442)) < 1e-6
    assert abs(poles[1] + 0.125) < 1e-6


@pytest.mark.parametrize("loop, ts, os_max", [
    ("climb rate", 15.0, 5.0),            # L1338
    ("auto-thrust", 90.0, 1.5),           # L1417, over-damped
    ("altitude P", 30.0, 5.0),            # L1476-L1483
    ("altitude PID", 30.0, 5.0),          # L1501
    ("cross-track velocity", 10.0, 0.5),  # L1660, no overshoot
    ("cross-track P", 30.0, 0.5),         # L1669
    ("cross-track PID", 30.0, 5.0),       # L1919
    ("xi-hold", 120.0, 5.0),              # L1818, with the relative-speed term (controller-design K19)
])
def test_loop_settling(designed, loop, ts, os_max):
    r = designed[1][loop]
    assert abs(r.settling_time_s - ts) <= 0.1 * ts, r.line()  # +/- 10 % on settling
    assert r.overshoot_pct <= os_max, r.line()
    assert all(p.real < 0 for p in r.poles)


def test_dpdr_steps(models, designed):
    gains, rep = designed
    assert rep["DPDR (LQR)"].settling_time_s <= 4.4 and rep["DPDR (LQR)"].overshoot_pct < 0.5  # roll step, L1584
    lin = linearize(models.plant, models.leader_trim, models.span)
    sys = lateral_loop(lin, gains.lateral, "dpdr", gravity=models.plant.g)
    T = np.linspace(0, 60, 6001)
    # (L1591's peak sideslip < 0.06 deg for a 1 deg roll step is 0.068 deg here with the thesis'
    # weights: a known deviation of this lateral model, docs/controller-design.md)
    # 1 deg sideslip command: steady roll -5 deg (L1600), settles in about 6 s
    dc = ct.dcgain(sys)
    assert dc[0, 1] == pytest.approx(-5.0, abs=1e-6) and dc[1, 1] == pytest.approx(1.0, abs=1e-6)
    ts, _ = _info(sys[1, 1], T)
    assert ts <= 6.6


def test_dutch_roll_decay_rate(designed):
    """L1584: the DPDR law takes the Dutch roll's "damping" to 1.4, read as the pair's decay rate -Re(p)
    on Fig. 5.23a's pole map (docs/controller-design.md K16), +/- 10 % as the settling times it sets."""
    poles = designed[1]["DPDR (LQR)"].poles
    assert abs(-poles[dutch_roll_index(poles)].real - 1.4) <= 0.14, poles
    assert designed[1]["DPDR (LQR)"].ok


def test_shipped_gains_are_the_design(designed):
    """config/gains.yaml is what `fflight design` derives from config/design.yaml, section by section."""
    shipped = load_gains(config_dir())
    gains, _ = designed
    for loop in dataclasses.fields(gains):
        for f in dataclasses.fields(getattr(gains, loop.name)):
            np.testing.assert_allclose(np.asarray(getattr(getattr(shipped, loop.name), f.name)),
                                       np.asarray(getattr(getattr(gains, loop.name), f.name)), rtol=1e-6,
                                       err_msg=f"{loop.name}.{f.name}")
    assert math.isfinite(shipped.xi_hold.K_xi)


def test_turbulence_check_flies_the_shipped_gains(models):
    """`fflight design`'s nonlinear check: the shipped gains keep both aircraft under control in moderate
    and severe turbulence, and the check sees the severe run's surfaces on their limits."""
    from fflight_ros.sim.gain_check import check_in_turbulence
    moderate, severe = check_in_turbulence(models, load_gains(models.dir), duration_s=120.0)
    assert not moderate.lost and not severe.lost
    assert moderate.flown_s == severe.flown_s == 120.0
    assert severe.max_bank_deg > moderate.max_bank_deg and severe.aileron_on_limit_pct > 0.0


def test_design_refuses_gains_that_lose_control(tmp_path, capsys):
    """With the law on air-data sideslip (K17's blend off) severe turbulence is lost at 62 s (seed 1): the
    design says so in one line, exits 2 and writes no gains file."""
    from fflight_ros.cli import main

    from configs import air_data_sideslip_config
    cfg = air_data_sideslip_config(tmp_path)
    out = tmp_path / "gains.yaml"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rc = main(["--config-dir", str(cfg), "design", "--out", str(out), "--check-s", "90"])
    captured = capsys.readouterr()
    assert rc == 2 and not out.exists()
    assert "LOST: follower lost the formation" in captured.out
    assert captured.err.count("\n") == 1 and "lose control in severe turbulence" in captured.err
