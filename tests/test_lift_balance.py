"""The wake's lift from the follower's own measurements (models/lift_balance.py): at trims in the wake
it equals the wake model's lift increment, as the angle of attack it saves."""
import math

import pytest

from fflight_ros.models.aircraft import Aircraft
from fflight_ros.models.lift_balance import wake_lift_alpha
from fflight_ros.models.wake import increments


@pytest.fixture(scope="module")
def constants(models):
    af, plant = models.airframe, models.plant
    return plant.m, plant.g, models.atmosphere.rho, af.geometry.wing_area_m2, af.aerodynamics.CL_alpha


def _measured(models, trim, wake=None):
    aircraft = Aircraft(models.plant, models.airframe, models.engine, trim, models.integration.dt)
    return aircraft.measure() if wake is None else aircraft.measure(wake=wake.vector())


@pytest.mark.parametrize("eta, zeta", [(1.02, 0.0), (1.05, 0.1), (1.2, 0.0), (1.5, 0.4)])
def test_lift_balance_finds_the_wake_lift(models, constants, eta, zeta):
    """Trimmed in the wake (aileron 0, delta_T 13.2 kN: the ES runs' configuration) the estimate, less
    its isolated-flight value (small terms the balance leaves out, such as the thrust line's tilt), is the wake model's
    delta C_L / C_L,alpha within 1 %."""
    isolated = wake_lift_alpha(_measured(models, models.leader_trim), *constants)
    trim = models.follower_trim(eta, zeta, fixed={"delta_a_deg": 0.0, "delta_T_kN": 13.2})
    wake = models.wake_at(eta, zeta)
    got = wake_lift_alpha(_measured(models, trim, wake), *constants) - isolated
    expected = increments(wake, models.leader_trim.CL).dCL / models.airframe.aerodynamics.CL_alpha
    assert got == pytest.approx(expected, rel=0.01)
    assert abs(isolated) < math.radians(0.05)
