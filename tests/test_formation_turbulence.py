"""Tables 6.1 and 6.2 (thesis §6.3, L2091-L2141): formation-hold 15 minutes in light and moderate
turbulence, seeds 1-3, every entry of Table 6.1's (1, 0) rows and of Table 6.2.

An entry is within a factor of two of the thesis', or it is one of KNOWN_DEVIATIONS, asserted at its
measured ratio so that a change is noticed; docs/controller-design.md "Known deviations" gives each
one's cause and the measurement that shows it. The ratios are those `fflight report RUN --table T`
prints (sim/thesis_tables.py).
"""
import pytest

from fflight_ros.sim.report import SUMMARY_TOPICS, recording_metadata
from fflight_ros.sim.thesis_tables import table_rows

from configs import air_data_sideslip_config
from runs import record_all, summary

SEEDS = (1, 2, 3)
LEADER_TRIM_KN = 175.81  # Table 4.1 Cond. One (L969)

#: table -> its rows' scenarios: Table 6.1 at (1, 0) (hold_light has delta_T <= 25 %, the 26 % of
#: L2072; docs K13); Table 6.2 at (1.25, 0) and (2, 0), moderate turbulence, by filter mode
TABLES = {
    "6.1": ("hold_light", "hold_moderate"),
    "6.2": ("hold_moderate_eta125_no_cf", "hold_moderate_eta125_rudder", "hold_moderate_eta125",
            "hold_moderate_eta200_no_cf", "hold_moderate_eta200_rudder", "hold_moderate_eta200"),
}

#: (table, scenario, entry) -> (lowest, highest) ratio to the thesis over seeds 1-3, as measured
#: (`fflight run SCENARIO --in-process --seed N`) with a margin of about 10 %
KNOWN_DEVIATIONS = {
    # eta: the sideslip blend (K17; with air-data sideslip 0.69 at (2, 0))
    ("6.1", "hold_moderate", "eta_std_b"): (0.29, 0.47),  # 0.332-0.425
    ("6.2", "hold_moderate_eta125_no_cf", "eta_std_b"): (0.20, 0.29),  # 0.227-0.259
    ("6.2", "hold_moderate_eta125_rudder", "eta_std_b"): (0.23, 0.34),  # 0.263-0.309
    ("6.2", "hold_moderate_eta125", "eta_std_b"): (0.25, 0.38),  # 0.283-0.340
    ("6.2", "hold_moderate_eta200_no_cf", "eta_std_b"): (0.19, 0.27),  # 0.217-0.241
    ("6.2", "hold_moderate_eta200_rudder", "eta_std_b"): (0.20, 0.29),  # 0.231-0.260
    ("6.2", "hold_moderate_eta200", "eta_std_b"): (0.20, 0.29),  # 0.231-0.260
    # zeta: the thesis' pitch damper answers the gust rates (Table 5.2's altitude; 0.93 with them fed back)
    ("6.1", "hold_moderate", "zeta_std_b"): (0.44, 0.57),  # 0.492-0.518
    ("6.2", "hold_moderate_eta125_no_cf", "zeta_std_b"): (0.44, 0.58),  # 0.497-0.526
    ("6.2", "hold_moderate_eta125_rudder", "zeta_std_b"): (0.44, 0.58),  # 0.496-0.525
    ("6.2", "hold_moderate_eta125", "zeta_std_b"): (0.44, 0.58),  # 0.490-0.520
    # xi in light turbulence: the thesis' light xi grows 4x toward the wake, this model's 1.2x (at (2, 0) 0.82)
    ("6.1", "hold_light", "xi_std_b"): (0.21, 0.30),  # 0.244-0.269
    # aileron away from the inner wake: the thesis' roll-rate feedback answers the gust rates (2.4x with them
    # fed back)
    ("6.2", "hold_moderate_eta125_rudder", "aileron_std_deg"): (0.43, 0.55),  # 0.481-0.499
    ("6.2", "hold_moderate_eta125", "aileron_std_deg"): (0.42, 0.55),  # 0.475-0.492
    ("6.2", "hold_moderate_eta200_no_cf", "aileron_std_deg"): (0.37, 0.47),  # 0.413-0.427
    ("6.2", "hold_moderate_eta200_rudder", "aileron_std_deg"): (0.30, 0.39),  # 0.336-0.347
    ("6.2", "hold_moderate_eta200", "aileron_std_deg"): (0.30, 0.39),  # 0.335-0.346
    # rudder: the gust rates and the sideslip blend (0.92 with the gust rates fed back; 0.25 with air data)
    ("6.1", "hold_light", "rudder_std_deg"): (0.09, 0.13),  # 0.108-0.114
    ("6.1", "hold_moderate", "rudder_std_deg"): (0.09, 0.14),  # 0.110-0.121
    ("6.2", "hold_moderate_eta125_no_cf", "rudder_std_deg"): (0.07, 0.10),  # 0.083-0.084
    ("6.2", "hold_moderate_eta125_rudder", "rudder_std_deg"): (0.06, 0.08),  # 0.067-0.068
    ("6.2", "hold_moderate_eta125", "rudder_std_deg"): (0.06, 0.08),  # 0.067-0.068
    ("6.2", "hold_moderate_eta200_no_cf", "rudder_std_deg"): (0.06, 0.09),  # 0.075-0.076
    ("6.2", "hold_moderate_eta200_rudder", "rudder_std_deg"): (0.05, 0.07),  # 0.059-0.060
    ("6.2", "hold_moderate_eta200", "rudder_std_deg"): (0.05, 0.07),  # 0.059-0.060
    # delta_T: on its limit at (1, 0), a fraction of the thrust command, it follows the thrust; at (2, 0),
    # inside it, it does not, and the thesis' follows its thrust at every row
    ("6.1", "hold_light", "diff_thrust_std_kN"): (3.69, 4.94),  # 4.105-4.485
    ("6.1", "hold_moderate", "diff_thrust_std_kN"): (2.05, 2.85),  # 2.281-2.582
    ("6.2", "hold_moderate_eta200", "diff_thrust_std_kN"): (0.10, 0.15),  # 0.120-0.129
}

