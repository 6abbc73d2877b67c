"""Formation-hold: the conventional loops remapped to the separations (thesis §6.1).

xi through auto-thrust (a P loop on xi makes the airspeed command, L1799, with a relative-speed
term: docs/controller-design.md K19), zeta through the altitude loops (z -> zeta b, L1844), eta
through the cross-track loops and their PID (y -> eta b, L1887). The separation commands pass
rate limiters outside the loops (1 m/s, L1864, L1933; eta faster in a retreat from severe air,
docs/extremum-seeking.md S17). The follower uses its own states and only what the air-to-air
link carries of the leader: N, E, D, heading and sideslip (Eq. 3.14's Psi*; or, for a
'ground' track, the velocity states and attitude its course is computed from) and vertical
rate (so that the vertical loop's derivative is the relative one, matching z = zeta b).
y-dot comes from the heading (Eq. 5.32) or the follower's ground course (K15).
"""
from __future__ import annotations

import math
from operator import attrgetter

import numpy as np

from ..models._jit import jitable, njit
from ..models.aerodynamics import air_data
from ..models.aircraft import Commands
from ..models.separation import Separation, motion, separation, separation_rate, track_angle
from .autopilot import AutopilotConfig, initialize_bumpless, measured, thrust_range
from .blocks import rate_limited
from .gains import Gains
from .lateral import LateralAutopilot, LatMeasurement, lateral_law
from .longitudinal import LongitudinalAutopilot, LongMeasurement, longitudinal_law

__all__ = ["LEADER_MEASURED", "PARAMS", "hold_measurement", "FormationHold"]

#: the linked leader's AircraftState fields formation-hold uses, in the order its law takes them
LEADER_MEASURED = ("north_m", "east_m", "down_m", "u_m_s", "v_m_s", "w_m_s", "phi_rad", "theta_rad", "psi_rad",
                   "beta_rad", "down_rate_m_s")
#: formation-hold's constants in :attr:`FormationHold.params`, in order: the span [m], the xi loop's
#: K_xi [1/s] and T_xi_d [s], the trim airspeed [m/s], the command rate limiters' steps [m] (eta's twice:
#: its own and a retreat's), and the switches (1.0 on): y-dot from the ground course, Psi* from the
#: leader's air data
PARAMS = ("span", "K_xi", "T_xi_d", "airspeed_trim", "xi_step", "eta_step", "zeta_step", "eta_retreat_step", "course",
          "air_track")
SPAN, K_XI, T_XI_D, V_TRIM, XI_STEP, ETA_STEP, ZETA_STEP, ETA_RETREAT_STEP, COURSE, AIR_TRACK = range(len(PARAMS))


@jitable
def hold_measurement(c, north_m, east_m, down_m, u_m_s, v_m_s, w_m_s, p_rad_s, q_rad_s, r_rad_s, phi_rad, theta_rad,
                     psi_rad, down_rate_m_s, down_accel_m_s2, airspeed_m_s, alpha_rad, beta_rad, elevator_rad,
                     aileron_rad, rudder_rad, leader_north_m, leader_east_m, leader_down_m, leader_u_m_s, leader_v_m_s,
                     leader_w_m_s, leader_phi_rad, leader_theta_rad, leader_psi_rad, leader_beta_rad,
                     leader_down_rate_m_s):
    """(separation, its rate, LongMeasurement values, LatMeasurement values) from the follower's
    MEASURED fields and the linked leader's LEADER_MEASURED ones (``leader_`` before each)."""
    b = c[SPAN]
    velocity_l, course_l = motion(leader_u_m_s, leader_v_m_s, leader_w_m_s, leader_phi_rad, leader_theta_rad,
                                  leader_psi_rad)
    velocity_f, course_f = motion(u_m_s, v_m_s, w_m_s, phi_rad, theta_rad, psi_rad)
    track = track_angle(c[AIR_TRACK] != 0.0, leader_psi_rad, leader_beta_rad, course_l)
    sep = separation((leader_north_m, leader_east_m, leader_down_m), track, (north_m, east_m, down_m), b)
    rate = separation_rate(velocity_l, track, velocity_f, b)
    heading = course_f if c[COURSE] != 0.0 else psi_rad
    ml = (sep.zeta * b, down_rate_m_s - leader_down_rate_m_s, down_accel_m_s2, airspeed_m_s, alpha_rad, q_rad_s,
          elevator_rad)
    mt = (sep.eta * b, airspeed_m_s * math.sin(heading - track), beta_rad, p_rad_s, r_rad_s, phi_rad, aileron_rad,
          rudder_rad, air_data(u_m_s, v_m_s, w_m_s)[2])
    return sep, rate, ml, mt


