"""Closed-loop runs of the thesis' Chapter 6 scenarios, in-process and recorded (thesis §6.1-6.4, L1747-L2164).

Each scenario is run once per module through `fflight run --in-process` and read back from its
MCAP with `fflight report` logic, so the numbers checked are the recorded ones.
"""
import math

import pytest

from fflight_ros.sim.report import read_topics, summarize
from fflight_ros.sim.runner import TOPICS

from runs import assert_in_e1_box, assert_saving_at_most_the_trim, record, record_all


def _run(tmp_path_factory, name, **changes):
    path = tmp_path_factory.mktemp(name) / f"{name}.mcap"
    return record(name, str(path), changes)


#: the long runs of this module, recorded two at a time when the first test asks for one
LONG_RUNS = ("maneuver_no_cf", "maneuver_rudder_cf", "maneuver_rudder_dt_cf", "es_nominal")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """recorded(name) -> (path, stats) of one of LONG_RUNS."""
    runs = record_all(LONG_RUNS, tmp_path_factory.mktemp("closed_loop"))
    return runs.__getitem__


def test_recording_has_every_topic_every_tick(recorded):
    path, stats = recorded("maneuver_rudder_dt_cf")
    data = read_topics(path)
    for topic in TOPICS:
        assert len(data[topic][0]) == stats["ticks"], topic
        assert data[topic][1]["tick"][-1] == stats["ticks"] - 1


def test_no_filter_sits_on_the_aileron_limit(recorded):
    """L1951-L1962: the follower reaches (1, 0) with the aileron at ~20 deg, phi and beta ~0.5 deg, the
    rudder minimal, and 51 kN (29 %) less thrust.

    The thesis' 51 kN is the beta = 0 trim (Fig. 4.3a), which needs 31.5 deg of aileron; on the 20 deg
    limit this model settles on the aileron-limited equilibrium, whose sideslip drag costs 4 kN: 46.0 kN,
    26.1 %, asserted as measured (docs/controller-design.md "51 kN without the filter"; docs/results.md).
    On the limit the follower has no roll margin.
    """
    path, stats = recorded("maneuver_no_cf")
    rep = summarize(path, 450.0, 650.0)
    assert abs(rep["eta_mean_b"] - 1.0) < 0.01 and abs(rep["zeta_mean_b"]) < 0.01
    assert rep["aileron_mean_deg"] == pytest.approx(-20.0, abs=0.05)        # on its limit (L1960)
    assert rep["beta_mean_deg"] == pytest.approx(0.5, abs=0.2) and rep["phi_mean_deg"] == pytest.approx(0.5, abs=0.2)
    assert abs(rep["rudder_mean_deg"]) < 3.0                      # "rudder application is minimal"
    saving_kN = rep["leader_thrust_mean_kN"] - rep["follower_thrust_mean_kN"]
    assert saving_kN == pytest.approx(46.0, abs=0.2) and rep["thrust_saving_pct"] == pytest.approx(26.1, abs=0.1)
    # measured on the ground course (docs/controller-design.md K15) the equilibrium holds to the end
    late = summarize(path, 650.0, 900.0)
    assert not stats["stopped"] and late["aileron_mean_deg"] < -19.9 and late["aileron_std_deg"] < 0.05


def test_rudder_filter(recorded):
    """L2020-L2030: sideslip capped at 1.5 deg, the aileron relieved "from 20 deg to almost zero", saving
    about 42 kN (23 %).

    At (1, 0) this model needs 1.62 deg of sideslip to carry the whole wake roll, so the cap binds and
    "the LPF information is fed back to the aileron" (L2029): the aileron settles at -2.38 deg, what the
    trim with beta on the limit needs (`fflight trim --eta 1 --fix beta_deg=1.5 --fix delta_T_kN=0`:
    -2.39 deg), asserted as measured (docs/model-choices.md A3: the level trim's 40.4 kN is 23.0 %).
    With y-dot from the heading (Eq. 5.32, `cross_track_rate_from: heading`) the loop was still
    relieving the aileron at 900 s (-1.7 deg, beta 1.479).
    """
    path, stats = recorded("maneuver_rudder_cf")
    assert not stats["stopped"]
    rep = summarize(path, 700.0, 900.0)
    assert rep["aileron_mean_deg"] == pytest.approx(-2.38, abs=0.02)       # a tenth of the 20 deg without
    assert rep["beta_mean_deg"] >= 1.49 and rep["beta_max_deg"] <= 1.505   # on the cap, never beyond
    assert abs(rep["thrust_saving_pct"] - 23.0) <= 3.0
    assert abs(rep["eta_mean_b"] - 1.0) < 0.02


