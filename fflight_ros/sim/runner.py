"""The in-process runner: every component stepped in the tick order of the distributed system.

Tick k (DESIGN.md): turbulence gives the leader's gusts and the follower's (the same
frozen field t* later); the leader reports state(k) and its autopilot answers; the
air-to-air link passes the leader's state on; the follower reports state(k), its
separation and the wake loads; formation-hold answers the separation command with
a raw demand, the complementary filter turns it into the actuator command; both
aircraft then integrate to k+1 with the commands of tick k. Every message of the
tick is handed to the recorder with the tick's sim time.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import yaml

from ..config import FflightError, config_dir
from ..control.autopilot import ConventionalAutopilot, load_autopilot
from ..control.complementary_filter import ComplementaryFilter, rudder_gearing, thrust_gearing
from ..control.extremum_seeking import EsStatus, ExtremumSeeker
from ..control.formation_hold import FormationHold
from ..models.aircraft import Aircraft
from ..models.linearize import linearize
from ..models.separation import effective, separation, time_separation
from ..models.turbulence import FrozenField, Turbulence
from ..models.wake import increments
from .messages import message_type
from .scenario import SeparationPoint

#: the status recorded when the scenario runs no extremum seeking
_IDLE = EsStatus("disengaged", 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

__all__ = ["TOPICS", "RunStopped", "load_gains", "Formation", "run"]

#: bank angle [deg] beyond which a run counts as out of control and stops
LOSS_OF_CONTROL_BANK_DEG = 60.0


class RunStopped(FflightError):
    """The simulated formation was lost (not bad input): the run stops, the recording is kept."""

#: every recorded topic and its fflight_msgs type
TOPICS = {
    "/leader/gust": "Gust",
    "/follower/gust": "Gust",
    "/leader/state": "AircraftState",
    "/leader/command": "ActuatorCommand",
    "/link/leader_state": "AircraftState",
    "/follower/state": "AircraftState",
    "/follower/separation": "Separation",
    "/follower/wake_loads": "WakeLoads",
    "/follower/separation_command": "SeparationCommand",
    "/follower/demand": "ActuatorCommand",
    "/follower/command": "ActuatorCommand",
    "/follower/es_status": "EsStatus",
}


def load_gains(directory=None) -> dict:
    """Controller gains from config/gains.yaml (written by `fflight design`)."""
    path = (directory or config_dir()) / "gains.yaml"
    if not path.is_file():
        raise FflightError(f"{path}: no gains; run `fflight design` first")
    gains = yaml.safe_load(path.read_text())
    if not isinstance(gains, dict):
        raise FflightError(f"{path}: expected a mapping of gains")
    return gains


@dataclass
class TickOutput:
    """Everything one tick produced (what the nodes would publish)."""

    tick: int
    gust_leader: np.ndarray
    gust_follower: np.ndarray
    leader: object
    leader_cmd: object
    link: object
    follower: object
    sep: object
    eff: object
    t_star: float
    wake: object
    sep_cmd: object
    demand: object
    cmd: object
    es: object


class Formation:
    """Leader, follower and every controller of a scenario, stepped one tick at a time."""

    def __init__(self, models, scenario, gains: dict | None = None):
        self.m = m = models
        self.scenario = scenario
        self.gains = gains or load_gains(m.dir)
        self.ap = ap = load_autopilot(m.dir)
        integ = m.integration
        self.dt = dt = integ.dt
        self.dt_ns = int(round(dt * 1e9))
        b, V = m.span, m.airspeed
        init = scenario.initial
        m.check_separation(init.eta_b, init.zeta_b)
        for c in scenario.commands:
            m.check_separation(c.eta_b, c.zeta_b)
        lead_trim = m.leader_trim
        fol_trim = m.follower_trim(init.eta_b, init.zeta_b)
        self.leader = Aircraft(m.plant, m.airframe, m.engine, lead_trim, dt, integ.rk4_substeps)
        self.follower = Aircraft(m.plant, m.airframe, m.engine, fol_trim, dt, integ.rk4_substeps,
                                 position=(-init.xi_b * b, init.eta_b * b, init.zeta_b * b))
        rng = np.random.default_rng(scenario.seed)
        self.turbulence = Turbulence(m.turbulence, scenario.turbulence, V, b, dt, rng)
        self.max_xi = max([init.xi_b] + [c.xi_b for c in scenario.commands])
        self.field = FrozenField(dt, 2.0 * self.max_xi * b / V + 5.0)
        self.autopilot = ConventionalAutopilot(self.gains, ap, lead_trim, m.airframe, m.engine, dt, self.leader.x)
        self.hold = FormationHold(self.gains, ap, lead_trim, m.airframe, m.engine, b, dt, init)
        aero = m.airframe.aerodynamics
        cf = scenario.complementary_filter
        self.cf = ComplementaryFilter(ap.complementary_filter, cf.mode, cf.diff_thrust_limit_fraction,
                                      rudder_gearing(aero), thrust_gearing(m.isolated_trim("3"), m.isolated_trim("4")),
                                      abs(self.gains["G0_dpdr"][1][1]), dt)
        self.es = None
        if scenario.es is not None:
            self.es = ExtremumSeeker(scenario.es, linearize(m.plant, lead_trim, span=b), lead_trim, dt)
            if self.es.observer is not None:
                self.es.observer.settle(fol_trim.delta_e, fol_trim.T_h)
        self.last_cmd = (fol_trim.delta_e, fol_trim.T_h)
        self.k = 0
        s_l = self.leader.measure()
        s_f = self.follower.measure(wake=m.wake_at(init.eta_b, init.zeta_b).vector())
        self.hold.initialize(s_f, s_l, fol_trim)

    def tick(self) -> TickOutput:
        """Run tick k: everybody answers state(k), then both aircraft integrate to k+1."""
        m, b = self.m, self.m.span
        g_l = self.turbulence.step()
        self.field.push(g_l)
        s_l = self.leader.measure(g_l)
        cmd_l = self.autopilot.step(s_l)
        link = s_l                                          # the air-to-air link (ideal for now)
        xl, xf = self.leader.x, self.follower.x
        sep = separation(xl[9:12], s_l.psi_rad + s_l.beta_rad, xf[9:12], b)
        self._check(sep)
        t_star = time_separation(sep.xi, b, self.follower.air()[0])
        g_f = self.field.delayed(t_star)
        Vf = self.follower.air(g_f)[0]
        eff = effective(sep, g_f[1], g_f[2], Vf)
        shift = self.scenario.wake_shift
        if shift is not None and self.k * self.dt >= shift.time_s:
            # the wake moved: the follower sees it as if displaced the other way
            eff_wake = (eff.eta - shift.eta_b, eff.zeta - shift.zeta_b)
        else:
            eff_wake = (eff.eta, eff.zeta)
        wake = m.wake_at(*eff_wake, s_l.lift_coefficient)
        wv = wake.vector()
        s_f = self.follower.measure(g_f, wv)
        sep_cmd = self.scenario.command_at(self.k * self.dt)
        status = _IDLE
        if self.es is not None:
            c, status = self.es.step(sep, s_f.theta_rad, *self.last_cmd, sep_cmd)
            sep_cmd = SeparationPoint(*c)
        demand = self.hold.step(s_f, link, sep_cmd)
        cmd = self.cf.step(demand)
        self.last_cmd = (cmd.delta_e, cmd.T_h)
        out = TickOutput(self.k, g_l, g_f, s_l, cmd_l, link, s_f, sep, eff, t_star, wake, sep_cmd, demand, cmd,
                         status)
        self.leader.step(cmd_l, g_l)
        self.follower.step(cmd, g_f, wv)
        self.k += 1
        return out


    def _check(self, sep) -> None:
        t = self.k * self.dt
        for name, ac in (("leader", self.leader), ("follower", self.follower)):
            if abs(math.degrees(ac.x[6])) > LOSS_OF_CONTROL_BANK_DEG:
                raise RunStopped(f"{name} lost control at t = {t:.1f} s (bank {math.degrees(ac.x[6]):.0f} deg)")
        if sep.xi <= 1.0 or sep.xi > 2.0 * self.max_xi or abs(sep.eta) > 50.0 or abs(sep.zeta) > 50.0:
            raise RunStopped(f"follower lost the formation at t = {t:.1f} s "
                             f"(xi {sep.xi:.2f}, eta {sep.eta:.2f}, zeta {sep.zeta:.2f} b)")


def _messages(out: TickOutput, dt_ns: int, CL_follower: float):
    """(topic, CDR bytes) of one tick, stamped with its sim time."""
    ns = out.tick * dt_ns
    sec, nsec = divmod(ns, 1_000_000_000)
    k = out.tick
    gust, state, cmd = message_type("Gust"), message_type("AircraftState"), message_type("ActuatorCommand")
    inc = increments(out.wake, CL_follower)
    return ns, [
        ("/leader/gust", gust.pack(sec, nsec, "leader/base_link", [k, "leader", *out.gust_leader.tolist()])),
        ("/follower/gust", gust.pack(sec, nsec, "follower/base_link", [k, "follower", *out.gust_follower.tolist()])),
        ("/leader/state", state.pack(sec, nsec, "ned", [k, "leader", *out.leader])),
        ("/leader/command", cmd.pack(sec, nsec, "leader/base_link", [k, "leader", *out.leader_cmd])),
        ("/link/leader_state", state.pack(sec, nsec, "ned", [k, "leader", *out.link])),
        ("/follower/state", state.pack(sec, nsec, "ned", [k, "follower", *out.follower])),
        ("/follower/separation", message_type("Separation").pack(
            sec, nsec, "leader/track", [k, *out.sep, *out.eff, out.t_star])),
        ("/follower/wake_loads", message_type("WakeLoads").pack(
            sec, nsec, "follower/stability", [k, inc.dCL, inc.dCD, inc.dCY, inc.dCl, inc.dCm, inc.dCn])),
        ("/follower/separation_command", message_type("SeparationCommand").pack(
            sec, nsec, "leader/track", [k, out.sep_cmd.xi_b, out.sep_cmd.eta_b, out.sep_cmd.zeta_b])),
        ("/follower/demand", cmd.pack(sec, nsec, "follower/base_link", [k, "follower", *out.demand])),
        ("/follower/command", cmd.pack(sec, nsec, "follower/base_link", [k, "follower", *out.cmd])),
        ("/follower/es_status", message_type("EsStatus").pack(sec, nsec, "leader/track", [k, *out.es])),
    ]


def run(models, scenario, recorder=None, duration_s: float | None = None, progress: bool = True) -> dict:
    """Run ``scenario`` in-process; returns {'ticks', 'sim_s', 'wall_s', 'real_time_factor'}."""
    from tqdm import tqdm

    f = Formation(models, scenario)
    duration = scenario.duration_s if duration_s is None else duration_s
    n = int(round(duration / f.dt))
    warmup = int(round(scenario.warmup_s / f.dt))
    if recorder is not None:
        for topic, type_name in TOPICS.items():
            recorder.add_topic(topic, type_name)
        recorder.add_metadata("fflight", {"scenario": scenario.name, "seed": scenario.seed,
                                          "turbulence": scenario.turbulence, "span_m": models.span,
                                          "exchange_rate_hz": models.integration.exchange_rate_hz,
                                          "mode": "in-process"})
    t0 = time.perf_counter()
    bar = tqdm(total=n + warmup, unit="tick", disable=not progress, mininterval=0.5, desc=scenario.name or "run")
    every = max(1, int(round(1.0 / f.dt)))
    stopped = ""
    for i in range(n + warmup):
        try:
            out = f.tick()
        except (RunStopped, FloatingPointError) as exc:
            stopped = str(exc) if isinstance(exc, RunStopped) else f"state diverged at t = {i * f.dt:.1f} s"
            break
        if recorder is not None and i >= warmup:
            ns, msgs = _messages(out, f.dt_ns, out.follower.lift_coefficient)
            for topic, data in msgs:
                recorder.write(topic, ns, data)
        if (i + 1) % every == 0 and progress:
            wall = time.perf_counter() - t0
            bar.update(every)
            bar.set_postfix_str(f"sim {(i + 1) * f.dt:.0f} s, RTF {(i + 1) * f.dt / max(wall, 1e-9):.0f}x")
    bar.close()
    wall = time.perf_counter() - t0
    done = f.k
    if recorder is not None:
        recorder.add_metadata("fflight_outcome", {"stopped": stopped, "ticks": max(0, done - warmup)})
    sim = done * f.dt
    return {"ticks": max(0, done - warmup), "sim_s": sim, "wall_s": wall,
            "real_time_factor": sim / max(wall, 1e-9), "stopped": stopped}
