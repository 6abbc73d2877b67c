"""The components of one formation run, each the science of one node (docs/architecture.md).

Every class here is what one ROS 2 node wraps and what the in-process runner calls
in its tick order; they hold no rclpy. Each takes only what travels on the topics
(decoded messages) plus its own configuration, so the distributed system and the
in-process runner compute the same numbers with the same code.

Tick k: :class:`TurbulenceSource` gives the leader's gusts; :class:`LeaderWithAutopilot`
reports state(k) and its autopilot's command, then integrates to k+1;
:class:`Link` carries the leader's state through the (possibly faulty) channel;
:class:`FollowerInWake` reports its state(k), separation and wake loads (it applies the
frozen-field delay itself, since t* depends on its own position and airspeed) and
integrates with command(k) when that arrives; :class:`SeparationCommander` answers with the
separation command (retreating while the receiver of tick k-1 said the link is lost, or in
severe air);
:class:`LinkedFormationHold` validates and dead-reckons what the link delivered and answers with
formation-hold's demand and the link diagnostics; the complementary filter turns the
demand into command(k).
"""
from __future__ import annotations

import dataclasses
import math
from functools import cached_property
from operator import attrgetter
from typing import NamedTuple

import numpy as np

from ..config import FflightError
from ..control.autopilot import ConventionalAutopilot
from ..control.complementary_filter import ComplementaryFilter, rudder_gearing, rudder_share_limit, thrust_gearing
from ..control.extremum_seeking import EsStatus, ExtremumSeeker, Mode, eta_floor
from ..control.formation_hold import FormationHold
from ..control.gains import Gains
from ..control.link_receiver import LOST_STATUSES, LeaderReceiver, LinkDiagnostics, limit_indices, out_of_range, retreat
from ..control.rough_air import SevereAirWatch
from ..models.aerodynamics import gust_velocity
from ..models.aircraft import Aircraft, Commands, State
from ..models.encounter import ENCOUNTER_FIELDS, LEADER_FIELDS, NEGATIVE_DELAY, OK, encounter
from ..models.lift_balance import wake_lift_alpha
from ..models.link import Channel, LinkFrame
from ..models.separation import LeaderPath, Separation, state_course, state_ned_velocity
from ..models.turbulence import FrozenField, Turbulence
from ..models.wake import WakeLoads
from .parameters import check_overrides, configure, tunables
from .scenario import SeparationPoint

__all__ = ["IDLE_STATUS", "LOSS_OF_CONTROL_BANK_DEG", "RunStopped", "RunSetup", "TurbulenceSource",
           "LeaderWithAutopilot", "Link", "FollowerReport", "FollowerInWake", "SeparationCommander",
           "LinkedFormationHold", "formation_hold", "complementary_filter", "stop_reason",
           "LINK_SEED_STREAM"]

#: the State fields an aircraft's gust is measured from (models.aerodynamics.gust_velocity's arguments)
GUST_FIELDS = ("u_m_s", "v_m_s", "w_m_s", "airspeed_m_s", "alpha_rad", "beta_rad")
_gust_fields = attrgetter(*GUST_FIELDS)

#: bank angle [deg] beyond which a run counts as out of control and stops
LOSS_OF_CONTROL_BANK_DEG = 60.0
#: the formation is lost (the run stops) when the follower is within this of the leader's tail [b] ...
FORMATION_MIN_XI_B = 1.0
#: ... or further behind than this times the farthest xi the scenario commands ...
FORMATION_MAX_XI_FACTOR = 2.0
#: ... or this far to the side or vertically [b]: 2.5 times the farthest separation a command may ask
FORMATION_MAX_OFFSET_B = 50.0
#: the frozen field's delay line holds the farthest xi's time separation and this much more [s], for
#: the airspeed's dips
DELAY_MARGIN_S = 5.0

#: the link channel draws from its own stream, seeded by (scenario seed, this), so faults never move the gusts
LINK_SEED_STREAM = 1

