"""Air-to-air link faults in closed loop (docs/faults.md): the follower stays controlled and out of the
inner wake (eta >= 1 at every tick), and the recording shows the fault and the reaction.

The four scenarios run once each, two at a time, in-process and recorded; the checks read the recordings.
"""
import numpy as np
import pytest

from fflight_ros.sim.report import SUMMARY_TOPICS, read_topics

from runs import assert_in_e1_box, record_all, summary

SCENARIOS = ("link_latency", "link_dropouts", "link_blackout", "link_loss")
SAFE_ETA_B = 1.5       # config/link.yaml retreat.safe_eta_b
MARGIN_B = 0.2         # config/link.yaml retreat.margin_b: the retreat commands SAFE_ETA_B + MARGIN_B
REACH_S = 60.0         # the follower itself beyond SAFE_ETA_B this long after the loss is declared (docs/faults.md)
LOST_AFTER_S = 1.0     # config/link.yaml receiver.lost_after_s
RECOVERED_AFTER_S = 3.0
#: what the link tests read besides the report's topics
LINK_TOPICS = ("/follower/separation_command", "/follower/es_status", "/follower/link_diagnostics",
               "/link/leader_state")
FAULT_AT_S = 420.0     # link_blackout (5 s) and link_loss: after the ES stopped at the optimum (269 s)
CONVERGED_BY_S = 700.0  # the light-turbulence runs converge within E4's bound (tests/test_es_experiments.py)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    # every run over its scenario's whole duration
    jobs = {n: (n, None) for n in SCENARIOS}
    topics = (*SUMMARY_TOPICS, *LINK_TOPICS)
    return {n: path for n, (path, _) in record_all(jobs, tmp_path_factory.mktemp("faults"), topics=topics).items()}


def _topics(path):
    return read_topics(path, ["/follower/separation", *LINK_TOPICS])


@pytest.mark.parametrize("name", SCENARIOS)
def test_follower_stays_controlled_and_out_of_the_inner_wake(runs, name):
    rep = summary(runs[name])
    assert rep["controlled"] and rep["stopped"] == "", name
    assert rep["eta_min_b"] >= 1.0, name
    assert rep["aileron_saturated_pct"] == 0.0


def test_latency_is_dead_reckoned_and_seeking_converges(runs):
    """200-260 ms old leader states, light turbulence: the ES still finds the optimum (E1's box, V-targets),
    within E4's 700 s."""
    rep = summary(runs["link_latency"])
    assert rep["link_max_data_age_s"] == pytest.approx(0.26) and rep["link_lost_s"] == 0.0
    assert rep["link_rejected_stale"] > 0                     # jitter reorders; late ones refused
    assert rep["es_converged"] and rep["es_converged_at_s"] <= CONVERGED_BY_S
    assert_in_e1_box(rep)


def test_dropouts_and_corruption_are_rejected_never_used(runs):
    rep = summary(runs["link_dropouts"])
    d = _topics(runs["link_dropouts"])
    _, L = d["/link/leader_state"]
    _, D = d["/follower/link_diagnostics"]
    delivered = L["received"].astype(bool)
    assert 100.0 - 100.0 * delivered.mean() == pytest.approx(rep["link_missing_pct"], abs=1e-9)
    assert 20.0 < rep["link_missing_pct"] < 22.5                          # 20 % random plus the bursts
    corrupt = np.isin(L["fault"], ("corrupt_nan", "corrupt_range")) & delivered
    nan = np.isnan(np.column_stack([L[k] for k in L if k.startswith("leader.") and L[k].dtype != object]))
    assert rep["link_rejected_nonfinite"] == int(nan.any(axis=1).sum()) > 0
    assert rep["link_rejected_range"] >= int((L["fault"] == "corrupt_range").sum()) > 0
    assert not D["accepted"][corrupt].any()                               # no corrupt frame fed a controller
    assert rep["link_lost_s"] == 0.0                                      # 0.4 s bursts are dead-reckoned
    assert rep["es_converged"] and rep["es_converged_at_s"] <= CONVERGED_BY_S


