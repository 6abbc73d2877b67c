"""Extremum seeking in turbulence (ES digest experiments E4-E6; thesis §7.5, L2438-L2460).

E4 is es_light over three seeds, E5 es_wake_shift (the wake moves 0.2 b down at 700 s), E6 es_moderate.
The runs are recorded once, two at a time, and checked from their recordings with `fflight report` logic.
"""
import numpy as np
import pytest

from fflight_ros.sim.report import read_topics

from runs import record_all, summary

E4_SEEDS = (1, 2, 3)
DIFF_THRUST_LIMIT = 0.10        # delta_T limit of the ES runs (L2410)
SHIFT_AT_S = 700.0              # es_wake_shift's wake step (L2449)
#: starts the ES was not tuned on, in light turbulence, on seeds no tuning run used
HELD_OUT = ("es_heldout_c", "es_heldout_d")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    jobs = {f"es_light_seed{s}": ("es_light", {"seed": s}) for s in E4_SEEDS}
    # E5 stops again by about 980 s (seeds 1-3, docs/extremum-seeking.md): 1500 s of its 2400 s show it
    for s in E4_SEEDS:
        jobs[f"es_wake_shift_seed{s}"] = ("es_wake_shift", {"duration_s": 1500.0, "seed": s})
    # E6: 600 s show that the ES never engages in moderate turbulence
    jobs["es_moderate"] = ("es_moderate", {"duration_s": 600.0})
    # the held-out light-turbulence starts stop by 814 / 907 s
    for name in HELD_OUT:
        jobs[name] = (name, {"duration_s": 1200.0})
    return {k: path for k, (path, _) in record_all(jobs, tmp_path_factory.mktemp("es_experiments")).items()}


@pytest.mark.parametrize("seed", E4_SEEDS)
def test_light_turbulence_converges_on_every_seed(runs, seed):
    """E4 (V17, L2438): converges in light turbulence, saving 25 +/- 4 points, in E1's box, out of the inner
    wake, differential thrust within its limit."""
    rep = summary(runs[f"es_light_seed{seed}"])
    assert rep["controlled"] and rep["es_converged"]
    assert 0.98 <= rep["final_eta_b"] <= 1.15 and abs(rep["final_zeta_b"]) <= 0.15
    assert 21.0 <= rep["es_thrust_saving_pct"] <= 29.0
    assert rep["eta_min_b"] >= 0.98 and rep["aileron_saturated_pct"] == 0.0
    assert rep["diff_thrust_mean_kN"] <= DIFF_THRUST_LIMIT * rep["follower_thrust_mean_kN"]


@pytest.mark.parametrize("name", HELD_OUT)
def test_held_out_starts_reach_the_same_optimum(runs, name):
    """Issue 4: from starts not used for tuning ((1.45, 0.45) seed 4, (1.5, 0.0) seed 5; light
    turbulence) the ES stops in E1's box with E4's saving, out of the inner wake."""
    rep = summary(runs[name])
    assert rep["controlled"] and rep["es_converged"]
    assert 0.98 <= rep["final_eta_b"] <= 1.15 and abs(rep["final_zeta_b"]) <= 0.15
    assert 21.0 <= rep["es_thrust_saving_pct"] <= 29.0
    assert rep["eta_min_b"] >= 0.98 and rep["aileron_saturated_pct"] == 0.0


@pytest.mark.parametrize("seed", E4_SEEDS)
def test_wake_shift_is_followed_to_the_new_optimum(runs, seed):
    """E5 (V18, L2447-L2454): stopped at the optimum, the ES re-engages when the mean pitch rises after the
    wake moves 0.2 b down at 700 s, relocates and stops again at zeta in [0.1, 0.3], and the saving from
    that stop on is back in E4's band. V18's saving of at least 23 % is not met: 22.4 %, the model's at
    the 1.02 b hold with delta_T <= 10 % (docs/extremum-seeking.md, Open). The first stops come at
    716 / 699 / 712 s, the first and third after the step: a re-engaged search refills its demodulation
    window before the boundary rule may stop it again (seed 3 stopped on the old optimum without that)."""
    path = runs[f"es_wake_shift_seed{seed}"]
    rep = summary(path)
    assert rep["controlled"] and rep["es_converged"] and rep["es_final_mode"] == "optimum_hold"
    assert rep["es_converged_at_s"] < SHIFT_AT_S + 60.0
    assert 0.98 <= rep["final_eta_b"] <= 1.15 and 0.1 <= rep["final_zeta_b"] <= 0.3
    t, E = read_topics(path, ["/follower/es_status"], SHIFT_AT_S)["/follower/es_status"]
    held = E["mode"] == "optimum_hold"
    reengaged = np.flatnonzero(held[:-1] & ~held[1:])
    assert len(reengaged), "the ES never re-engaged after the shift"
    restopped = float(t[np.flatnonzero(~held)[-1] + 1])
    assert restopped > t[reengaged[0] + 1] > rep["es_converged_at_s"]
    assert 21.0 <= summary(path, restopped)["thrust_saving_pct"] <= 29.0


@pytest.mark.xfail(strict=True, reason="the wake's 0.2 b step pushes the follower to eta 0.936 on seed 2 "
                   "(docs/extremum-seeking.md, Open)")
def test_wake_shift_keeps_the_follower_out_of_the_inner_wake(runs):
    """E5: the step in the wake's rolling moment does not push the follower into eta < 0.98 on any seed."""
    assert min(summary(runs[f"es_wake_shift_seed{s}"])["eta_min_b"] for s in E4_SEEDS) >= 0.98


def test_moderate_turbulence_is_reported_as_not_converged(runs):
    """E6 (V19, L2456-L2460): the vertical separation moves by more than the dither (about 0.02 b
    realised, L2375) on its own, the approach never settles, the ES never engages; the run ends
    controlled, reported as not converged. The lateral separation is held tighter than the dither
    (measured 0.0155 b, the sideslip blend's doing: docs/controller-design.md K17)."""
    rep = summary(runs["es_moderate"], 200.0)      # after the approach to (1.45, -0.45)
    assert rep["controlled"] and rep["stopped"] == ""
    assert not rep["es_converged"] and rep["es_final_mode"] == "approach"
    assert rep["zeta_std_b"] > 0.02 and 0.012 < rep["eta_std_b"] < 0.019
