"""Table 5.2 (thesis §5.4, L1714-L1727): the conventional controllers 15 minutes in light,
moderate and severe turbulence, seeds 1-3, every entry of the table.

An entry is within a factor of two of the thesis' (three in severe turbulence, where the thesis'
own controllers "struggled", L1741), or it is one of KNOWN_DEVIATIONS, asserted at its measured
ratio so that a change is noticed; docs/controller-design.md "Known deviations" gives each one's
cause and the measurement that shows it.
"""
import json
import math

import numpy as np
import pytest

from fflight_ros.cli import main
from fflight_ros.sim.components import LOSS_OF_CONTROL_BANK_DEG
from fflight_ros.sim.report import SUMMARY_TOPICS, read_topics
from fflight_ros.sim.thesis_tables import TABLE_5_2

from configs import air_data_sideslip_config
from runs import record_all, summary

SEEDS = (1, 2, 3)
LEVELS = ("light", "moderate", "severe")

FACTOR = {"light": 2.0, "moderate": 2.0, "severe": 3.0}

#: (key, level) -> (lowest, highest) ratio to the thesis over seeds 1-3, as measured
#: (`fflight run conventional_LEVEL --in-process --seed N`) with a margin of about 10 %.
#: Altitude, aileron and elevator: the thesis' rate feedback sees the gust rates (L916, gust_injection
#: 'states'); rudder in moderate and severe turbulence: the sideslip blend (K17).
KNOWN_DEVIATIONS = {
    ("leader_altitude_std_b", "light"): (0.43, 0.56),          # measured 0.48-0.51
    ("leader_altitude_std_b", "moderate"): (0.42, 0.55),       # 0.47-0.50
    ("leader_aileron_std_deg", "light"): (0.26, 0.36),         # 0.29-0.32
    ("leader_aileron_std_deg", "moderate"): (0.25, 0.35),      # 0.28-0.31
    ("leader_elevator_std_deg", "light"): (0.25, 0.32),        # 0.28-0.29
    ("leader_elevator_std_deg", "moderate"): (0.25, 0.31),     # 0.28
    ("leader_elevator_std_deg", "severe"): (0.28, 0.34),       # 0.31
    ("leader_rudder_std_deg", "moderate"): (0.20, 0.27),       # 0.23-0.24
    ("leader_rudder_std_deg", "severe"): (0.07, 0.09),         # 0.08
}


#: the runs that show the causes: 5 minutes of seed 1 each
CAUSE_S = 300.0


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """key -> (path, stats): (level, seed) for the 15-minute runs, and the cause runs, two at a time."""
    jobs = {(level, seed): (f"conventional_{level}", {"seed": seed}) for level in LEVELS for seed in SEEDS}
    short = {"duration_s": CAUSE_S}
    jobs.update({"light_states": ("conventional_light_states", short),
                 "moderate_states": ("conventional_moderate_states", short),
                 "moderate_air_data": ("conventional_moderate", short,
                                       str(air_data_sideslip_config(tmp_path_factory.mktemp("air_data"))))})
    named = {f"{k[0]}_{k[1]}" if isinstance(k, tuple) else k: job for k, job in jobs.items()}
    recorded = record_all(named, tmp_path_factory.mktemp("table_5_2"), topics=SUMMARY_TOPICS)
    return lambda *key: recorded["_".join(map(str, key))]


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("level", LEVELS)
def test_fifteen_minutes_under_control(runs, level, seed):
    """Every level is flown the 15 minutes of L1727 with the leader's bank inside the loss-of-control
    limit at every tick (severe too: the thesis' controllers struggled but kept the aircraft, L1741)."""
    path, stats = runs(level, seed)
    assert not stats["stopped"] and stats["ticks"] == 45000
    _, leader = read_topics(path, ["/leader/state"])["/leader/state"]
    assert math.degrees(np.abs(leader["phi_rad"]).max()) < LOSS_OF_CONTROL_BANK_DEG


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("level", LEVELS)
def test_table_5_2_every_entry(runs, level, seed):
    path, _ = runs(level, seed)
    rep = summary(path)
    for key, row in TABLE_5_2.items():
        ratio = rep[key] / row[level]
        lo, hi = KNOWN_DEVIATIONS.get((key, level), (1.0 / FACTOR[level], FACTOR[level]))
        assert lo <= ratio <= hi, (key, level, seed, rep[key], row[level], round(ratio, 3))


def test_deviations_are_deviations():
    """A listed deviation reaches outside the table's factor: one that came back within it is listed no longer."""
    for (key, level), (lo, hi) in KNOWN_DEVIATIONS.items():
        assert lo < 1.0 / FACTOR[level] or hi > FACTOR[level], (key, level)


def _ratios(rep, level):
    return {key: rep[key] / row[level] for key, row in TABLE_5_2.items()}


def test_gust_rates_fed_back_give_the_thesis_surfaces(runs):
    """The cause of the altitude, aileron and elevator deviations: with the gusts superimposed on the
    fed-back states (L916 read literally, gust_injection 'states') light turbulence gives the thesis'
    altitude, aileron and elevator (measured 0.74-0.77, 0.71-0.73, 1.08-1.10 over 15 minutes, seeds
    1-3; 0.79, 0.75, 1.07 over these 5 minutes of seed 1), but the rudder 8x the table's, and
    moderate turbulence, which the thesis flew, is lost."""
    path, stats = runs("light_states")
    assert not stats["stopped"]
    r = _ratios(summary(path), "light")
    for key in ("leader_altitude_std_b", "leader_aileron_std_deg", "leader_elevator_std_deg"):
        assert 0.65 <= r[key] <= 1.25, (key, r[key])
    assert r["leader_rudder_std_deg"] > 6.0
    _, lost = runs("moderate_states")
    assert lost["stopped"]          # seed 1: the formation is lost at 99 s (xi 0.98 b)


def test_air_data_sideslip_gives_the_thesis_rudder(runs):
    """The cause of the rudder deviation in moderate turbulence: with the blend off the rudder answers
    the gusts' sideslip as the thesis' does (measured 1.13 of Table 5.2 over 15 minutes of seed 1,
    1.14 over these 5 minutes), and the aileron stays where the blend has it (0.29)."""
    path, stats = runs("moderate_air_data")
    assert not stats["stopped"]
    r = _ratios(summary(path), "moderate")
    assert 0.8 <= r["leader_rudder_std_deg"] <= 1.5, r["leader_rudder_std_deg"]
    lo, hi = KNOWN_DEVIATIONS[("leader_aileron_std_deg", "moderate")]
    assert lo <= r["leader_aileron_std_deg"] <= hi


def test_report_table_view(runs, capsys):
    """`fflight report RUN --table 5.2` prints each entry of the run's level: thesis, run, ratio."""
    path, _ = runs("severe", 1)
    assert main(["report", str(path), "--table", "5.2", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    rep = summary(path)
    assert [r["entry"] for r in rows] == list(TABLE_5_2)
    for r in rows:
        assert r["thesis"] == TABLE_5_2[r["entry"]]["severe"] and r["run"] == rep[r["entry"]]
        assert r["ratio"] == pytest.approx(r["run"] / r["thesis"], rel=1e-12)
