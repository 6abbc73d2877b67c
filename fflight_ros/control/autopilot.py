"""Autopilot limits, the leader's conventional autopilot, and bumpless initialisation (thesis Ch. 5)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from operator import attrgetter

import numpy as np

from ..config import field_range, load
from ..models._jit import jitable, njit
from ..models.aerodynamics import air_data
from ..models.aircraft import Commands
from .gains import Gains
from .lateral import LateralAutopilot, LatMeasurement, lateral_law
from .longitudinal import LongitudinalAutopilot, LongMeasurement, longitudinal_law

__all__ = ["Limits", "FormationSettings", "FilterSettings", "AutopilotConfig", "load_autopilot",
           "ConventionalAutopilot", "MEASURED", "measured", "inertial_sideslip", "thrust_range", "initialize_bumpless"]


@dataclass(frozen=True)
class Limits:
    """Command saturations the thesis uses but does not print (docs/controller-design.md K6)."""

    zddot_command_max_m_s2: float = field(metadata=field_range(0.0, None, lo_open=True))
    zdot_command_max_m_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    roll_command_max_deg: float = field(metadata=field_range(0.0, 60.0, lo_open=True))


@dataclass(frozen=True)
class SideslipSettings:
    """The lateral law's sideslip measurement (docs/controller-design.md K17)."""

    blend_time_constant_s: float = field(metadata=field_range(0.0, 600.0))


@dataclass(frozen=True)
class FormationSettings:
    """Separation command rate limits (outside the loops) and the y-dot definition."""

    xi_command_rate_m_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    eta_command_rate_m_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    zeta_command_rate_m_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    eta_retreat_rate_m_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    cross_track_rate_from: str = field(metadata={"choices": ("heading", "course")})
    roll_observer: bool  # the follower's roll-axis disturbance observer (K18)


@dataclass(frozen=True)
class FilterSettings:
    """Complementary filter constants (thesis §6.2)."""

    aileron_to_rudder_time_constant_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    rudder_to_thrust_time_constant_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    rudder_gearing_sign: float = field(metadata=field_range(-1.0, 1.0))
    sideslip_limit_deg: float = field(metadata=field_range(0.0, 10.0, lo_open=True))
    sideslip_limit_eta_b: float = field(metadata=field_range(0.5, 50.0))     # where the limit is set
    sideslip_limit_zeta_b: float = field(metadata=field_range(-5.0, 5.0))


@dataclass(frozen=True)
class AutopilotConfig:
    """``config/autopilot.yaml``."""

    limits: Limits
    sideslip: SideslipSettings
    formation: FormationSettings
    complementary_filter: FilterSettings


def load_autopilot(directory=None, overrides=None) -> AutopilotConfig:
    """Autopilot settings from ``config/autopilot.yaml``."""
    return load(AutopilotConfig, "autopilot.yaml", directory=directory, overrides=overrides)


def inertial_sideslip(s) -> float:
    """Sideslip [rad] of an AircraftState's velocity over the ground (body axes, no air data)."""
    return air_data(s.u_m_s, s.v_m_s, s.w_m_s)[2]


def thrust_range(engine) -> tuple[float, float]:
    """Total thrust command range [N] of four engines."""
    return 4e3 * engine.thrust_min_kN, 4e3 * engine.thrust_max_kN


def initialize_bumpless(lon: LongitudinalAutopilot, lat: LateralAutopilot, ml: LongMeasurement,
                        mt: LatMeasurement, trim) -> None:
    """Set the integrators so the first commands equal ``trim``'s controls (no start-up transient).

    Longitudinal exactly; lateral in the least-squares sense (one integrator, two surfaces).
    """
    g, ref = lon.g, lon.trim
    v = ml.airspeed - ref.airspeed
    lon.x_v = (trim.T_h - ref.T_h + g.K_v_p * v) / (g.K_v_p * g.K_v_i)
    lon.x_dq = (ref.delta_e - g.K_alpha * (ml.alpha - ref.alpha) - g.K_q * ml.q - trim.delta_e) / g.K_zddot_i
    if lon.pid:  # r_z = z, so that the climb-rate command is zero
        lon.x_z = ml.z / g.K_z_pid_i + g.K_z_pid_d * ml.zdot
    gl, ref_l = lat.g, lat.trim
    x = np.array([mt.beta - ref_l.beta, mt.p, mt.r, mt.phi - ref_l.phi])
    need = np.array([trim.delta_a - ref_l.delta_a, trim.delta_r - ref_l.delta_r]) + lat.K @ x
    if lat.roll_observer:
        lat.start_roll_observer(mt.beta - ref_l.beta, mt.p, mt.r, mt.aileron - ref_l.delta_a, mt.rudder - ref_l.delta_r)
    phi_c = float(np.linalg.lstsq(lat.M[:, :1], need, rcond=None)[0][0])
    if lat.pid:  # invert phi_c = K_ydot (K_y (r_y - y) - ydot), r_y = K_yi (x_y - K_yd ydot) at zero error
        r_y = (phi_c / gl.K_ydot + mt.ydot) / gl.K_y + mt.y
        lat.x_y = r_y / gl.K_y_pid_i + gl.K_y_pid_d * mt.ydot


