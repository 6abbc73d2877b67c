"""Trim: Table 4.1 (thesis L966-L974) and the follower in the wake (§4.1.2, L994-L1027)."""
import math

import numpy as np
import pytest

from fflight_ros.models.dynamics import NO_GUST, NO_WAKE_VECTOR, derivatives
from fflight_ros.models.trim import TrimError, parse_fixed, trim
from fflight_ros.sim.setup import Models

from configs import config_with

deg = math.degrees


@pytest.fixture(scope="module")
def thesis_models(tmp_path_factory):
    """The shipped config with the thesis' Theta = alpha trims (Eqs. 4.1-4.2, docs/model-choices.md A3)."""
    return Models(config_with(tmp_path_factory.mktemp("theta_equals_alpha"), "trim.yaml",
                              "flight_path: level", "flight_path: theta_equals_alpha"))


def _rounds_to(value, printed, decimals):
    """True if ``value`` prints as ``printed`` at the thesis' rounding."""
    return abs(value - printed) <= 0.5 * 10 ** -decimals + 1e-12


def test_condition_one_table_4_1(models):
    r = models.isolated_trim("1").report()
    # L969: alpha 4.43 deg, delta_E 0.47 deg, T_h 175.81 kN
    assert _rounds_to(r["alpha_deg"], 4.43, 2)
    assert _rounds_to(r["elevator_deg"], 0.47, 2)
    assert _rounds_to(r["thrust_kN"], 175.81, 2)
    assert r["theta_deg"] == r["alpha_deg"]


@pytest.mark.parametrize("cond, printed", [
    # L970: beta = 1 deg, delta_T = 0
    ("2", {"alpha_deg": (4.42, 2), "elevator_deg": (0.49, 2), "aileron_deg": (19.4, 1),
           "rudder_deg": (1.58, 2), "phi_deg": (1.07, 2), "thrust_kN": (180.1, 1)}),
    # L971: delta_A = 20 deg, delta_T = 0
    ("3", {"alpha_deg": (4.42, 2), "elevator_deg": (0.49, 2), "beta_deg": (1.03, 2),
           "rudder_deg": (1.63, 2), "phi_deg": (1.1, 1), "thrust_kN": (180.2, 1)}),
    # L972: delta_A = 20 deg, delta_R = 0 (alpha printed 4.64: a typo; Conditions One to Three print 4.42-4.43)
    ("4", {"elevator_deg": (0.43, 2), "phi_deg": (0.79, 2), "thrust_kN": (177.1, 1)}),
])
def test_conditions_two_to_four(thesis_models, cond, printed):
    """Table 4.1 as printed, with the thesis' own Theta = alpha."""
    r = thesis_models.isolated_trim(cond).report()
    for key, (value, decimals) in printed.items():
        assert _rounds_to(r[key], value, decimals), (key, r[key], value)


def test_condition_four_sideslip_and_differential_thrust(thesis_models):
    r = thesis_models.isolated_trim("4").report()
    # L972: beta 0.56 deg (0.54 in the text, L992, hence +/- 0.02), delta_T 33 kN +/- 5 %
    assert abs(r["beta_deg"] - 0.56) <= 0.02
    assert abs(r["diff_thrust_kN"] - 33.0) <= 0.05 * 33.0
    assert abs(r["alpha_deg"] - 4.43) < 0.01  # 4.64 is not reachable with delta_E = 0.43


def test_trim_is_a_level_equilibrium_of_the_full_model(models):
    for cond in "1234":
        tr = models.isolated_trim(cond)
        xdot, _ = derivatives(models.plant.c, np.array(tr.state()), np.array(tr.controls), NO_GUST,
                              NO_WAKE_VECTOR)
        assert max(abs(v) for v in xdot[:6]) < 1e-9
        assert abs(xdot[6]) < 1e-12 and abs(xdot[7]) < 1e-12
        assert abs(xdot[11]) < 1e-9                 # level: no climb or descent [m/s]


@pytest.mark.parametrize("cond", ["2", "3", "4"])
def test_theta_equals_alpha_descends_and_gravity_pays(models, thesis_models, cond):
    """With sideslip and bank, Eqs. 4.1-4.2's Theta = alpha is a descent, sin(gamma) = -(down rate) / V,
    and the level trim needs m g sin(-gamma) more thrust along the flight path (per cos(alpha) of
    the thrust line): the thrust of the two trims differs by that alone (0.4-1.0 kN on Table 4.1)."""
    level, thesis = models.isolated_trim(cond), thesis_models.isolated_trim(cond)
    xdot, _ = derivatives(models.plant.c, np.array(thesis.state()), np.array(thesis.controls), NO_GUST,
                          NO_WAKE_VECTOR)
    sin_gamma = -xdot[11] / thesis.airspeed
    assert sin_gamma < -1e-5
    gravity_n = models.plant.m * models.plant.g * -sin_gamma
    assert level.T_h - thesis.T_h == pytest.approx(gravity_n / math.cos(thesis.alpha), rel=0.03)


