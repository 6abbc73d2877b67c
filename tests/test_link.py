"""The air-to-air link's faults (models/link.py) and the follower's receiver (control/link_receiver.py)."""
import dataclasses
import math

import numpy as np
import pytest

from fflight_ros.config import ConfigError, build
from fflight_ros.control.link_receiver import LeaderReceiver, load_link, retreat
from fflight_ros.models.aircraft import State
from fflight_ros.models.link import Channel, LinkFaults, LinkFrame, Window
from fflight_ros.sim.scenario import SeparationPoint

DT = 0.02
V = 250.0      # leader ground speed [m/s], due north


def _leader(k: int) -> State:
    """A leader flying north at V, level: position k dt V, body velocity (V, 0, 0)."""
    return State(k * DT * V, 0.0, -10000.0, V, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, V, 0.02,
                 0.0, -0.01, 0.0, 0.0, 175e3, 0.0, 2.9, 0.5)


def _run_channel(faults: LinkFaults, n: int, seed: int = 7):
    ch = Channel(faults, DT, np.random.default_rng(seed))
    return [ch.step(k, _leader(k)) for k in range(n)]


@pytest.fixture(scope="module")
def receiver_params():
    return load_link().receiver


def test_ideal_link_passes_every_state_unchanged():
    frames = _run_channel(LinkFaults(), 100)
    assert all(f == LinkFrame(True, "none", k, _leader(k)) for k, f in enumerate(frames))


def test_latency_and_jitter_in_ticks():
    fixed = _run_channel(LinkFaults(latency_ticks=10), 200)
    assert [f.received for f in fixed[:10]] == [False] * 10
    assert all(f.received and f.sent_tick == k - 10 and f.state == _leader(k - 10)
               for k, f in enumerate(fixed[10:], 10))
    jittered = _run_channel(LinkFaults(latency_ticks=10, jitter_ticks=3), 5000)
    ages = [k - f.sent_tick for k, f in enumerate(jittered) if f.received]
    assert min(ages) == 10 and max(ages) == 13
    # a later arrival of an older state happens (the receiver must reject it as stale)
    sent = [f.sent_tick for f in jittered if f.received]
    assert any(b < a for a, b in zip(sent, sent[1:]))


def test_random_dropouts_at_their_rate():
    frames = _run_channel(LinkFaults(dropout_probability=0.2), 50000)
    lost = sum(not f.received for f in frames) / len(frames)
    assert abs(lost - 0.2) < 4 * math.sqrt(0.2 * 0.8 / len(frames))
    assert {f.fault for f in frames} == {"none", "dropped"}


def test_bursts_blackouts_and_total_loss():
    bursts = _run_channel(LinkFaults(burst_rate_per_s=0.5, burst_duration_s=0.4), 50000)
    runs, n = [], 0
    for f in bursts:
        if f.fault == "burst":
            n += 1
        elif n:
            runs.append(n)
            n = 0
    assert runs and min(runs) >= 20              # every burst lasts at least 0.4 s (back-to-back ones merge)
    assert abs(len(runs) / (50000 * DT) - 0.5) < 0.15
    f = LinkFaults(blackouts=(Window(1.0, 5.0),), lost_from_s=10.0)
    frames = _run_channel(f, 1000)
    received = np.array([fr.received for fr in frames])
    t = np.arange(1000) * DT
    assert received[(t < 1.0) | ((t >= 6.0) & (t < 10.0))].all()
    assert not received[(t >= 1.0) & (t < 6.0)].any() and not received[t >= 10.0].any()
    assert {fr.fault for fr in frames[500:]} == {"lost"}


def test_corruption_kinds():
    frames = _run_channel(LinkFaults(corruption_probability=0.1, corruption="mixed"), 20000)
    nan = [f for f in frames if f.fault == "corrupt_nan"]
    rng = [f for f in frames if f.fault == "corrupt_range"]
    assert abs(len(nan) + len(rng) - 2000) < 200 and abs(len(nan) - len(rng)) < 200
    assert all(sum(math.isnan(v) for v in f.state) == 1 for f in nan)
    assert all(sum(v == 1e9 for v in f.state) == 1 for f in rng)
    assert all(f.state == _leader(k) for k, f in enumerate(frames) if f.fault == "none")


def test_same_seed_same_faults_other_seed_other_faults():
    f = LinkFaults(latency_ticks=2, jitter_ticks=2, dropout_probability=0.2, corruption_probability=0.05)
    a, b, c = _run_channel(f, 3000, 1), _run_channel(f, 3000, 1), _run_channel(f, 3000, 2)
    key = lambda frames: [(x.received, x.fault, x.sent_tick) for x in frames]  # noqa: E731 - NaN != NaN
    assert key(a) == key(b) and key(a) != key(c)


