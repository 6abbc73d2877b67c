"""Extremum seeking in still air (experiments E1b, E2, E3 of docs/extremum-seeking.md; thesis §7.3-7.4, App. B.3).

E1b are the tuning starts 0.3 b from the optimum (es_tuning_a/b/c, L2299), E2 the 20 s dither and E3
the 30 s dither, both approaching from below (es_dither20, es_below; App. B, L2375, L2408). E1 itself
is in tests/test_closed_loop.py. The runs are recorded once, two at a time, and read back from their
recordings with `fflight report` logic.
"""
import numpy as np
import pytest

from fflight_ros.sim.report import SUMMARY_TOPICS, read_topics

from runs import assert_in_e1_box, assert_saving_at_most_the_trim, record_all, summary

TUNING = ("es_tuning_a", "es_tuning_b", "es_tuning_c")
#: still-air starts the ES was not tuned on: (1.2, -0.35) and (1.3, 0.2)
HELD_OUT = ("es_heldout_a", "es_heldout_b")
#: converged within (E1b: the thesis' 230 s over half a span plus its 270 s synchronisation, L2384-L2395;
#: the held-out starts: E4's bound, as their light-turbulence twins in test_es_experiments.py)
CONVERGED_BY_S = {"es_tuning_a": 500.0, "es_tuning_b": 500.0, "es_tuning_c": 500.0, "es_dither20": 500.0,
                  "es_below": 500.0, "es_heldout_a": 700.0, "es_heldout_b": 700.0}
DIFF_THRUST_LIMIT = 0.10        # delta_T limit of the ES runs (L2410)

#: what these tests read: the report's topics and the ES status
ES_TOPICS = (*SUMMARY_TOPICS, "/follower/es_status")

@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Every still-air start over its scenario's whole duration (the tuning starts 1200 s, the others 1500 s)."""
    names = (*TUNING, "es_dither20", "es_below", *HELD_OUT)
    recorded = record_all(list(names), tmp_path_factory.mktemp("es_still_air"), topics=ES_TOPICS)
    return {k: path for k, (path, _) in recorded.items()}


def _distance_from_optimum(path):
    """|(eta, zeta) - (1, 0)| [b] of the flown separation, each tick."""
    _, S = read_topics(path, ["/follower/separation"])["/follower/separation"]
    return np.hypot(S["eta_b"] - 1.0, S["zeta_b"])


def _assert_stopped_in_box(path, name):
    """E1's end state (V6, V7, V11, V13; L2375-L2412): stopped in eta [0.98, 1.15], |zeta| <= 0.15 within its
    stated time, never in the inner wake, no aileron saturation, delta_T within its 10 %, the saving at most
    the least-thrust trim's where it stopped; the report."""
    rep = summary(path)
    assert rep["controlled"] and rep["es_converged"] and rep["es_final_mode"] == "optimum_hold"
    assert rep["es_converged_at_s"] <= CONVERGED_BY_S[name]
    assert_in_e1_box(rep)
    assert rep["eta_min_b"] >= 1.0 and rep["aileron_saturated_pct"] == 0.0
    assert rep["diff_thrust_mean_kN"] <= DIFF_THRUST_LIMIT * rep["follower_thrust_mean_kN"] + 1e-6
    assert_saving_at_most_the_trim(rep)
    return rep


@pytest.mark.parametrize("name", HELD_OUT)
def test_held_out_still_air_starts_save_as_e4(runs, name):
    """Starts not used for tuning, in still air: stopped in E1's box within 700 s, saving at least E4's
    23.7 % (the thesis' 25 % in light turbulence, L2438, less the hold's margin)."""
    rep = _assert_stopped_in_box(runs[name], name)
    assert rep["es_thrust_saving_pct"] >= 23.7


def _final_mean_pitch(path):
    """The one-period mean pitch [deg] at the end of the run (V6: below Table 7.1's 3.9 deg once stopped)."""
    _, E = read_topics(path, ["/follower/es_status"], summary(path)["duration_s"] - 1.0)["/follower/es_status"]
    return float(E["pitch_mean_deg"][-1])


