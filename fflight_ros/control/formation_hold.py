"""Formation-hold: the conventional loops remapped to the separations (thesis §6.1).

xi through auto-thrust (a P loop on xi makes the airspeed command, L1799, with a relative-speed
term: docs/controller-design.md K19), zeta through
the altitude loops (z -> zeta b, L1844), eta through the cross-track loops and their
PID (y -> eta b, L1887). The separation commands pass rate limiters outside the loops
(1 m/s, L1864, L1933). The follower uses its own states and only what the air-to-air
link carries of the leader: N, E, D, heading and sideslip (Eq. 3.14's Psi*; or, for a
'ground' track, the velocity states and attitude its course is computed from) and vertical
rate (so that the vertical loop's derivative is the relative one, matching z = zeta b).
y-dot comes from the heading (Eq. 5.32) or the follower's ground course (K15).
"""
from __future__ import annotations

import math

from ..models.aircraft import Commands
from ..models.separation import leader_track, separation, separation_rate, state_motion
from .autopilot import AutopilotConfig, inertial_sideslip, initialize_bumpless, thrust_range
from .blocks import RateLimiter
from .gains import Gains
from .lateral import LateralAutopilot, LatMeasurement
from .longitudinal import LongitudinalAutopilot, LongMeasurement

__all__ = ["FormationHold"]


class FormationHold:
    """Raw surface and thrust demand of the follower for a separation command (xi_c, eta_c, zeta_c) [b].

    Parameters
    ----------
    gains : Gains; config : AutopilotConfig; trim : TrimResult the gains refer to (isolated cruise)
    airframe, engine : parameters; span : b [m]; dt : tick [s]
    initial : SeparationPoint at the start [b] (the rate limiters start there)
    track : Eq. 3.14's Psi* from the leader's 'ground' course or its 'air'-data sideslip (`leader_track`)
    """

    def __init__(self, gains: Gains, config: AutopilotConfig, trim, airframe, engine, span, dt, initial,
                 track="ground"):
        act = airframe.actuators
        self.lon = LongitudinalAutopilot(gains.longitudinal, config.limits, trim, act.elevator, thrust_range(engine),
                                         dt)
        self.lat = LateralAutopilot(gains.lateral, config.limits, trim, act.aileron, act.rudder, dt,
                                    sideslip_tau=config.sideslip.blend_time_constant_s,
                                    roll_observer=config.formation.roll_observer)
        f = config.formation
        self.course = f.cross_track_rate_from == "course"
        self.track = track
        self.b = span
        self.K_xi, self.T_xi_d = gains.xi_hold.K_xi, gains.xi_hold.T_xi_d
        self.trim = trim
        self.rl_xi = RateLimiter(f.xi_command_rate_m_s, dt, initial.xi_b * span)
        self.rl_eta = RateLimiter(f.eta_command_rate_m_s, dt, initial.eta_b * span)
        self.rl_zeta = RateLimiter(f.zeta_command_rate_m_s, dt, initial.zeta_b * span)

    def measure(self, own, leader):
        """(separation, its rate, longitudinal and lateral measurements) from the follower's and the
        linked leader's states."""
        velocity_l, course_l = state_motion(leader)
        velocity_f, course_f = state_motion(own)
        track = leader_track(leader, self.track, course_l)
        sep = separation((leader.north_m, leader.east_m, leader.down_m), track,
                         (own.north_m, own.east_m, own.down_m), self.b)
        rate = separation_rate(velocity_l, track, velocity_f, self.b)
        heading = course_f if self.course else own.psi_rad
        ml = LongMeasurement(sep.zeta * self.b, own.down_rate_m_s - leader.down_rate_m_s, own.down_accel_m_s2,
                             own.airspeed_m_s, own.alpha_rad, own.q_rad_s, own.elevator_rad)
        mt = LatMeasurement(sep.eta * self.b, own.airspeed_m_s * math.sin(heading - track), own.beta_rad,
                            own.p_rad_s, own.r_rad_s, own.phi_rad, own.aileron_rad, own.rudder_rad,
                            inertial_sideslip(own))
        return sep, rate, ml, mt

    def initialize(self, own, leader, trim) -> None:
        """Start the integrators at the follower's trim (bumpless)."""
        _, _, ml, mt = self.measure(own, leader)
        initialize_bumpless(self.lon, self.lat, ml, mt, trim)

    def step(self, own, leader, command) -> Commands:
        """Demand for this tick; ``command`` has xi_b, eta_b, zeta_b."""
        sep, rate, ml, mt = self.measure(own, leader)
        xi_c = self.rl_xi.step(command.xi_b * self.b)
        eta_c = self.rl_eta.step(command.eta_b * self.b)
        zeta_c = self.rl_zeta.step(command.zeta_b * self.b)
        # follower too far behind (xi > xi_c) or falling back (xi' > 0) -> fly faster
        airspeed_c = self.trim.airspeed + self.K_xi * (sep.xi * self.b - xi_c + self.T_xi_d * rate.xi * self.b)
        de, T, _ = self.lon.step(ml, zeta_c, airspeed_c)
        da, dr, _, _ = self.lat.step(mt, eta_c)
        return Commands(de, da, dr, T, 0.0)
