"""One aircraft as a component: actuators, four engines and the 6-DOF rigid body.

``Aircraft.step`` advances one exchange tick: the commands of the tick drive the
actuators and engines (exact per-tick updates), whose outputs are held while the
rigid body is integrated by RK4 sub-steps (DESIGN: state(k) -> state(k+1) with
the commands of tick k).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

from ..config import ConfigError, field_range, load
from .actuators import SurfaceActuators
import numpy as np

from .aerodynamics import air_data, stability_coefficients
from .dynamics import NO_GUST, NO_WAKE_VECTOR, Plant, derivatives, rk4
from .engine import EngineSet

__all__ = ["Commands", "State", "Integration", "Aircraft", "load_integration"]


class Commands(NamedTuple):
    """Actuator and engine commands: surfaces [rad], total and differential thrust [N]."""

    delta_e: float
    delta_a: float
    delta_r: float
    T_h: float
    delta_T: float


class State(NamedTuple):
    """What one aircraft reports each tick (the AircraftState message's fields after tick and name).

    Position NED [m]; body velocities [m/s] and rates [rad/s]; Euler angles [rad]; inertial
    vertical rate and acceleration [m/s, m/s^2] (down +); air data relative to the gusts;
    actual surfaces [rad], thrust and differential thrust [N], fuel flow [kg/s]; isolated C_L.
    """

    north_m: float
    east_m: float
    down_m: float
    u_m_s: float
    v_m_s: float
    w_m_s: float
    p_rad_s: float
    q_rad_s: float
    r_rad_s: float
    phi_rad: float
    theta_rad: float
    psi_rad: float
    down_rate_m_s: float
    down_accel_m_s2: float
    airspeed_m_s: float
    alpha_rad: float
    beta_rad: float
    elevator_rad: float
    aileron_rad: float
    rudder_rad: float
    thrust_n: float
    diff_thrust_n: float
    fuel_flow_kg_s: float
    lift_coefficient: float


@dataclass(frozen=True)
class Integration:
    """``config/sim.yaml``: exchange rate and integration sub-steps per tick."""

    exchange_rate_hz: float = field(metadata=field_range(1.0, 1000.0))
    rk4_substeps: int = field(metadata=field_range(1, 100))

    @property
    def dt(self) -> float:
        """Exchange tick [s]."""
        return 1.0 / self.exchange_rate_hz

    def check(self) -> None:
        if abs(round(self.exchange_rate_hz) - self.exchange_rate_hz) > 1e-9:
            raise ConfigError("'exchange_rate_hz' must be a whole number of ticks per second")


def load_integration(directory=None, overrides=None) -> Integration:
    """Tick and integration settings from ``config/sim.yaml``."""
    return load(Integration, "sim.yaml", section="integration", directory=directory, overrides=overrides)


class Aircraft:
    """A 747 with actuators and engines, started from a trim.

    Parameters
    ----------
    plant : Plant
    airframe : Airframe
    engine : EngineParams
    trim : TrimResult
        Initial state and control positions.
    dt : float
        Exchange tick [s].
    substeps : int
        RK4 sub-steps per tick.
    position : (N, E, D) [m]
    heading : float
        Psi [rad].
    sensed_gusts : bool
        Report the body velocities and rates relative to the air (the gusts superimposed on
        the states, L916) instead of the rigid body's (TurbulenceParams.gust_injection).
    """

    def __init__(self, plant: Plant, airframe, engine, trim, dt: float, substeps: int = 1,
                 position=(0.0, 0.0, 0.0), heading: float = 0.0, sensed_gusts: bool = False):
        self.plant = plant
        self.sensed_gusts = sensed_gusts
        self.dt = dt
        self.h = dt / substeps
        self.substeps = substeps
        self.x = np.array(trim.state(position=position, heading=heading))
        self.surfaces = SurfaceActuators(airframe.actuators, (trim.delta_e, trim.delta_a, trim.delta_r))
        self.engines = EngineSet(engine, dt, trim.T_h, trim.delta_T)
        self.u = np.array(trim.controls)

    def step(self, cmd: Commands, gust=NO_GUST, wake=NO_WAKE_VECTOR) -> np.ndarray:
        """Advance one tick with ``cmd``.

        gust : ndarray (6,), body-axis air motion; wake : ndarray (8,), WakeLoads.vector().
        Returns the new state, ndarray (12,).
        """
        de, da, dr = self.surfaces.step(cmd.delta_e, cmd.delta_a, cmd.delta_r, self.dt)
        Th, dT = self.engines.step(cmd.T_h, cmd.delta_T)
        self.u = u = np.array((de, da, dr, Th, dT))
        x = rk4(self.plant.c, self.x, u, gust, wake, self.h, self.substeps)
        if not math.isfinite(x.sum()):
            raise FloatingPointError("aircraft state diverged (non-finite)")
        self.x = x
        return x

    def measure(self, gust=NO_GUST, wake=NO_WAKE_VECTOR) -> State:
        """The state report of this tick (before integrating it), in the gusts and wake acting now."""
        x, u = self.x, self.u
        xdot, alpha_dot = derivatives(self.plant.c, x, u, gust, wake)
        U, V, W, P, Q, R, phi, theta = (float(v) for v in x[:8])
        sph, cph, sth, cth = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
        # inertial acceleration in body axes = body-frame derivative + omega x v
        ax = xdot[0] + Q * W - R * V
        ay = xdot[1] + R * U - P * W
        az = xdot[2] + P * V - Q * U
        Vt, alpha, beta = air_data(U - gust[0], V - gust[1], W - gust[2])
        CL = stability_coefficients(self.plant.c, Vt, alpha, beta, P - gust[3], Q - gust[4], R - gust[5],
                                    alpha_dot, u[0], u[1], u[2])[0]
        if self.sensed_gusts:
            U, V, W = U - float(gust[0]), V - float(gust[1]), W - float(gust[2])
            P, Q, R = P - float(gust[3]), Q - float(gust[4]), R - float(gust[5])
        return State(float(x[9]), float(x[10]), float(x[11]), U, V, W, P, Q, R, phi, theta, float(x[8]),
                     float(xdot[11]), float(-sth * ax + cth * sph * ay + cth * cph * az), Vt, alpha, beta,
                     float(u[0]), float(u[1]), float(u[2]), float(u[3]), float(u[4]), self.engines.fuel_flow,
                     float(CL))

    def air(self, gust=NO_GUST):
        """(airspeed [m/s], alpha [rad], beta [rad]) relative to the air."""
        x = self.x
        return air_data(x[0] - gust[0], x[1] - gust[1], x[2] - gust[2])

    @property
    def fuel_flow(self) -> float:
        """Total fuel flow [kg/s]."""
        return self.engines.fuel_flow