@njit
def _hold_step(c, commanded, lon_c, lon_x, lat_c, lat_x, xi_b, eta_b, zeta_b, retreat, north_m, east_m, down_m, u_m_s,
               v_m_s, w_m_s, p_rad_s, q_rad_s, r_rad_s, phi_rad, theta_rad, psi_rad, down_rate_m_s, down_accel_m_s2,
               airspeed_m_s, alpha_rad, beta_rad, elevator_rad, aileron_rad, rudder_rad, leader_north_m,
               leader_east_m, leader_down_m, leader_u_m_s, leader_v_m_s, leader_w_m_s, leader_phi_rad,
               leader_theta_rad, leader_psi_rad, leader_beta_rad, leader_down_rate_m_s):
    """(delta_e, delta_a, delta_r, T_h) of FormationHold.step; the rate-limited commands ``commanded`` (3,)
    [m] and the laws' states advanced in place."""
    sep, rate, ml, mt = hold_measurement(
        c, north_m, east_m, down_m, u_m_s, v_m_s, w_m_s, p_rad_s, q_rad_s, r_rad_s, phi_rad, theta_rad, psi_rad,
        down_rate_m_s, down_accel_m_s2, airspeed_m_s, alpha_rad, beta_rad, elevator_rad, aileron_rad, rudder_rad,
        leader_north_m, leader_east_m, leader_down_m, leader_u_m_s, leader_v_m_s, leader_w_m_s, leader_phi_rad,
        leader_theta_rad, leader_psi_rad, leader_beta_rad, leader_down_rate_m_s)
    b = c[SPAN]
    commanded[0] = xi_c = rate_limited(commanded[0], xi_b * b, c[XI_STEP])
    commanded[1] = eta_c = rate_limited(commanded[1], eta_b * b, c[ETA_RETREAT_STEP] if retreat else c[ETA_STEP])
    commanded[2] = zeta_c = rate_limited(commanded[2], zeta_b * b, c[ZETA_STEP])
    # follower too far behind (xi > xi_c) or falling back (xi' > 0) -> fly faster
    airspeed_c = c[V_TRIM] + c[K_XI] * (sep.xi * b - xi_c + c[T_XI_D] * rate.xi * b)
    de, T, _ = longitudinal_law(lon_c, lon_x, ml[0], ml[1], ml[2], ml[3], ml[4], ml[5], ml[6], zeta_c, airspeed_c)
    da, dr, _, _ = lateral_law(lat_c, lat_x, mt[0], mt[1], mt[2], mt[3], mt[4], mt[5], mt[6], mt[7], mt[8], eta_c,
                               0.0)
    return de, da, dr, T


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
        self.params = np.array([span, gains.xi_hold.K_xi, gains.xi_hold.T_xi_d, trim.airspeed,
                                f.xi_command_rate_m_s * dt, f.eta_command_rate_m_s * dt, f.zeta_command_rate_m_s * dt,
                                f.eta_retreat_rate_m_s * dt,
                                float(f.cross_track_rate_from == "course"), float(track == "air")])
        #: the rate-limited separation command (xi, eta, zeta) [m]
        self.commanded = np.array([initial.xi_b * span, initial.eta_b * span, initial.zeta_b * span])

    def measure(self, own, leader):
        """(separation, its rate, longitudinal and lateral measurements) from the follower's and the
        linked leader's states."""
        sep, rate, ml, mt = hold_measurement(self.params, *measured(own), *_leader_measured(leader))
        return Separation._make(sep), Separation._make(rate), LongMeasurement._make(ml), LatMeasurement._make(mt)

    def initialize(self, own, leader, trim) -> None:
        """Start the integrators at the follower's trim (bumpless)."""
        _, _, ml, mt = self.measure(own, leader)
        initialize_bumpless(self.lon, self.lat, ml, mt, trim)

    def step(self, own, leader, command) -> Commands:
        """Demand for this tick; ``command`` has xi_b, eta_b, zeta_b [b] and retreat."""
        de, da, dr, T = _hold_step(self.params, self.commanded, self.lon.params, self.lon.x, self.lat.params,
                                   self.lat.x, command.xi_b, command.eta_b, command.zeta_b, command.retreat,
                                   *measured(own), *_leader_measured(leader))
        return Commands(de, da, dr, T, 0.0)


_leader_measured = attrgetter(*LEADER_MEASURED)
