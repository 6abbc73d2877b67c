"""The benchmarks' own machinery: the per-component breakdown steps the tick Formation.tick steps."""
import dataclasses

import numpy as np

from fflight_ros.sim.bench import STAGES, bench_breakdown, timed_ticks
from fflight_ros.sim.runner import Formation
from fflight_ros.sim.scenario import load_scenario


def test_timed_ticks_step_what_tick_steps(models):
    scen = dataclasses.replace(load_scenario("es_light"), duration_s=10.0)
    plain, timed = Formation(models, scen), Formation(models, scen)
    outs = [plain.tick() for _ in range(300)]
    total = timed_ticks(timed, 300)
    assert set(total) == set(STAGES) and all(t > 0.0 for t in total.values())
    for a, b in (("leader", "leader"), ("follower", "follower")):
        np.testing.assert_array_equal(getattr(plain, a).aircraft.x, getattr(timed, b).aircraft.x)
    assert timed.k == plain.k == 300 and timed._sep_cmd == outs[-1].sep_cmd


def test_breakdown_sums_its_stages(models):
    out = bench_breakdown(models, load_scenario("hold_light"), 2.0)
    parts = sum(out[f"{s}_us"] for s in STAGES)
    assert out["components_us"] == parts
    assert out["components_real_time_factor"] == 0.02 / (parts * 1e-6)
