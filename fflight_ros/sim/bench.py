"""Benchmarks that print figures (real-time factors), never timed tests."""
from __future__ import annotations

import math
import time

import numpy as np

from ..models.aircraft import Aircraft, Commands
from ..models.separation import course, effective, separation, time_separation
from ..models.turbulence import FrozenField, Turbulence

__all__ = ["bench_physics", "bench_scenario", "bench_breakdown", "bench_sweep", "timed_ticks"]

#: benchmark formation: far enough out that the open-loop follower stays near trim
BENCH_SEPARATION_B = (10.0, 4.0, 1.0)


def bench_physics(models, duration_s: float, turbulence: str = "light", seed: int = 1) -> dict:
    """Step leader and follower (wake, frozen turbulence) open loop at trim for ``duration_s``.

    Returns the real-time factor (simulated seconds per wall second) of the two
    aircraft models in-process, with the tick and sub-steps of config/sim.yaml.
    """
    integ = models.integration
    dt, b, V = integ.dt, models.span, models.airspeed
    xi, eta, zeta = BENCH_SEPARATION_B
    lead_trim = models.leader_trim
    fol_trim = models.follower_trim(eta, zeta)
    leader = Aircraft(models.plant, models.airframe, models.engine, lead_trim, dt, integ.rk4_substeps)
    follower = Aircraft(models.plant, models.airframe, models.engine, fol_trim, dt, integ.rk4_substeps,
                        position=(-xi * b, eta * b, zeta * b))
    turb = Turbulence(models.turbulence, turbulence, V, b, dt, np.random.default_rng(seed))
    field = FrozenField(dt, 4.0 * xi * b / V)
    cmd_l = Commands(*lead_trim.controls)
    cmd_f = Commands(*fol_trim.controls)
    n = int(round(duration_s / dt))
    warmup = int(round(1.0 / dt))  # one simulated second untimed: JIT load, caches
    CL = lead_trim.CL
    t0 = time.perf_counter()
    for k in range(n + warmup):
        if k == warmup:
            t0 = time.perf_counter()
        g_l = turb.step()
        field.push(g_l)
        xl = leader.x
        xf = follower.x
        sep = separation(xl[9:12], course(*xl[0:3], *xl[6:9]), xf[9:12], b)
        g_f = field.delayed(time_separation(sep.xi, b, V))
        Vf = follower.air(g_f)[0]
        eff = effective(sep, g_f[1], g_f[2], Vf)
        wake = models.wake_at(eff.eta, eff.zeta, CL).vector()
        leader.step(cmd_l, g_l)
        follower.step(cmd_f, g_f, wake)
    wall = time.perf_counter() - t0
    final = separation(leader.x[9:12], course(*leader.x[0:3], *leader.x[6:9]), follower.x[9:12], b)
    return {
        "sim_seconds": n * dt,
        "wall_seconds": wall,
        "real_time_factor": n * dt / wall,
        "tick_us": wall / n * 1e6,
        "exchange_rate_hz": integ.exchange_rate_hz,
        "rk4_substeps": float(integ.rk4_substeps),
        "final_eta_b": final.eta,
        "final_zeta_b": final.zeta,
        "final_bank_deg": math.degrees(follower.x[6]),
    }


def bench_scenario(models, scenario, duration_s: float) -> dict:
    """Real-time factor of a whole scenario in-process (every component), without and with MCAP recording,
    after an untimed simulated second that loads the compiled kernels (a process's start-up, which
    `fflight launch`'s figures include)."""
    import dataclasses
    import os
    import tempfile

    from .recorder import McapRecorder
    from .runner import run
    run(models, dataclasses.replace(scenario, warmup_s=0.0, duration_s=1.0), None, progress=False)
    scen = dataclasses.replace(scenario, warmup_s=0.0, duration_s=duration_s)
    bare = run(models, scen, None, progress=False)
    fd, path = tempfile.mkstemp(suffix=".mcap")
    os.close(fd)
    try:
        with McapRecorder(path) as rec:
            recorded = run(models, scen, rec, progress=False)
        size = os.path.getsize(path)
    finally:
        os.unlink(path)
    return {"sim_seconds": bare["sim_s"], "real_time_factor": bare["real_time_factor"],
            "real_time_factor_recording": recorded["real_time_factor"],
            "tick_us": 1e6 * bare["wall_s"] / max(bare["ticks"], 1),
            "tick_us_recording": 1e6 * recorded["wall_s"] / max(recorded["ticks"], 1),
            "recording_MB_per_sim_hour": size / 1e6 * 3600.0 / recorded["sim_s"]}


