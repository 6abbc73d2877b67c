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

import numpy as np

from ..config import ConfigError, field_range, load
from ._jit import njit
from .actuators import SurfaceActuators, move
from .aerodynamics import air_data, stability_coefficients
from .dynamics import NO_GUST, NO_WAKE_VECTOR, Plant, derivatives, rk4
from .engine import ENGINE_STATE, EngineSet, engine_pair_step

__all__ = ["Commands", "State", "Integration", "Aircraft", "load_integration", "advance", "report"]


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


_FF = ENGINE_STATE.index("fuel_flow_kg_s")


@njit
def advance(c, x, u, surfaces, e, engines, de_c, da_c, dr_c, Th_c, dT_c, gust, wake, dt, substeps):
    """One tick of one aircraft: the state ``x`` (12,) advanced in place; whether it is finite.

    The commands drive the actuators (``surfaces``, actuators.move) and the engines
    (``engines``, engine.engine_pair_step), both updated in place, whose outputs, written
    into ``u`` (5,), are held while the rigid body takes ``substeps`` RK4 steps over ``dt`` [s].
    In place, because a compiled kernel's new array costs more to hand back than the step's sums.
    """
    u[0] = move(surfaces[0], de_c, dt)
    u[1] = move(surfaces[1], da_c, dt)
    u[2] = move(surfaces[2], dr_c, dt)
    u[3], u[4] = engine_pair_step(e, engines, Th_c, dT_c)
    x[:] = rk4(c, x, u, gust, wake, dt / substeps, substeps)
    return math.isfinite(np.sum(x))


@njit
def report(c, x, u, engines, gust, wake, sensed_gusts, out):
    """The values of a :class:`State` into ``out`` (24,), in its field order, for state ``x`` and
    controls ``u``.

    ``engines``: the engine set's states (the fuel flow); ``sensed_gusts``: body velocities
    and rates relative to the air instead of the rigid body's.
    """
    xdot, alpha_dot = derivatives(c, x, u, gust, wake)
    U, V, W, P, Q, R, phi, theta = x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]
    sph, cph, sth, cth = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    # inertial acceleration in body axes = body-frame derivative + omega x v
    ax = xdot[0] + Q * W - R * V
    ay = xdot[1] + R * U - P * W
    az = xdot[2] + P * V - Q * U
    Ur, Vr, Wr = U - gust[0], V - gust[1], W - gust[2]
    Vt, alpha, beta = air_data(Ur, Vr, Wr)
    CL = stability_coefficients(c, Vt, alpha, beta, P - gust[3], Q - gust[4], R - gust[5],
                                alpha_dot, u[0], u[1], u[2])[0]
    if sensed_gusts:
        U, V, W = Ur, Vr, Wr
        P, Q, R = P - gust[3], Q - gust[4], R - gust[5]
    out[0], out[1], out[2] = x[9], x[10], x[11]
    out[3], out[4], out[5], out[6], out[7], out[8] = U, V, W, P, Q, R
    out[9], out[10], out[11] = phi, theta, x[8]
    out[12] = xdot[11]
    out[13] = -sth * ax + cth * sph * ay + cth * cph * az
    out[14], out[15], out[16] = Vt, alpha, beta
    out[17], out[18], out[19], out[20], out[21] = u[0], u[1], u[2], u[3], u[4]
    out[22] = 2.0 * (engines[0, _FF] + engines[1, _FF])
    out[23] = CL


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
        self.substeps = substeps
        self.x = np.array(trim.state(position=position, heading=heading))
        self.surfaces = SurfaceActuators(airframe.actuators, (trim.delta_e, trim.delta_a, trim.delta_r), dt)
        self.engines = EngineSet(engine, dt, trim.T_h, trim.delta_T)
        self.u = np.array(trim.controls)
        #: the values of the last state report (24,), in State's field order
        self.report_values = np.empty(len(State._fields))

    def step(self, cmd: Commands, gust=NO_GUST, wake=NO_WAKE_VECTOR) -> np.ndarray:
        """Advance one tick with ``cmd``.

        gust : ndarray (6,), body-axis air motion; wake : ndarray (8,), WakeLoads.vector().
        Returns the state, ndarray (12,): the aircraft's own, advanced in place (copy it to keep it).
        """
        x = self.x
        if not advance(self.plant.c, x, self.u, self.surfaces.rows, self.engines.e, self.engines.states,
                       cmd[0], cmd[1], cmd[2], cmd[3], cmd[4], gust, wake, self.dt, self.substeps):
            raise FloatingPointError("aircraft state diverged (non-finite)")
        return x

    def measure(self, gust=NO_GUST, wake=NO_WAKE_VECTOR) -> State:
        """The state report of this tick (before integrating it), in the gusts and wake acting now."""
        report(self.plant.c, self.x, self.u, self.engines.states, gust, wake, self.sensed_gusts, self.report_values)
        return State._make(self.report_values.tolist())

    def air(self, gust=NO_GUST):
        """(airspeed [m/s], alpha [rad], beta [rad]) relative to the air."""
        x = self.x
        return air_data(x[0] - gust[0], x[1] - gust[1], x[2] - gust[2])

    @property
    def fuel_flow(self) -> float:
        """Total fuel flow [kg/s]."""
        return self.engines.fuel_flow
