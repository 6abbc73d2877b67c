"""Boeing 747 airframe parameters (thesis Appendix A, Tables A.1, A.2, A.4).

Loaded from ``config/airframe.yaml``; every key carries its unit. Angles are
given in degrees in the file and converted to radians here, once.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..config import ConfigError, field_range, load

__all__ = [
    "MassProperties", "Geometry", "AeroDerivatives", "LinearizationPoint",
    "EngineGeometry", "ActuatorLimits", "Actuators", "Airframe", "load_airframe",
]

_POS = field_range(0.0, None, lo_open=True)


def _pos():
    return field(metadata=_POS)


def _any():
    return field(metadata=field_range())


@dataclass(frozen=True)
class MassProperties:
    """Mass and principal inertias (Table A.2). I_xz is listed but neglected (Eq. 3.1, L646)."""

    mass_kg: float = _pos()
    Ixx_kg_m2: float = _pos()
    Iyy_kg_m2: float = _pos()
    Izz_kg_m2: float = _pos()
    Ixz_kg_m2: float = _any()


@dataclass(frozen=True)
class Geometry:
    """Wing and tail geometry (Table A.2); the tail enters the wake model only."""

    wing_area_m2: float = _pos()
    mac_m: float = _pos()
    span_m: float = _pos()
    aspect_ratio: float = _pos()
    tailfin_height_m: float = _pos()          # b_f / 2
    tailfin_arm_m: float = _pos()             # l_f
    tailfin_area_m2: float = _pos()           # S_f
    tailfin_root_z_m: float = _any()          # z_v, negative = above the wing
    tailplane_span_m: float = _pos()          # b_h
    tailplane_arm_m: float = _pos()           # l_T
    tailplane_area_m2: float = _pos()         # S_T
    tailplane_lift_slope_per_rad: float = _pos()  # a_1


@dataclass(frozen=True)
class AeroDerivatives:
    """Stability-axis derivatives of Table A.1 (per rad, per normalised rate, per Mach)."""

    CD_alpha: float = _any()
    CD_M: float = _any()
    CD_beta: float = _any()
    CD_delta: float = _any()     # labelled C_D_delta_a, multiplies delta_R (docs/model-choices.md B4)
    CL_alpha: float = _any()
    CL_delta_e: float = _any()
    CL_M: float = _any()
    CL_alpha_dot: float = _any()
    CL_q: float = _any()
    CY_beta: float = _any()
    CY_p: float = _any()
    CY_r: float = _any()
    CY_delta_a: float = _any()
    CY_delta_r: float = _any()
    Cl_beta: float = _any()
    Cl_p: float = _any()
    Cl_r: float = _any()
    Cl_delta_a: float = _any()
    Cl_delta_r: float = _any()
    Cm_alpha: float = _any()
    Cm_delta_e: float = _any()
    Cm_M: float = _any()
    Cm_alpha_dot: float = _any()
    Cm_q: float = _any()
    Cm_delta_r: float = _any()
    Cm_beta: float = _any()
    Cn_beta: float = _any()
    Cn_p: float = _any()
    Cn_r: float = _any()
    Cn_delta_a: float = _any()
    Cn_delta_r: float = _any()


@dataclass(frozen=True)
class LinearizationPoint:
    """Reference point of the coefficient expansion (Eq. 3.10); not printed in the thesis (docs/model-choices.md A2)."""

    airspeed_m_s: float = _pos()
    alpha_deg: float = field(metadata=field_range(-30.0, 30.0))
    CL: float = _any()
    CD: float = field(metadata=field_range(0.0))
    Cm: float = _any()


@dataclass(frozen=True)
class EngineGeometry:
    """Engine placement and tilt (Table A.2, Eqs. 3.7-3.8).

    ``model``: ``thesis`` = the thesis-compatible load equations (docs/model-choices.md C1,
    they reproduce Table 4.1 Cond. Four); ``physical`` = CG-relative lever arms.
    """

    model: str = field(metadata={"choices": ("thesis", "physical")})
    inboard_m: tuple[float, float, float] = field(metadata=field_range())
    outboard_m: tuple[float, float, float] = field(metadata=field_range())
    cg_x_m: float = _any()
    tilt_up_deg: float = field(metadata=field_range(-15.0, 15.0))
    tilt_inboard_deg: float = field(metadata=field_range(-15.0, 15.0))


@dataclass(frozen=True)
class ActuatorLimits:
    """One surface (Table A.4): limits [deg], rate [deg/s], first-order lag [s]."""

    min_deg: float = field(metadata=field_range(-90.0, 0.0))
    max_deg: float = field(metadata=field_range(0.0, 90.0))
    rate_deg_s: float = field(metadata=field_range(0.0, None, lo_open=True))
    time_constant_s: float = field(metadata=field_range(0.0))


@dataclass(frozen=True)
class Actuators:
    """Elevator, aileron, rudder actuators; ``lag_enabled`` switches the optional lag (default off, L755)."""

    elevator: ActuatorLimits
    aileron: ActuatorLimits
    rudder: ActuatorLimits
    lag_enabled: bool = False


@dataclass(frozen=True)
class Airframe:
    """Everything of ``config/airframe.yaml``."""

    mass: MassProperties
    geometry: Geometry
    aerodynamics: AeroDerivatives
    linearization_point: LinearizationPoint
    engines: EngineGeometry
    actuators: Actuators

    def check(self) -> None:
        g = self.geometry
        ar = g.span_m ** 2 / g.wing_area_m2
        if abs(ar - g.aspect_ratio) > 0.05 * ar:
            raise ConfigError(f"'aspect_ratio' = {g.aspect_ratio:g} inconsistent with span^2/area = {ar:.3f}")

    @property
    def alpha_lp(self) -> float:
        """alpha at the linearization point [rad]."""
        return math.radians(self.linearization_point.alpha_deg)


def load_airframe(directory=None, overrides=None) -> Airframe:
    """Airframe from ``config/airframe.yaml``."""
    return load(Airframe, "airframe.yaml", directory=directory, overrides=overrides)