def test_fuel_flow_of_the_leader(leader):
    # L2158: leader 2.91 kg/s at 175.8 kN
    assert abs(leader.fuel_flow - 2.91) < 0.005


def test_follower_saving_at_one_span(models, leader):
    fol = models.follower_trim(1.0, 0.0, "aileron")
    saving = 100 * (1 - fol.T_h / leader.T_h)
    # L1002: "about 30 %" at (1, 0): +/- 3 points
    assert abs(saving - 30.0) <= 3.0
    # L1951: "51 kN from 176 kN"; this model: 50.1 kN
    assert abs((leader.T_h - fol.T_h) / 1e3 - 51.0) < 2.0


def test_wake_optimum_near_eta_0_78(models, leader):
    etas = np.arange(0.70, 0.90, 0.005)
    savings = [1 - models.follower_trim(float(e), 0.0).T_h / leader.T_h for e in etas]
    eta_opt = etas[int(np.argmax(savings))]
    assert abs(eta_opt - 0.78) <= 0.02  # L854, L1144, L2237
    for z in (-0.1, 0.1):
        assert models.follower_trim(float(eta_opt), z).T_h > models.follower_trim(float(eta_opt), 0.0).T_h


def test_wake_trim_thrust_savings_of_chapter_6(models, leader):
    # rudder filter with beta capped at 1.5 deg -> "42 kN ... a 23 % thrust saving" (L2020), and
    # rudder + delta_T capped at 31 kN -> follower ~130 kN (L2158). L2020's two figures disagree
    # (42 kN of 175.8 is 23.9 %); the level trim gives 40.4 kN, 23.0 %: the percentage is checked,
    # within the 1.5 kN (0.85 points) the kN figure had (docs/model-choices.md A3)
    capped = models.follower_trim(1.0, 0.0, fixed={"beta_deg": 1.5, "delta_T_kN": 0.0})
    assert abs(100.0 * (1.0 - capped.T_h / leader.T_h) - 23.0) < 0.85
    dt_cap = models.follower_trim(1.0, 0.0, fixed={"delta_a_deg": 0.0, "delta_T_kN": 31.0})
    # L2158's 130 kN (a flown mean) is within 2 kN of the thesis' Theta = alpha trim (130.9 kN), not of
    # the level one: 132.30 kN, asserted as measured (the 1.4 kN is A3's descent; hold_light flies 132.1)
    assert dt_cap.T_h / 1e3 == pytest.approx(132.30, abs=0.05)
    assert dt_cap.beta < math.radians(1.5)


def test_aileron_conflict_resolves_with_saturated_aileron(models, leader):
    """L1960-L1962: ~20 deg aileron and phi, beta ~ -0.5 deg at (1, 0) without the filter.

    With beta = 0 the trim needs -31.5 deg (beyond the 20 deg limit); with the aileron held
    at its limit the sideslip and bank settle at ~0.6-0.7 deg, carrying the rest of the roll
    through C_l_beta. The thesis' negative signs are those of a port-side follower (eta = -1).
    """
    # the thesis' 20 deg does not carry the wake roll at (1, 0) in this model, nor does its 51 kN (29 %)
    # follow on the limit: -31.5 deg and 26.2 %, asserted as measured (docs/model-choices.md, the
    # "20 deg aileron at eta = 1" conflict; docs/controller-design.md "51 kN without the filter")
    free = models.follower_trim(1.0, 0.0, "aileron")
    assert deg(free.delta_a) == pytest.approx(-31.50, abs=0.01)
    sat = models.follower_trim(1.0, 0.0, fixed={"delta_a_deg": -20.0, "delta_T_kN": 0.0})
    assert deg(sat.beta) == pytest.approx(0.5, abs=0.2) and deg(sat.phi) == pytest.approx(0.5, abs=0.2)  # L1962
    assert deg(sat.delta_r) < 3.0                                      # "minimal" (L1960)
    assert 100 * (1 - sat.T_h / leader.T_h) == pytest.approx(26.17, abs=0.01)
    port = models.follower_trim(-1.0, 0.0, fixed={"delta_a_deg": 20.0, "delta_T_kN": 0.0})
    assert deg(port.beta) == pytest.approx(-deg(sat.beta), abs=1e-4)
    assert deg(port.phi) == pytest.approx(-deg(sat.phi), abs=1e-4)  # solver tolerance ~1e-5 deg


def test_trim_rejects_bad_requests(models):
    with pytest.raises(TrimError, match="unknown trim variable 'bogus_deg'"):
        parse_fixed({"bogus_deg": 1.0})
    with pytest.raises(TrimError, match="at least 2 fixed"):
        trim(models.plant, parse_fixed({"beta_deg": 0.0}), 236.0)