#: the AircraftState fields the autopilots feed back, in the order their laws take them
MEASURED = ("north_m", "east_m", "down_m", "u_m_s", "v_m_s", "w_m_s", "p_rad_s", "q_rad_s", "r_rad_s", "phi_rad",
            "theta_rad", "psi_rad", "down_rate_m_s", "down_accel_m_s2", "airspeed_m_s", "alpha_rad", "beta_rad",
            "elevator_rad", "aileron_rad", "rudder_rad")
#: an AircraftState's MEASURED values, as a tuple
measured = attrgetter(*MEASURED)


@jitable
def conventional_measurement(track, north_source, east_source, north_m, east_m, down_m, u_m_s, v_m_s, w_m_s, p_rad_s,
                             q_rad_s, r_rad_s, phi_rad, theta_rad, psi_rad, down_rate_m_s, down_accel_m_s2,
                             airspeed_m_s, alpha_rad, beta_rad, elevator_rad, aileron_rad, rudder_rad):
    """(LongMeasurement, LatMeasurement) values of the MEASURED fields, for the track through
    (north_source, east_source) [m] along ``track`` [rad]."""
    c, sn = math.cos(track), math.sin(track)
    y = -sn * (north_m - north_source) + c * (east_m - east_source)
    ydot = airspeed_m_s * math.sin(psi_rad - track)
    ml = (down_m, down_rate_m_s, down_accel_m_s2, airspeed_m_s, alpha_rad, q_rad_s, elevator_rad)
    mt = (y, ydot, beta_rad, p_rad_s, r_rad_s, phi_rad, aileron_rad, rudder_rad, air_data(u_m_s, v_m_s, w_m_s)[2])
    return ml, mt


@njit
def _conventional_step(lon_c, lon_x, lat_c, lat_x, down_c, airspeed_c, track, north_source, east_source, north_m,
                       east_m, down_m, u_m_s, v_m_s, w_m_s, p_rad_s, q_rad_s, r_rad_s, phi_rad, theta_rad, psi_rad,
                       down_rate_m_s, down_accel_m_s2, airspeed_m_s, alpha_rad, beta_rad, elevator_rad, aileron_rad,
                       rudder_rad):
    """(delta_e, delta_a, delta_r, T_h) of ConventionalAutopilot.step, the laws' states advanced in place."""
    ml, mt = conventional_measurement(track, north_source, east_source, north_m, east_m, down_m, u_m_s, v_m_s,
                                      w_m_s, p_rad_s, q_rad_s, r_rad_s, phi_rad, theta_rad, psi_rad, down_rate_m_s,
                                      down_accel_m_s2, airspeed_m_s, alpha_rad, beta_rad, elevator_rad, aileron_rad,
                                      rudder_rad)
    de, T, _ = longitudinal_law(lon_c, lon_x, ml[0], ml[1], ml[2], ml[3], ml[4], ml[5], ml[6], down_c, airspeed_c)
    da, dr, _, _ = lateral_law(lat_c, lat_x, mt[0], mt[1], mt[2], mt[3], mt[4], mt[5], mt[6], mt[7], mt[8], 0.0, 0.0)
    return de, da, dr, T


class ConventionalAutopilot:
    """The leader's autopilot: holds its initial altitude (the altitude PID, §5.1.4), the trim airspeed
    and its initial track (Eq. 5.31's P-P cascade).

    Track: the straight line through the initial position along the initial heading (no
    waypoints, L1608).
    """

    def __init__(self, gains: Gains, config: AutopilotConfig, trim, airframe, engine, dt, x0):
        act = airframe.actuators
        self.lon = LongitudinalAutopilot(gains.longitudinal, config.limits, trim, act.elevator, thrust_range(engine),
                                         dt)
        # Eq. 5.31's cascaded P loops: the cross-track PID is formation-hold's (L1887)
        self.lat = LateralAutopilot(gains.lateral, config.limits, trim, act.aileron, act.rudder, dt, pid=False,
                                    sideslip_tau=config.sideslip.blend_time_constant_s)
        self.trim = trim
        self.D_ref = float(x0[11])
        self.track = float(x0[8])
        self.source = (float(x0[9]), float(x0[10]))

    def step(self, s) -> Commands:
        """Commands for AircraftState ``s``."""
        de, da, dr, T = _conventional_step(self.lon.params, self.lon.x, self.lat.params, self.lat.x, self.D_ref,
                                           self.trim.airspeed, self.track, *self.source, *measured(s))
        return Commands(de, da, dr, T, 0.0)
