"""Atmosphere at the cruise condition (thesis §3.6, L787; docs/model-choices.md A1).

The thesis takes a constant "Standard Atmosphere" density at 12 192 m. ISA
gives 0.30156 kg/m^3, but Table 4.1 is reproduced to its printed rounding only
with a density about 1 % higher; ``density_model`` chooses (docs/model-choices.md).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..config import ConfigError, field_range, load

__all__ = ["Atmosphere", "isa_density", "isa_temperature", "load_atmosphere"]

_R_AIR = 287.05287      # J/(kg K), ISA
_GAMMA = 1.4
_T0, _P0, _LAPSE = 288.15, 101325.0, 0.0065
_H_TROPO = 11000.0
_G_ISA = 9.80665


def isa_temperature(altitude_m: float) -> float:
    """ISA static temperature [K] up to 20 km."""
    if altitude_m <= _H_TROPO:
        return _T0 - _LAPSE * altitude_m
    return _T0 - _LAPSE * _H_TROPO


def isa_density(altitude_m: float) -> float:
    """ISA density [kg/m^3] up to 20 km (troposphere and isothermal layer)."""
    t_tropo = _T0 - _LAPSE * _H_TROPO
    p_tropo = _P0 * (t_tropo / _T0) ** (_G_ISA / (_LAPSE * _R_AIR))
    if altitude_m <= _H_TROPO:
        t = isa_temperature(altitude_m)
        p = _P0 * (t / _T0) ** (_G_ISA / (_LAPSE * _R_AIR))
    else:
        t = t_tropo
        p = p_tropo * math.exp(-_G_ISA * (altitude_m - _H_TROPO) / (_R_AIR * t))
    return p / (_R_AIR * t)


@dataclass(frozen=True)
class Atmosphere:
    """Static, uniform atmosphere (no mean wind) at the cruise altitude.

    ``density_model``: ``calibrated`` uses ``density_kg_m3`` (reproduces
    Table 4.1), ``isa`` the ISA value at ``altitude_m``.
    """

    altitude_m: float = field(metadata=field_range(0.0, 20000.0))
    density_model: str = field(metadata={"choices": ("calibrated", "isa")})
    density_kg_m3: float = field(metadata=field_range(0.0, 1.5, lo_open=True))
    gravity_m_s2: float = field(metadata=field_range(0.0, 20.0, lo_open=True))

    @property
    def rho(self) -> float:
        """Density in use [kg/m^3]."""
        return isa_density(self.altitude_m) if self.density_model == "isa" else self.density_kg_m3

    @property
    def speed_of_sound(self) -> float:
        """ISA speed of sound at the altitude [m/s] (295.07 at 12 192 m)."""
        return math.sqrt(_GAMMA * _R_AIR * isa_temperature(self.altitude_m))

    def check(self) -> None:
        if self.density_model == "isa" and self.altitude_m > 20000.0:
            raise ConfigError("'altitude_m' above the 20 km ISA range")


def load_atmosphere(directory=None, overrides=None) -> Atmosphere:
    """Atmosphere from ``config/atmosphere.yaml``."""
    return load(Atmosphere, "atmosphere.yaml", directory=directory, overrides=overrides)