#: the runs that show the causes: 5 minutes of seed 1 each
CAUSE_S = 300.0


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """key -> (path, stats): SCENARIO_SEED for the 15-minute runs, and the cause runs, two at a time."""
    jobs = {f"{name}_{seed}": (name, {"seed": seed}) for names in TABLES.values() for name in names
            for seed in SEEDS}
    jobs["hold_moderate_no_cf_1"] = ("hold_moderate_no_cf", None)
    jobs["eta200_air_data"] = ("hold_moderate_eta200", {"duration_s": CAUSE_S},
                               str(air_data_sideslip_config(tmp_path_factory.mktemp("air_data"))))
    jobs["light_states"] = ("hold_light", {"duration_s": CAUSE_S, "gust_injection": "states"})
    jobs["light_eta200"] = ("hold_light_eta200", None)
    return record_all(jobs, tmp_path_factory.mktemp("tables_6"), topics=SUMMARY_TOPICS)


def _rows(table, path):
    return table_rows(table, summary(path), recording_metadata(path)["fflight"])


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("table, name", [(t, n) for t, names in TABLES.items() for n in names])
def test_every_entry(runs, table, name, seed):
    path, stats = runs[f"{name}_{seed}"]
    assert not stats["stopped"] and stats["ticks"] == 45000
    for row in _rows(table, path):
        lo, hi = KNOWN_DEVIATIONS.get((table, name, row["entry"]), (0.5, 2.0))
        assert lo <= row["ratio"] <= hi, (table, name, seed, row)


def test_deviations_are_deviations():
    """A listed deviation reaches outside the factor of two: one that came back within it is listed no longer."""
    for key, (lo, hi) in KNOWN_DEVIATIONS.items():
        assert lo < 0.5 or hi > 2.0, key


def test_hold_light_headline(runs):
    """L2158-L2162: follower ~130 kN against the leader's 175.8 kN (26 % +/- 3), fuel 2.21 vs 2.91 (24 % +/- 3)."""
    path, _ = runs["hold_light_1"]
    rep = summary(path)
    assert rep["leader_thrust_mean_kN"] == pytest.approx(LEADER_TRIM_KN, abs=0.2)
    assert abs(rep["thrust_saving_pct"] - 26.0) <= 3.0
    assert abs(rep["fuel_saving_pct"] - 24.0) <= 3.0
    assert rep["leader_fuel_mean_kg_s"] == pytest.approx(2.91, abs=0.01)
    assert rep["beta_max_deg"] < 1.5 and rep["aileron_saturated_pct"] == 0.0
    # Table 6.1 light, (1, 0): separation standard deviations below 0.01 b (L2110)
    assert max(rep["eta_std_b"], rep["zeta_std_b"], rep["xi_std_b"]) < 0.01


def test_moderate_turbulence_filter_keeps_control(runs):
    """L2141: at (1, 0) in moderate turbulence the follower without the filter cannot be controlled:
    it is stopped, or thrown through the inner wake past the leader's centreline (eta < 0) with the
    aileron saturated over a quarter of the time. With the rudder and differential-thrust filters
    (delta_T <= 10 %) it stays controllable for the 15 minutes of Table 6.1 (seeds 1-3), outside
    0.9 b (L2114).
    """
    path_without, without = runs["hold_moderate_no_cf_1"]
    rep_without = summary(path_without)
    assert without["stopped"] or rep_without["eta_min_b"] < 0.0
    assert rep_without["aileron_saturated_pct"] > 25.0
    for seed in SEEDS:
        rep = summary(runs[f"hold_moderate_{seed}"][0])
        assert rep["eta_min_b"] > 0.9, seed
        # on its limit 5.8-8.5 % of the time: the roll observer's gust work (docs/controller-design.md
        # K18); Table 6.1's own 10.1 deg standard deviation puts about 5 % of a Gaussian aileron beyond
        # the 20 deg limit
        assert 5.0 <= rep["aileron_saturated_pct"] <= 10.0, seed