@pytest.mark.parametrize("name", TUNING)
def test_tuning_starts_converge_without_divergence(runs, name):
    """E1b (L2299): from 0.3 b off the optimum the ES stops in E1's box, and the follower never strays
    further from (1, 0) than it started plus the dither it flies (about 0.02 b realised, L2375)."""
    _assert_stopped_in_box(runs[name], name)
    d = _distance_from_optimum(runs[name])
    assert d.max() <= d[0] + 0.05, (d[0], d.max())


def test_below_mirrors_nominal(runs):
    """E3 (App. B, L2375): approaching from below, the 30 s ES ends as E1 does from above (V6-V8: in the
    box, mean pitch below 3.9 deg, saving 25 +/- 3.5 points after convergence)."""
    rep = _assert_stopped_in_box(runs["es_below"], "es_below")
    assert 21.5 <= rep["es_thrust_saving_pct"] <= 28.5
    assert _final_mean_pitch(runs["es_below"]) < 3.9


def _active(path):
    """(engaged, converged) [s]: the ES left `approach`, and first reached `optimum_hold`."""
    t, E = read_topics(path, ["/follower/es_status"])["/follower/es_status"]
    engaged = t[np.flatnonzero(E["mode"] != "approach")[0]]
    return float(engaged), summary(path)["es_converged_at_s"]


def test_faster_dither_converges_sooner_with_more_surface_work(runs):
    """E2 against E3 (V16, L2408): from the same side, the 20 s dither converges sooner than the 30 s one
    and works the aileron and elevator harder while it seeks; it too stops in E1's box (V6, V7)."""
    _assert_stopped_in_box(runs["es_dither20"], "es_dither20")
    assert _final_mean_pitch(runs["es_dither20"]) < 3.9
    (on2, at2), (on3, at3) = _active(runs["es_dither20"]), _active(runs["es_below"])
    assert at2 - on2 < at3 - on3, (at2 - on2, at3 - on3)
    seek2, seek3 = summary(runs["es_dither20"], on2, at2), summary(runs["es_below"], on3, at3)
    assert seek2["aileron_std_deg"] > seek3["aileron_std_deg"]
    assert seek2["elevator_std_deg"] > seek3["elevator_std_deg"]


def test_report_draws_the_search(runs, tmp_path, capsys):
    """`fflight report RUN --plots DIR` adds the ES's path and signals for a run with ES (Figs. 7.11-7.17):
    the path drawn is the recorded separations tick for tick, with the start, the stop and the band-pass
    redrawn from the recorded objective (zero before the ES engaged, then the dither's wave)."""
    from matplotlib.image import imread

    from fflight_ros.cli import main
    from fflight_ros.sim.report import es_figures

    path = runs["es_below"]
    assert main(["report", str(path), "--plots", str(tmp_path)]) == 0
    for name in ("es_path.png", "es_signals.png"):
        image = imread(tmp_path / name)
        assert image.shape[0] >= 600 and image.shape[1] >= 800
        assert len(np.unique(image[..., :3].reshape(-1, 3), axis=0)) > 16     # drawn, not blank
    assert "es_path.png" in capsys.readouterr().err

    data = read_topics(path)
    _, S = data["/follower/separation"]
    figures = dict(es_figures(data, grid=(np.array([1.0, 1.5]), np.array([-0.5, 0.5]))))
    lines = {ln.get_label(): ln.get_xydata() for ln in figures["es_path.png"].axes[0].lines}
    np.testing.assert_array_equal(lines["flown path"], np.column_stack([S["eta_b"], S["zeta_b"]]))
    np.testing.assert_array_equal(lines["start"], [[S["eta_b"][0], S["zeta_b"][0]]])
    stop = lines["ES stop"][0]
    assert 1.0 <= stop[0] <= 1.15 and abs(stop[1]) <= 0.15
    te, E = data["/follower/es_status"]
    band, = [ln.get_ydata() for a in figures["es_signals.png"].axes for ln in a.lines
             if ln.get_label().startswith("band-passed")]
    engaged = E["mode"] != "approach"
    assert np.isnan(band[~engaged]).all() and np.isfinite(band[engaged]).all()
    assert 0.005 < np.max(np.abs(band[engaged])) < 0.1