def bench_sweep(scenario: str, duration_s: float, cases: int, directory=None, progress: bool = True) -> dict:
    """Cases per minute of a sweep of ``scenario`` over seeds 1..``cases`` (sim/sweep.py) on a
    LocalCluster of one worker, then of two (each into a fresh folder, cluster start-up excluded)."""
    import tempfile

    from ..config import FflightError
    from .sweep import Sweep, run_sweep
    if cases < 2:
        raise FflightError(f"--cases must be >= 2, found {cases}")
    sweep = Sweep(scenario, tuple(range(1, cases + 1)), duration_s=duration_s)
    out = {"cases": float(cases), "sim_seconds_per_case": duration_s}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as tmp:
            res = run_sweep(sweep, tmp, workers=workers, directory=directory, progress=progress)
        out[f"cases_per_minute_{workers}_worker{'s' if workers > 1 else ''}"] = res["cases_per_minute"]
    out["speedup_2_workers"] = out["cases_per_minute_2_workers"] / out["cases_per_minute_1_worker"]
    return out


#: the stages of a tick, in Formation.tick's order (the component each one times)
STAGES = ("turbulence", "leader_report", "leader_integrate", "link", "follower_report", "es_supervisor",
          "formation_hold", "complementary_filter", "follower_integrate")


def timed_ticks(formation, ticks: int) -> dict:
    """Step ``formation`` (runner.Formation) ``ticks`` ticks as Formation.tick does, timing each
    stage; {stage: total seconds}. The same calls in the same order: the final state is tick()'s."""
    clock = time.perf_counter
    total = dict.fromkeys(STAGES, 0.0)
    f = formation
    for _ in range(ticks):
        k = f.k
        t0 = clock()
        g_l = f.turbulence.step(k)
        t1 = clock()
        s_l, _ = f.leader.report(k, g_l)
        t2 = clock()
        f.leader.integrate()
        t3 = clock()
        link = f.link.step(k, s_l)
        t4 = clock()
        rep = f.follower.report(k, g_l, s_l)
        t5 = clock()
        sep_cmd, _ = f.es.step(k, rep.sep, rep.state, f._link_status, link)
        t6 = clock()
        demand, diag = f.hold.step(k, rep.state, link, f._sep_cmd)
        t7 = clock()
        cmd = f.cf.step(demand)
        f.es.observe(cmd)
        t8 = clock()
        f.follower.integrate(cmd)
        t9 = clock()
        f._link_status, f._sep_cmd = diag.status, sep_cmd
        f.k += 1
        for name, a, b in zip(STAGES, (t0, t1, t2, t3, t4, t5, t6, t7, t8), (t1, t2, t3, t4, t5, t6, t7, t8, t9)):
            total[name] += b - a
    return total


def bench_breakdown(models, scenario, duration_s: float) -> dict:
    """Microseconds per tick of each component of ``scenario`` in-process (:func:`timed_ticks`, after
    one untimed simulated second), their sum, and the real-time factor of that sum."""
    import dataclasses

    from .runner import Formation
    f = Formation(models, dataclasses.replace(scenario, warmup_s=0.0, duration_s=duration_s + 1.0))
    timed_ticks(f, int(round(1.0 / f.dt)))      # JIT load, caches
    n = int(round(duration_s / f.dt))
    total = timed_ticks(f, n)
    out = {f"{name}_us": 1e6 * t / n for name, t in total.items()}
    out["components_us"] = sum(out.values())
    out["components_real_time_factor"] = f.dt / (out["components_us"] * 1e-6)
    return out