def test_bad_link_sections_are_refused():
    for data, word in (({"latency_ticks": -1}, "latency_ticks"), ({"dropout_probability": 1.5}, "dropout"),
                       ({"corruption": "flip"}, "corruption"), ({"blackouts": [{"start_s": 1.0}]}, "duration_s"),
                       ({"burst_rate_per_s": 0.1}, "burst_duration_s"), ({"latency": 3}, "latency")):
        with pytest.raises(ConfigError, match=word):
            build(LinkFaults, data, "scenario: link")


def test_receiver_dead_reckons_over_the_latency(receiver_params):
    """With 10 ticks of latency the receiver puts the leader where it is now, not where it was."""
    rx = LeaderReceiver(receiver_params, DT, _leader(0))
    for k, frame in enumerate(_run_channel(LinkFaults(latency_ticks=10), 300)):
        est, diag = rx.step(k, frame)
        assert est.north_m == pytest.approx(_leader(k).north_m, abs=1e-6)
        assert diag.status == "ok" if k >= 10 else diag.status == "extrapolating"
    assert diag.data_age_s == pytest.approx(0.2) and diag.accepted_total == 290 and diag.missing == 10


def test_receiver_rejects_and_counts_every_corrupt_frame(receiver_params):
    faults = LinkFaults(latency_ticks=5, jitter_ticks=4, dropout_probability=0.2, corruption_probability=0.05)
    rx = LeaderReceiver(receiver_params, DT, _leader(0))
    frames = _run_channel(faults, 20000)
    used = []
    for k, frame in enumerate(frames):
        est, diag = rx.step(k, frame)
        assert all(math.isfinite(v) for v in est)                     # never a corrupt value out
        assert abs(est.north_m - _leader(k).north_m) < 1e-6           # the level leader is dead-reckoned exactly
        if diag.accepted:
            used.append(frame)
    assert all(f.state == _leader(f.sent_tick) for f in used)         # no corrupt state accepted
    delivered = [f for f in frames if f.received]
    n_nan = sum(any(math.isnan(v) for v in f.state) for f in delivered)
    n_range = sum(f.state != _leader(f.sent_tick) and not any(math.isnan(v) for v in f.state) for f in delivered)
    assert diag.rejected_nonfinite == n_nan > 0
    assert diag.rejected_range == n_range > 0
    assert diag.rejected_stale > 0 and diag.received == sum(f.received for f in frames)
    assert diag.received == diag.accepted_total + diag.rejected_nonfinite + diag.rejected_range + diag.rejected_stale


def test_receiver_lost_and_recovered(receiver_params):
    """Lost once the newest state is older than lost_after_s; ok again after recovered_after_s of fresh data."""
    p = dataclasses.replace(receiver_params, lost_after_s=1.0, recovered_after_s=3.0)
    rx = LeaderReceiver(p, DT, _leader(0))
    frames = _run_channel(LinkFaults(blackouts=(Window(10.0, 5.0),)), 1500)
    status = [rx.step(k, f)[1].status for k, f in enumerate(frames)]
    t = np.arange(1500) * DT

    def first(name, after=0.0):
        return t[next(i for i, s in enumerate(status) if s == name and t[i] >= after)]
    assert set(status[:500]) == {"ok"}
    assert first("extrapolating") == pytest.approx(10.0)
    assert first("lost") == pytest.approx(11.0)                       # the last state is of 9.98 s: age 1.02 s
    assert first("recovering") == pytest.approx(15.0)
    assert first("ok", 12.0) == pytest.approx(18.0)                   # 3 s of fresh data
    assert set(status[int(18.1 / DT):]) == {"ok"}


def test_retreat_keeps_the_side_and_moves_out_beyond_the_margin():
    """At least safe_eta_b + margin_b on the command's own side (config/link.yaml: 1.5 + 0.2 b)."""
    params = load_link().retreat
    least = params.safe_eta_b + params.margin_b
    assert least == 1.7
    assert retreat(SeparationPoint(10.0, 1.0, -0.1), params) == (10.0, least, -0.1)
    assert retreat(SeparationPoint(10.0, -1.2, 0.0), params) == (10.0, -least, 0.0)
    assert retreat(SeparationPoint(10.0, 1.6, 0.0), params) == (10.0, least, 0.0)     # beyond 1.5, not 1.7
    assert retreat(SeparationPoint(10.0, 2.0, 0.3), params) == (10.0, 2.0, 0.3)
    assert retreat(SeparationPoint(10.0, 0.0, 0.3), dataclasses.replace(params, margin_b=0.0)) == (10.0, 1.5, 0.3)