def test_blackout_at_the_optimum_stops_seeking_retreats_and_resumes(runs):
    d = _topics(runs["link_blackout"])
    t, D = d["/follower/link_diagnostics"]
    te, E = d["/follower/es_status"]
    tc, C = d["/follower/separation_command"]
    _, L = d["/link/leader_state"]
    assert set(L["fault"][(t >= FAULT_AT_S) & (t < FAULT_AT_S + 5.0)]) == {"blackout"}
    lost = np.isin(D["status"], ("lost", "recovering"))
    assert t[lost][0] == pytest.approx(FAULT_AT_S + LOST_AFTER_S)        # the last state is of 419.98 s
    assert t[lost][-1] == pytest.approx(FAULT_AT_S + 5.0 + RECOVERED_AFTER_S - 0.02)
    assert E["mode"][te < FAULT_AT_S][-1] == "optimum_hold"               # it was at the optimum
    # the ES sees the receiver's status one tick later; while lost it commands the safe separation
    retreating = E["mode"] == "link_lost"
    assert te[retreating][0] == pytest.approx(t[lost][0] + 0.02) and retreating.sum() == lost.sum()
    assert (C["eta_b"][retreating] >= SAFE_ETA_B).all()
    after = E["mode"][te > FAULT_AT_S + 10.0]
    assert "link_lost" not in after and "phase_sync" in after             # resumed: a fresh ES engaged again
    rep = summary(runs["link_blackout"], 640.0, 700.0)
    assert 0.98 <= rep["eta_mean_b"] <= 1.15 and abs(rep["zeta_mean_b"]) <= 0.15


def test_permanent_loss_holds_a_safe_separation(runs):
    d = _topics(runs["link_loss"])
    t, D = d["/follower/link_diagnostics"]
    te, E = d["/follower/es_status"]
    ts, S = d["/follower/separation"]
    tc, C = d["/follower/separation_command"]
    lost_at = FAULT_AT_S + LOST_AFTER_S
    assert set(D["status"][t >= lost_at]) == {"lost"} and set(E["mode"][te >= lost_at + 0.02]) == {"link_lost"}
    assert set(C["eta_b"][tc >= lost_at + 0.02]) == {SAFE_ETA_B + MARGIN_B}
    # the follower itself (the true separation, not the dead-reckoned one) crosses the safe boundary
    # within REACH_S of the loss and stays beyond it to the end: the link never comes back
    crossed = ts[(ts >= lost_at) & (S["eta_b"] >= SAFE_ETA_B)][0]
    assert crossed <= lost_at + REACH_S and (S["eta_b"][ts >= crossed] >= SAFE_ETA_B).all()
    rep = summary(runs["link_loss"], 540.0, 600.0)      # two minutes after the loss, on dead reckoning alone
    # outside the strong wake, closing in on the command (the cross-track loop's tail): from 1.661 b at 540 s
    # it reaches the command by 600 s (1.7017 b; the wake's roll trim, small out there, stays on the
    # aileron's steady share, docs/extremum-seeking.md S14), overshooting it by at most 0.005 b (0.3 m; a
    # 1000 s run peaks at 1.7044 b at 640 s and settles on 1.700 b)
    command = SAFE_ETA_B + MARGIN_B
    window = S["eta_b"][(ts >= 540.0) & (ts <= 600.0)]
    assert SAFE_ETA_B < rep["eta_mean_b"] < command and SAFE_ETA_B < window.min()
    assert abs(window[-1] - command) < 0.005 and window.max() <= command + 0.005
    # xi: out of the wake the follower needs 36 kN more thrust (133 -> 169 kN); xi-hold (120 s,
    # docs/controller-design.md K19) lets it fall back 0.511 b (30.5 m) while it moves out, and recover. As
    # measured, so that a change is noticed: from the 1.012 b hold with the wake's roll on the aileron's steady
    # share the follower leaves the wake 2-3 s sooner than with the thesis' filter (0.500 b, from 1.016 b)
    assert S["xi_b"][ts >= lost_at].max() - 10.0 == pytest.approx(0.511, abs=0.005)
    assert abs(rep["xi_mean_b"] - 10.0) < 0.2
    assert rep["controlled"] and rep["link_final_status"] == "lost"