@pytest.mark.parametrize("name, fixed", [
    ("maneuver_no_cf", lambda rep: {"delta_a_deg": rep["aileron_mean_deg"], "delta_T_kN": 0.0}),
    ("maneuver_rudder_cf", lambda rep: {"beta_deg": rep["beta_mean_deg"], "delta_T_kN": 0.0}),
    ("maneuver_rudder_dt_cf", lambda rep: {"beta_deg": rep["beta_mean_deg"],
                                           "delta_T_kN": rep["diff_thrust_mean_kN"]}),
])
def test_flown_thrust_is_the_level_trims(models, recorded, name, fixed):
    """Settled in still air (700-900 s) the follower's thrust is the level trim's at the separations,
    sideslip (or aileron) and differential thrust it flies, within 0.3 kN (measured: within 0.05 kN).
    The thesis' Theta = alpha trim there is a descent and asks 1-2 kN less (docs/model-choices.md A3)."""
    path, _ = recorded(name)
    rep = summarize(path, 700.0, 900.0)
    level = models.follower_trim(rep["eta_mean_b"], rep["zeta_mean_b"], fixed=fixed(rep))
    assert rep["follower_thrust_mean_kN"] == pytest.approx(level.T_h / 1e3, abs=0.3)
    assert rep["follower_thrust_std_kN"] < 0.05          # settled


def test_rudder_and_differential_thrust_filter(recorded):
    """L2068-L2079: saving about 26 %, delta_T at its 25 % limit, sideslip below 1.5 deg, aileron ~0."""
    path, stats = recorded("maneuver_rudder_dt_cf")
    rep = summarize(path, 700.0, 900.0)
    assert abs(rep["thrust_saving_pct"] - 26.0) <= 3.0
    assert rep["diff_thrust_mean_kN"] == pytest.approx(0.25 * rep["follower_thrust_mean_kN"], rel=0.01)
    assert rep["beta_max_deg"] < 1.5 and abs(rep["aileron_mean_deg"]) < 1.0


def test_filters_relieve_the_aileron(recorded):
    """The complementary filter moves the wake's roll trim off the aileron (rudder gearing sign -1)."""
    names = ("maneuver_no_cf", "maneuver_rudder_cf", "maneuver_rudder_dt_cf")
    a = [summarize(recorded(n)[0], 600.0, 700.0)["aileron_mean_deg"] for n in names]
    assert a[0] < -19.0 and abs(a[1]) < 0.15 * abs(a[0]) and abs(a[2]) < 1.5


def test_same_seed_same_run(tmp_path_factory):
    a, _ = _run(tmp_path_factory, "hold_light", warmup_s=0.0, duration_s=20.0)
    b, _ = _run(tmp_path_factory, "hold_light", warmup_s=0.0, duration_s=20.0)
    ra, rb = read_topics(a), read_topics(b)
    for topic in TOPICS:
        for key, values in ra[topic][1].items():
            assert (values == rb[topic][1][key]).all(), (topic, key)
    c, _ = _run(tmp_path_factory, "hold_light", warmup_s=0.0, duration_s=20.0, seed=2)
    assert not (read_topics(c)["/follower/gust"][1]["w_m_s"] == ra["/follower/gust"][1]["w_m_s"]).all()
    assert math.isfinite(summarize(a)["thrust_saving_pct"])