#: the status reported when the scenario runs no extremum seeking
IDLE_STATUS = EsStatus("disengaged", 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


class RunStopped(FflightError):
    """The simulated formation was lost (not bad input): the run stops, the recording is kept."""


def stop_reason(exc: Exception, t: float) -> str:
    """Why a run stopped at t [s]: a RunStopped says it; a FloatingPointError is a divergence."""
    return str(exc) if isinstance(exc, RunStopped) else f"state diverged at t = {t:.1f} s"


class RunSetup:
    """What every component of one run starts from: models, scenario, gains, trims, initial reports.

    Each node builds its own RunSetup from the same files; the trims are deterministic,
    so every node starts from the same numbers.
    """

    def __init__(self, models, scenario, gains: Gains | None = None, parameters: dict | None = None):
        self.models = models
        self.scenario = scenario
        config = models.config
        gains = gains if gains is not None else config.gains
        self.dt = models.integration.dt
        self.dt_ns = int(round(self.dt * 1e9))
        init = scenario.initial
        models.check_separation(init.eta_b, init.zeta_b)
        for c in scenario.commands:
            models.check_separation(c.eta_b, c.zeta_b)
        self.max_xi = max([init.xi_b] + [c.xi_b for c in scenario.commands])
        self.warmup_ticks = int(round(scenario.warmup_s / self.dt))
        self.run_ticks = int(round(scenario.duration_s / self.dt))
        # the configuration the components start from (the gains file read now: a bad one is
        # refused before a run starts)
        autopilot = config.autopilot
        if scenario.cross_track_rate_from is not None:
            formation = dataclasses.replace(autopilot.formation, cross_track_rate_from=scenario.cross_track_rate_from)
            autopilot = dataclasses.replace(autopilot, formation=formation)
        #: the run's configuration sections, each node's tunables' defaults (sim/parameters.py)
        self.sections = {"gains": gains, "autopilot": autopilot, "link": config.link,
                         "extremum_seeking": scenario.es if scenario.es is not None else config.extremum_seeking}
        self._configured: dict = {}
        #: node -> {parameter: value} of the values that differ from the configuration
        self.parameters: dict = {}
        for role, values in (parameters or {}).items():
            self.set_parameters(role, values)
        # the sensors report the gusts with the states (L916) or the rigid body alone
        self.sensed_gusts = (scenario.gust_injection or models.turbulence.gust_injection) == "states"

    def set_parameters(self, role: str, values: dict) -> None:
        """Node ``role``'s parameter values (those it sets), validated now (ConfigError naming one)."""
        check_overrides(role, self.sections, values)
        self._configured[role] = {name: configure(name, base, values) for name, base in self.sections.items()}
        self.parameters[role] = dict(values)

    def config(self, role: str, section: str):
        """Configuration ``section`` as node ``role``'s component uses it (its parameters applied)."""
        return self._configured.get(role, self.sections)[section]

    def tunables(self, role: str):
        """Node ``role``'s tunables with this run's configuration as their defaults."""
        return tunables(role, self.sections)

    def parameter_values(self, role: str) -> dict:
        """Every tunable of ``role`` with the value its component uses."""
        return {t.name: self.parameters.get(role, {}).get(t.name, t.default) for t in self.tunables(role)}

    @property
    def es_params(self):
        """The ES supervisor's parameters (None when the scenario runs no extremum seeking)."""
        return self.config("es_supervisor", "extremum_seeking") if self.scenario.es is not None else None

    @property
    def leader_trim(self):
        return self.models.leader_trim

    @cached_property
    def follower_trim(self):
        init = self.scenario.initial
        return self.models.follower_trim(init.eta_b, init.zeta_b)

    def leader_aircraft(self) -> Aircraft:
        m = self.models
        return Aircraft(m.plant, m.airframe, m.engine, self.leader_trim, self.dt, m.integration.rk4_substeps,
                        sensed_gusts=self.sensed_gusts)

    def follower_aircraft(self) -> Aircraft:
        m, init, b = self.models, self.scenario.initial, self.models.span
        return Aircraft(m.plant, m.airframe, m.engine, self.follower_trim, self.dt, m.integration.rk4_substeps,
                        position=(-init.xi_b * b, init.eta_b * b, init.zeta_b * b),
                        sensed_gusts=self.sensed_gusts)

    @cached_property
    def initial_reports(self) -> tuple[State, State]:
        """(leader, follower) state reports of tick 0 without gusts (for bumpless start)."""
        init = self.scenario.initial
        return (self.leader_aircraft().measure(),
                self.follower_aircraft().measure(wake=self.models.wake_at(init.eta_b, init.zeta_b).vector()))


class TurbulenceSource:
    """Von Karman gusts at the leader, one draw per tick (seeded by the scenario); a scenario's
    turbulence schedule scales the one field to the level in force at each tick."""

    def __init__(self, s: RunSetup):
        rng = np.random.default_rng(s.scenario.seed)
        m, scen = s.models, s.scenario
        self.turbulence = Turbulence(m.turbulence, scen.turbulence, m.airspeed, m.span, s.dt, rng,
                                     always=bool(scen.turbulence_schedule))
        #: (first tick, intensity [m/s]) of each scheduled change, the last first
        self._changes = [(int(round(c.time_s / s.dt)), m.turbulence.sigma(c.level))
                         for c in reversed(scen.turbulence_schedule)]

    def step(self, k: int) -> np.ndarray:
        """Gust of tick ``k``, ndarray (6,): u, v, w [m/s], p, q, r [rad/s]."""
        while self._changes and k >= self._changes[-1][0]:
            self.turbulence.sigma = self._changes.pop()[1]
        return self.turbulence.step()


def _check_bank(name: str, x, t: float) -> None:
    if abs(math.degrees(x[6])) > LOSS_OF_CONTROL_BANK_DEG:
        raise RunStopped(f"{name} lost control at t = {t:.1f} s (bank {math.degrees(x[6]):.0f} deg)")


class LeaderWithAutopilot:
    """The leader and its own conventional autopilot: report, command, integrate.

    ``step(k, gust)`` is ``report(k, gust)`` then ``integrate()``; the leader node publishes
    between the two, so the integration is off the tick's critical path.
    """

    def __init__(self, s: RunSetup):
        self.dt = s.dt
        self.aircraft = s.leader_aircraft()
        self.autopilot = ConventionalAutopilot(s.config("leader", "gains"), s.config("leader", "autopilot"),
                                               s.leader_trim, s.models.airframe,
                                               s.models.engine, s.dt, self.aircraft.x)
        self._pending = None

    def report(self, k: int, gust) -> tuple[State, Commands]:
        """State report and command of tick k in ``gust``."""
        _check_bank("leader", self.aircraft.x, k * self.dt)
        report = self.aircraft.measure(gust)
        cmd = self.autopilot.step(report)
        self._pending = (cmd, gust)
        return report, cmd

    def integrate(self) -> None:
        """Integrate to the next tick with this tick's command and gust (after :meth:`report`)."""
        if self._pending is None:
            raise FflightError("leader: integrate() before report()")
        cmd, gust = self._pending
        self._pending = None
        self.aircraft.step(cmd, gust)

    def step(self, k: int, gust) -> tuple[State, Commands]:
        """State report and command of tick k in ``gust``; the leader then integrates to k+1."""
        out = self.report(k, gust)
        self.integrate()
        return out


class Link:
    """The air-to-air link: what of the leader's state reaches the follower, tick by tick (models/link.py)."""

    def __init__(self, s: RunSetup):
        rng = np.random.default_rng([s.scenario.seed, LINK_SEED_STREAM])
        self.channel = Channel(s.scenario.link, s.dt, rng)

    def step(self, k: int, leader: State) -> LinkFrame:
        return self.channel.step(k, leader)


class FollowerReport(NamedTuple):
    """What the follower reports at one tick (a tuple: one is made every tick)."""

    state: State
    sep: Separation          # exact (xi, eta, zeta) [b]
    eff: Separation          # effective, gusts' transport included [b]
    t_star: float            # time separation [s]
    gust: np.ndarray         # the frozen field at the follower (6,)
    wake: object             # WakeLoads


_encounter_leader = attrgetter(*LEADER_FIELDS)


class FollowerInWake:
    """The follower in the leader's wake; the frozen field t* behind the leader's gusts.

    ``report(k, leader_gust, leader_state)`` then ``integrate(command)`` once per tick.
    """

    def __init__(self, s: RunSetup):
        self.models, self.dt = s.models, s.dt
        self.aircraft = s.follower_aircraft()
        b, V = s.models.span, s.models.airspeed
        self.field = FrozenField(s.dt, FORMATION_MAX_XI_FACTOR * s.max_xi * b / V + DELAY_MARGIN_S)
        self.max_xi = s.max_xi
        self.scenario = s.scenario
        self._air_track = s.scenario.separation_track == "air"
        self.path = None
        if s.scenario.wake_frame == "path":
            leader = s.initial_reports[0]
            self.path = LeaderPath(s.dt, self.field.samples.shape[0] * s.dt,
                                   (leader.north_m, leader.east_m, leader.down_m), state_ned_velocity(leader),
                                   state_course(leader))
        self._encounter = np.empty(len(ENCOUNTER_FIELDS))
        self._total_lift = s.models.wake_geometry.total_lift
        self._geometry = s.models.wake_geometry.vector()
        self._pending = None

    def report(self, k: int, leader_gust, leader: State) -> FollowerReport:
        """The follower's report of tick k; raises RunStopped when control or the formation is lost."""
        t = k * self.dt
        field, ac, out = self.field, self.aircraft, self._encounter
        field.push(leader_gust)
        g_f, wv = np.empty(6), np.empty(8)
        d_eta, d_zeta = self.scenario.wake_offset(t)
        path = self.path
        outcome = encounter(self._air_track, None if path is None else path.rows, 0 if path is None else path.advance(),
                            field.samples, field.newest, field.count, self.dt, self.models.span,
                            d_eta, d_zeta, self._geometry, ac.plant.c, ac.x, ac.u, ac.engines.states,
                            ac.sensed_gusts, out, g_f, wv, ac.report_values, *_encounter_leader(leader))
        xi, eta, zeta, xi_eff, eta_eff, zeta_eff, t_star = out.tolist()
        _check_bank("follower", ac.x, t)
        if (xi <= FORMATION_MIN_XI_B or xi > FORMATION_MAX_XI_FACTOR * self.max_xi
                or abs(eta) > FORMATION_MAX_OFFSET_B or abs(zeta) > FORMATION_MAX_OFFSET_B):
            raise RunStopped(f"follower lost the formation at t = {t:.1f} s "
                             f"(xi {xi:.2f}, eta {eta:.2f}, zeta {zeta:.2f} b)")
        if outcome != OK:     # unreachable while the formation checks above hold
            raise ValueError("follower ahead of the leader" if outcome == NEGATIVE_DELAY
                             else "time separation beyond the frozen field's delay line")
        self._pending = (g_f, wv)
        return FollowerReport(State._make(ac.report_values.tolist()), Separation(xi, eta, zeta),
                              Separation(xi_eff, eta_eff, zeta_eff), t_star, g_f,
                              WakeLoads(*wv[:7].tolist(), self._total_lift))

    def integrate(self, cmd: Commands) -> None:
        """Integrate to the next tick with this tick's command (after :meth:`report`)."""
        if self._pending is None:
            raise FflightError("follower: integrate() before report()")
        g_f, wv = self._pending
        self._pending = None
        self.aircraft.step(cmd, g_f, wv)


class SeparationCommander:
    """The scenario's separation schedule, and the extremum-seeking supervisor when the scenario runs it.

    ``step(k, sep, theta, link_status)`` answers tick k; ``observe(cmd)`` feeds the follower's
    actuator command of the tick to the pitch observer for the next one. ``link_status`` is the
    link receiver's status of tick k-1 (None at tick 0): while it says lost or recovering the
    supervisor stops seeking and holds the last command moved out to the safe lateral separation;
    when the link is back, a fresh ES approaches the optimum it had estimated and seeks again. Severe
    air (control/rough_air.py, from the gusts the follower measures and the linked leader's: ``frame``,
    the link's LinkFrame of tick k) does the same, further out, until the air has calmed.
    """

    def __init__(self, s: RunSetup):
        self.dt = s.dt
        self.scenario = s.scenario
        link = s.config("es_supervisor", "link")
        self.retreat, self._gust_limits = link.retreat, limit_indices(link.receiver.limits, GUST_FIELDS)
        self.params = s.es_params
        fol_trim = s.follower_trim
        self.last_cmd = (fol_trim.delta_e, fol_trim.T_h)
        self._es_args = None
        if self.params is not None:
            from ..models.linearize import linearize
            self._es_args = (self.params, linearize(s.models.plant, s.leader_trim, s.models.span), s.leader_trim, s.dt)
        plant, af = s.models.plant, s.models.airframe
        self._lift_constants = (plant.m, plant.g, s.models.atmosphere.rho, af.geometry.wing_area_m2,
                                af.aerodynamics.CL_alpha)
        self.es = self._new_es()
        self.severe_air = SevereAirWatch(self.params.severe_air, s.dt) if self.params is not None else None
        self._resume_at: SeparationPoint | None = None     # where a resumed ES approaches
        self._retreat: tuple | None = None                 # (command, status) while retreating
        self._last = (s.scenario.initial, IDLE_STATUS)

    def _resume_point(self, xi_b: float, status) -> SeparationPoint:
        """Where a resumed ES approaches: the optimum it had estimated, but at least one dither amplitude
        outside the no-fly boundary, so the new phase synchronisation's full dither is never clipped
        there (a clipped dither's response dips into eta < 1)."""
        eta = math.copysign(max(abs(status.eta_hat_b), eta_floor(self.params)), status.eta_hat_b)
        return SeparationPoint(xi_b, eta, status.zeta_hat_b)

    def _new_es(self):
        if self._es_args is None:
            return None
        es = ExtremumSeeker(*self._es_args)
        if es.observer is not None:
            es.observer.settle(*self.last_cmd)
        return es

    def _gusts(self, state: State, frame: LinkFrame | None) -> list:
        """The follower's gust [m/s], and the leader's when the link delivered a state whose air data
        pass the receiver's range checks (a corrupt field must not read as a gust)."""
        gusts = [gust_velocity(*_gust_fields(state))]
        if frame is not None and frame.received and out_of_range(frame.state, self._gust_limits) is None:
            gusts.append(gust_velocity(*_gust_fields(frame.state)))
        return gusts

    def step(self, k: int, sep: Separation, state, link_status: str | None = None, frame: LinkFrame | None = None):
        """(SeparationPoint, EsStatus) of tick k from the follower's separation and State, the link
        receiver's status of tick k-1 and the link's frame of tick k."""
        severe = self.severe_air is not None and self.severe_air.step(self._gusts(state, frame))
        if severe or link_status in LOST_STATUSES:
            # severe air's wider retreat wins over a lost link's (docs/extremum-seeking.md S17)
            mode = Mode.SEVERE_AIR.value if severe else Mode.LINK_LOST.value
            if self._retreat is None or self._retreat[1].mode != mode:
                cmd, status = self._last
                if self.es is not None and status.mode != "approach" and self._retreat is None:
                    self._resume_at = self._resume_point(cmd.xi_b, status)
                where = self.retreat if not severe else dataclasses.replace(
                    self.retreat, margin_b=self.params.severe_air.retreat_margin_b)
                self._retreat = (SeparationPoint(*retreat(cmd, where), retreat=severe), status._replace(mode=mode))
            return self._retreat
        if self._retreat is not None:
            self._retreat = None
            self.es = self._new_es()
        schedule = self.scenario.command_at(k * self.dt)
        if self.es is None:
            self._last = (schedule, IDLE_STATUS)
            return self._last
        if self._resume_at is not None:
            schedule = SeparationPoint(schedule.xi_b, self._resume_at.eta_b, self._resume_at.zeta_b)
        wake_alpha = wake_lift_alpha(state, *self._lift_constants) if self.es.params.objective == "wake_lift" else 0.0
        c, status = self.es.step(sep, state.theta_rad, *self.last_cmd, schedule, wake_alpha, state.down_accel_m_s2)
        self._last = (SeparationPoint(*c), status)
        return self._last

    def observe(self, cmd: Commands) -> None:
        self.last_cmd = (cmd.delta_e, cmd.T_h)


class LinkedFormationHold:
    """The follower's link receiver and formation-hold: what the link delivered and own state of
    tick k, and the separation command of tick k-1 -> formation-hold's demand and the link
    diagnostics of tick k.

    The separation command is the supervisor's slow output (it moves at most a few mm per tick):
    taking the previous tick's keeps the ES supervisor off the tick's critical path, so in the
    distributed graph it runs beside formation-hold (docs/distributed.md).
    """

    def __init__(self, s: RunSetup):
        self.receiver = LeaderReceiver(s.config("formation_hold", "link").receiver, s.dt, s.initial_reports[0])
        self.hold = formation_hold(s)
        self.initial_command = s.scenario.initial

    def step(self, k: int, own: State, frame: LinkFrame, previous_command) -> tuple[Commands, LinkDiagnostics]:
        """``previous_command``: the separation command of tick k-1 (None at tick 0: the initial separation)."""
        leader, diag = self.receiver.step(k, frame)
        command = self.initial_command if previous_command is None else previous_command
        return self.hold.step(own, leader, command), diag


def formation_hold(s: RunSetup) -> FormationHold:
    """The follower's formation-hold autopilot, started bumpless at its trim."""
    hold = FormationHold(s.config("formation_hold", "gains"), s.config("formation_hold", "autopilot"), s.leader_trim,
                         s.models.airframe, s.models.engine, s.models.span, s.dt,
                         s.scenario.initial, s.scenario.separation_track)
    s_l, s_f = s.initial_reports
    hold.initialize(s_f, s_l, s.follower_trim)
    return hold


def complementary_filter(s: RunSetup) -> ComplementaryFilter:
    """The follower's complementary filter with the scenario's stages, differential-thrust limit and
    steady aileron share."""
    m, cf = s.models, s.scenario.complementary_filter
    settings = s.config("complementary_filter", "autopilot").complementary_filter
    gains = s.config("complementary_filter", "gains")   # the DPDR gains: the design's (not its tunables)
    K_ar = rudder_gearing(m.airframe.aerodynamics)
    at_limit = m.follower_trim(settings.sideslip_limit_eta_b, settings.sideslip_limit_zeta_b,
                               fixed={"beta_deg": settings.sideslip_limit_deg, "delta_T_kN": 0.0})
    r1_max = rudder_share_limit(at_limit, s.leader_trim, gains.lateral.K_dpdr, gains.lateral.M_dpdr, K_ar,
                                settings.rudder_gearing_sign)
    steady = gains.allocation.steady_aileron if cf.steady_aileron == "allocated" else 0.0
    return ComplementaryFilter(settings, cf.mode, cf.diff_thrust_limit_fraction, K_ar,
                               thrust_gearing(m.isolated_trim("3"), m.isolated_trim("4")), r1_max, s.dt, steady)
