"""The model bundle: every physics parameter loaded from one config folder, and the trims built on it."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from ..config import ConfigError, FflightError, config_dir, field_range, load
from ..models.aircraft import load_integration
from ..models.airframe import load_airframe
from ..models.atmosphere import load_atmosphere
from ..models.dynamics import Plant
from ..models.engine import load_engine
from ..models.trim import TrimResult, parse_fixed, trim
from ..models.turbulence import load_turbulence
from ..models.wake import WakeGeometry, in_vortex_core, load_wake, wake_loads
from .scenario import SEPARATION_LIMIT_B

__all__ = ["TrimConfig", "Models", "SEPARATION_LIMIT_B"]


@dataclass(frozen=True)
class TrimConfig:
    """``config/trim.yaml``: the named trim requests (user units)."""

    airspeed_m_s: float = field(metadata=field_range(50.0, 340.0))
    flight_path: str = field(metadata={"choices": ("level", "theta_equals_alpha")})
    conditions: dict[str, dict[str, float]] = field(metadata=field_range())
    formation: dict[str, dict[str, float]] = field(metadata=field_range())

    def check(self) -> None:
        for group, label in ((self.conditions, "conditions"), (self.formation, "formation")):
            for name, fixed in group.items():
                try:
                    parse_fixed(fixed)
                except FflightError as exc:
                    raise ConfigError(f"{label}.{name}: {exc}") from None


class Models:
    """All physics of one configuration folder, loaded lazily and validated once."""

    def __init__(self, directory: Path | None = None):
        self.dir = Path(directory) if directory else config_dir()
        if not self.dir.is_dir():
            raise ConfigError(f"{self.dir}: no such config folder")
        self.airframe = load_airframe(self.dir)
        self.atmosphere = load_atmosphere(self.dir)
        self.engine = load_engine(self.dir)
        self.wake_params = load_wake(self.dir)
        self.turbulence = load_turbulence(self.dir)
        self.integration = load_integration(self.dir)
        self.trim_config = load(TrimConfig, "trim.yaml", directory=self.dir)
        self.plant = Plant(self.airframe, self.atmosphere)
        self.wake_geometry = WakeGeometry.build(self.airframe, self.wake_params)

    @property
    def span(self) -> float:
        return self.airframe.geometry.span_m

    @property
    def airspeed(self) -> float:
        return self.trim_config.airspeed_m_s

    @property
    def level(self) -> bool:
        """Trims in level flight (flight path 'level'), or with Theta = alpha (Eqs. 4.1-4.2)."""
        return self.trim_config.flight_path == "level"

    def isolated_trim(self, condition: str = "1", fixed: dict | None = None) -> TrimResult:
        """Trim of Table 4.1 ``condition`` (a key of trim.yaml), or of explicit user-unit ``fixed``."""
        if fixed is None:
            if str(condition) not in self.trim_config.conditions:
                raise FflightError(f"trim condition '{condition}' unknown (choose from "
                                   f"{', '.join(self.trim_config.conditions)})")
            fixed = self.trim_config.conditions[str(condition)]
        return trim(self.plant, parse_fixed(fixed), self.airspeed, engine=self.engine, level=self.level)

    @cached_property
    def leader_trim(self) -> TrimResult:
        """The leader's isolated cruise trim (Condition One)."""
        return self.isolated_trim("1")

    def check_separation(self, eta: float, zeta: float) -> None:
        """Reject a separation the wake model cannot take (non-finite, too far, inside a vortex core)."""
        for name, v in (("eta", eta), ("zeta", zeta)):
            if not math.isfinite(v):
                raise FflightError(f"{name} must be finite, found {v}")
            if abs(v) > SEPARATION_LIMIT_B:
                raise FflightError(f"{name} = {v:g} out of range (|{name}| <= {SEPARATION_LIMIT_B:g} spans)")
        if in_vortex_core(eta, zeta, self.wake_geometry):
            raise FflightError(f"separation (eta={eta:g}, zeta={zeta:g}) is inside the leader's vortex core "
                               f"(radius {self.wake_geometry.mu:g} b at eta = +/-pi/8)")

    def wake_at(self, eta: float, zeta: float, CL_leader: float | None = None):
        """WakeLoads on the follower at (eta, zeta) [b] behind the leader's trim (or given C_L)."""
        CL = self.leader_trim.CL if CL_leader is None else CL_leader
        return wake_loads(eta, zeta, CL, self.wake_geometry)

    def follower_trim(self, eta: float, zeta: float, mode: str = "aileron",
                      fixed: dict | None = None) -> TrimResult:
        """Follower trim in the wake; ``mode`` names trim.yaml's formation entry unless ``fixed`` is given."""
        self.check_separation(eta, zeta)
        if fixed is None:
            if mode not in self.trim_config.formation:
                raise FflightError(f"formation trim mode '{mode}' unknown (choose from "
                                   f"{', '.join(self.trim_config.formation)})")
            fixed = self.trim_config.formation[mode]
        return trim(self.plant, parse_fixed(fixed), self.airspeed, wake=self.wake_at(eta, zeta),
                    engine=self.engine, guess=self.leader_trim, level=self.level)