def test_extremum_seeking_nominal(recorded):
    """E1 (L2375-L2421): from the green-zone corner the ES finds (1, 0) and stops, never in the inner wake.

    Tolerances of E1 (L2412): eta in [0.98, 1.15], |zeta| <= 0.15, no aileron saturation, delta_T within
    its 10 % (L2410); stable (optimum hold) within the thesis' 500 s (L2395); the saving after the stop
    at least 24.0 % (43 kN of 176 kN is 24.4 %, L2412), at most the least-thrust trim's at the final
    separation (a model value, computed here); the mean pitch below 3.9 deg once stopped.
    """
    path, stats = recorded("es_nominal")
    rep = summarize(path)
    assert not stats["stopped"] and rep["es_converged"]
    assert rep["duration_s"] >= 1499.9           # the scenario's whole 1500 s
    assert rep["es_converged_at_s"] <= 500.0
    assert_in_e1_box(rep)
    assert rep["eta_min_b"] >= 1.0 and rep["aileron_saturated_pct"] == 0.0
    assert rep["diff_thrust_mean_kN"] <= 0.10 * rep["follower_thrust_mean_kN"] + 1e-6
    # the hold on the boundary (docs/extremum-seeking.md S9): in still air the flown eta is brought to
    # 1 + 0.005 b, measured 1.005
    assert abs(rep["final_eta_b"] - 1.005) <= 0.001
    assert rep["es_thrust_saving_pct"] >= 24.0
    assert_saving_at_most_the_trim(rep)
    # stopped: once the dither is off the one-period mean pitch is below Table 7.1's 3.9 deg margin
    _, E = read_topics(path, ["/follower/es_status"], rep["duration_s"] - 30.0)["/follower/es_status"]
    assert set(E["mode"]) == {"optimum_hold"} and E["pitch_mean_deg"][-1] < 3.9


def test_roll_observer_against_the_wake_step_at_the_boundary(tmp_path_factory):
    """K18's limit: held at (1.02, 0) without ES (hold_wake_shift: light turbulence, seed 1, the follower
    flying 1.027 b before the step), the wake's 0.2 b step at 300 s still carries the follower into the
    inner wake, to 0.954 b with the roll observer and 0.935 b without it (docs/controller-design.md Known
    deviations). Both at their measured values, so that a change is noticed; back out within two minutes."""
    from configs import config_with
    no_observer = config_with(tmp_path_factory.mktemp("no_observer"), "autopilot.yaml",
                              "roll_observer: true", "roll_observer: false")
    jobs = {"with": ("hold_wake_shift", None), "without": ("hold_wake_shift", None, str(no_observer))}
    runs = record_all(jobs, tmp_path_factory.mktemp("hold_wake_shift"))
    dip = {k: summarize(path, 300.0)["eta_min_b"] for k, (path, _) in runs.items()}
    assert dip["with"] == pytest.approx(0.954, abs=0.003) and dip["without"] == pytest.approx(0.935, abs=0.003)
    assert summarize(runs["with"][0], 400.0)["eta_min_b"] >= 1.0


def test_xi_hold_settles_in_120_s(tmp_path_factory):
    """L1818 (Fig. 6.6): a unit step of xi at (1, 0) settles in 120 s with less than 5 % overshoot.

    Eq. 5.15's P law settles in 166 s at best here; with the relative-speed term (K19, T_xi_d 25 s)
    the linear design model settles in 120 s (OS 2.4 %), the nonlinear follower (xi_step, the
    command's rate limiter opened so the loop sees the step) in 126.9 s (OS 1.0 %): within 10 %."""
    import control as ct

    from configs import config_with
    cfg = config_with(tmp_path_factory.mktemp("xi_open"), "autopilot.yaml",
                      "xi_command_rate_m_s: 1.0 ", "xi_command_rate_m_s: 1000.0 ")
    path, stats = record("xi_step", str(tmp_path_factory.mktemp("xi_step") / "xi_step.mcap"), config=str(cfg))
    assert not stats["stopped"]
    t, S = read_topics(path, ["/follower/separation"])["/follower/separation"]
    step_at = 320.0                                      # config/scenarios/xi_step.yaml
    xi0 = S["xi_b"][t <= step_at][-1]
    after = t >= step_at
    info = ct.step_info((S["xi_b"][after] - xi0) / (11.0 - xi0), t[after] - step_at, final_output=1.0,
                        SettlingTimeThreshold=0.05)
    assert abs(info["SettlingTime"] - 120.0) <= 12.0 and info["Overshoot"] < 5.0