def _ratios(table, path):
    return {row["entry"]: row["ratio"] for row in _rows(table, path)}


def test_air_data_sideslip_gives_the_thesis_eta(runs):
    """The cause of the eta deviation: with the law on air-data sideslip (K17's blend off) the follower
    at (2, 0) in moderate turbulence moves as the thesis' does (measured 0.69 of Table 6.2 over these
    5 minutes of seed 1, against 0.28 with the blend), and its rudder works 4x harder (0.25, against 0.06)."""
    path, stats = runs["eta200_air_data"]
    assert not stats["stopped"]
    r = _ratios("6.2", path)
    assert 0.5 <= r["eta_std_b"] <= 2.0, r
    assert 0.18 <= r["rudder_std_deg"] <= 0.35, r


def test_gust_rates_fed_back_give_the_thesis_rudder_and_zeta(runs):
    """The cause of the rudder, zeta and aileron deviations: with the gusts superimposed on the fed-back
    states (L916 read literally, gust_injection 'states'; moderate turbulence is lost so, Table 5.2's
    test) the follower at (1, 0) in light turbulence gives the thesis' rudder and zeta (measured 0.92
    and 0.93 of Table 6.1 over these 5 minutes of seed 1, against 0.11 and 0.52 without) and 2.4x the
    aileron (3.15 against 1.30)."""
    path, stats = runs["light_states"]
    assert not stats["stopped"]
    r = _ratios("6.1", path)
    assert 0.5 <= r["rudder_std_deg"] <= 2.0 and 0.5 <= r["zeta_std_b"] <= 2.0, r
    assert 2.5 <= r["aileron_std_deg"] <= 3.8, r


def test_light_xi_deviation_is_the_thesis_growth_toward_the_wake(runs):
    """The cause of the light xi deviation at (1, 0): the thesis' light xi grows 4x from (2, 0) to (1, 0)
    (Table 6.1: 0.002 -> 0.008 b) with its eta, zeta and thrust the same at both, where its moderate
    xi grows 1.32x (0.057 -> 0.075). This model's light xi is the thesis' at (2, 0) (measured 0.82,
    seed 1, 15 minutes) and grows as the thesis' moderate one does (measured 1.25x): the deviation is
    a component of the thesis' light xi that grows toward the wake and not with the turbulence."""
    from fflight_ros.sim.thesis_tables import TABLE_6_1

    def growth(level):
        return TABLE_6_1[level][(1.0, 0.0)]["xi_std_b"] / TABLE_6_1[level][(2.0, 0.0)]["xi_std_b"]
    assert growth("light") >= 3.5 and growth("moderate") <= 1.4
    path, stats = runs["light_eta200"]
    assert not stats["stopped"]
    assert 0.5 <= _ratios("6.1", path)["xi_std_b"] <= 2.0
    ours = summary(runs["hold_light_1"][0])["xi_std_b"] / summary(path)["xi_std_b"]
    assert 1.1 <= ours <= 1.45, ours


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name, fraction", [("hold_light", 0.25), ("hold_moderate", 0.10)])
def test_differential_thrust_on_its_limit_follows_the_thrust(runs, name, fraction, seed):
    """The cause of the delta_T deviation at (1, 0): delta_T sits on its limit, a fraction of the thrust
    command (config/scenarios, K13), so its standard deviation is that fraction of the thrust's
    (measured within 3 %); the thesis' 0.070 / 1.009 kN are 0.04 / 0.03 of its thrust's."""
    rep = summary(runs[f"{name}_{seed}"][0])
    assert rep["diff_thrust_mean_kN"] == pytest.approx(fraction * rep["follower_thrust_mean_kN"], rel=0.01)
    assert rep["diff_thrust_std_kN"] == pytest.approx(fraction * rep["follower_thrust_std_kN"], rel=0.05)


@pytest.mark.parametrize("seed", SEEDS)
def test_differential_thrust_off_its_limit_does_not_follow_the_thrust(runs, seed):
    """The delta_T deviation at (2, 0): inside its limit delta_T is the filter's low-passed roll demand and
    does not move with the thrust (correlation 0.04, seed 1); the thesis' delta_T moves with its thrust at
    every row, its standard deviation 0.029-0.043 of the thrust's at (1, 0) and (2, 0) in light and
    moderate turbulence alike, though their thrust's differ 20x (Table 6.1)."""
    import numpy as np

    from fflight_ros.sim.report import read_topics
    from fflight_ros.sim.thesis_tables import TABLE_6_1
    shares = [row["diff_thrust_std_kN"] / row["follower_thrust_std_kN"]
              for level in ("light", "moderate") for point, row in TABLE_6_1[level].items() if point[1] == 0.0
              and point[0] in (1.0, 2.0)]
    assert all(0.025 <= s <= 0.045 for s in shares), shares
    _, F = read_topics(runs[f"hold_moderate_eta200_{seed}"][0], ["/follower/state"])["/follower/state"]
    assert abs(np.corrcoef(F["thrust_n"], F["diff_thrust_n"])[0, 1]) < 0.2
