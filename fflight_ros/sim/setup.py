"""The configuration bundle, every file of one config folder read once into its typed parameters,
and the model bundle built on it: the physics and its trims."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from ..config import ConfigError, FflightError, config_dir, field_range, load
from ..control.autopilot import load_autopilot
from ..control.extremum_seeking import load_es
from ..control.gains import Gains, load_gains
from ..control.link_receiver import load_link
from ..models.aircraft import load_integration
from ..models.airframe import load_airframe
from ..models.atmosphere import load_atmosphere
from ..models.dynamics import Plant
from ..models.engine import load_engine
from ..models.trim import TrimResult, parse_fixed, trim
from ..models.turbulence import load_turbulence
from ..models.wake import WakeGeometry, in_vortex_core, load_wake, wake_loads
from .scenario import SEPARATION_LIMIT_B, Scenario, load_scenario

__all__ = ["TrimConfig", "Configuration", "Models", "SEPARATION_LIMIT_B"]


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


class Configuration:
    """Every file of one config folder, each read and checked once into its typed dataclass: the
    components get their part of it, never the folder.

    gains.yaml and design.yaml are read on first use: `fflight design` writes the gains (a folder
    without them is still one to design on), and the design's module is slow to import. A
    scenario's own values are applied by :meth:`scenario`, a node's ROS parameters by
    sim/components.RunSetup on top of these.
    """

    def __init__(self, directory: Path | None = None):
        self.dir = Path(directory) if directory else config_dir()
        if not self.dir.is_dir():
            raise ConfigError(f"{self.dir}: no such config folder")
        self.airframe = load_airframe(self.dir)
        self.atmosphere = load_atmosphere(self.dir)
        self.engine = load_engine(self.dir)
        self.wake = load_wake(self.dir)
        self.turbulence = load_turbulence(self.dir)
        self.integration = load_integration(self.dir)
        self.trim = load(TrimConfig, "trim.yaml", directory=self.dir)
        self.autopilot = load_autopilot(self.dir)
        self.link = load_link(self.dir)
        self.extremum_seeking = load_es(self.dir)

    @cached_property
    def design(self):
        """config/design.yaml's DesignSpecs."""
        from ..control.design import load_specs
        return load_specs(self.dir)

    @cached_property
    def gains(self) -> Gains:
        """config/gains.yaml (a missing file: the one-line error saying to run `fflight design`)."""
        return load_gains(self.dir)

    def scenario(self, name_or_path: str, overrides: dict | None = None) -> Scenario:
        """A scenario by name or path, its ES section applied to this folder's ES parameters."""
        return load_scenario(name_or_path, self.dir, overrides, es_base=self.extremum_seeking)


class Models:
    """All physics of one configuration folder (:class:`Configuration`), its trims computed on demand."""

    def __init__(self, directory: Path | None = None):
        self.config = Configuration(directory)
        self.dir = self.config.dir
        self.airframe = self.config.airframe
        self.atmosphere = self.config.atmosphere
        self.engine = self.config.engine
        self.wake_params = self.config.wake
        self.turbulence = self.config.turbulence
        self.integration = self.config.integration
        self.trim_config = self.config.trim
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
