"""Scenarios: what one run does (config/scenarios/*.yaml)."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

from ..config import ConfigError, FflightError, as_data, build, config_dir, field_range, merge, read_yaml
from ..models.link import LinkFaults

__all__ = ["SeparationPoint", "SeparationShift", "TurbulenceChange", "FilterChoice", "Scenario", "scenario_path",
           "load_scenario", "scenario_names", "OWN_OPTIONS", "SEPARATION_LIMIT_B"]

#: scenario keys with options of their own on the command line (``--seed``/``--seeds``, ``--duration``)
OWN_OPTIONS = {"seed": "--seed", "duration_s": "--duration"}


#: the largest |eta| and |zeta| [b] of a command or a trim: the wake model's reach (sim/setup.py)
SEPARATION_LIMIT_B = 20.0


@dataclass(frozen=True)
class SeparationPoint:
    """A separation [b] (xi behind +, eta starboard +, zeta below +), from ``time_s`` on for a command;
    a command with ``retreat`` is flown at formation-hold's retreat rate in eta."""

    xi_b: float = field(metadata=field_range(1.0, 100.0))
    eta_b: float = field(metadata=field_range(-SEPARATION_LIMIT_B, SEPARATION_LIMIT_B))
    zeta_b: float = field(metadata=field_range(-SEPARATION_LIMIT_B, SEPARATION_LIMIT_B))
    time_s: float = field(default=0.0, metadata=field_range(0.0))
    #: leaving the strong wake: formation-hold moves its eta command at its retreat rate
    retreat: bool = False


@dataclass(frozen=True)
class SeparationShift:
    """Move the leader's wake by (eta_b, zeta_b) [b] from ``time_s`` on (vortex wandering, L2447)."""

    time_s: float = field(metadata=field_range(0.0))
    eta_b: float = field(default=0.0, metadata=field_range(-2.0, 2.0))
    zeta_b: float = field(default=0.0, metadata=field_range(-2.0, 2.0))


@dataclass(frozen=True)
class TurbulenceChange:
    """The turbulence level from ``time_s`` [s] on (a change of the air in mid-run)."""

    time_s: float = field(metadata=field_range(0.0))
    level: str = field(metadata={"choices": ("none", "light", "moderate", "severe")})


@dataclass(frozen=True)
class FilterChoice:
    """Which complementary-filter stages run, the differential-thrust limit (fraction of thrust), and
    whether a steady aileron share stays on the aileron (``allocated``: the least-thrust allocation of
    config/gains.yaml; ``none``: the thesis' filter moves all of it)."""

    mode: str = field(metadata={"choices": ("off", "rudder", "rudder_thrust")})
    diff_thrust_limit_fraction: float = field(default=0.25, metadata=field_range(0.0, 1.0))
    steady_aileron: str = field(default="none", metadata={"choices": ("none", "allocated")})


@dataclass(frozen=True)
class Scenario:
    """One run: duration, seed, turbulence, initial separation, commands over time, filter stages.

    ``warmup_s``: simulated first and not recorded, so a hold starts with the filters settled;
    the recording's sim time starts there and lasts ``duration_s``. ``extremum_seeking`` in the
    file (a mapping: ``enabled`` and any key of config/extremum_seeking.yaml) runs the ES supervisor.
    ``link``: faults of the air-to-air link (models/link.py; the ideal link when absent).
    ``separation_track``: Eq. 3.14's Psi* from the leader's ground course ('ground', the default)
    or its air-data sideslip ('air', the thesis read literally), for the wake and formation-hold alike;
    ``wake_frame``: the follower meets the wake on the leader's present track ('track', Eq. 3.14, the
    default) or where the leader was t* earlier ('path', models/separation.LeaderPath;
    docs/model-choices.md D10); formation-hold measures Eq. 3.14 from the link either way;
    ``cross_track_rate_from``: formation-hold's y-dot for this run ('heading' | 'course'),
    instead of config/autopilot.yaml's (docs/controller-design.md K15, docs/model-choices.md D9);
    ``gust_injection``: config/turbulence.yaml's key for this run ('aerodynamics' | 'states').
    ``turbulence_schedule``: level changes in mid-run (:class:`TurbulenceChange`, in time order);
    ``turbulence`` is the level before the first.
    """

    description: str
    duration_s: float = field(metadata=field_range(0.0, 86400.0, lo_open=True))
    seed: int = field(metadata=field_range(0, 2 ** 63 - 1))
    turbulence: str = field(metadata={"choices": ("none", "light", "moderate", "severe")})
    initial: SeparationPoint
    commands: tuple = ()
    complementary_filter: FilterChoice = FilterChoice("off")
    warmup_s: float = field(default=0.0, metadata=field_range(0.0, 86400.0))
    wake_shift: SeparationShift | None = None
    link: LinkFaults = LinkFaults()
    separation_track: str = field(default="ground", metadata={"choices": ("air", "ground")})
    wake_frame: str = field(default="track", metadata={"choices": ("track", "path")})
    cross_track_rate_from: str | None = field(default=None, metadata={"choices": ("heading", "course")})
    gust_injection: str | None = field(default=None, metadata={"choices": ("aerodynamics", "states")})
    turbulence_schedule: tuple = ()
    name: str = ""
    es: object = None      # ESParams when the scenario runs the extremum-seeking supervisor

    def command_at(self, t: float) -> SeparationPoint:
        """The separation command in force at time t [s] (the initial separation before the first)."""
        current = self.initial
        for c in self.commands:
            if c.time_s <= t + 1e-9:
                current = c
        return current

    def wake_offset(self, t: float) -> tuple[float, float]:
        """(eta_b, zeta_b) [b] the leader's wake has moved by at time t [s] (``wake_shift``; 0 before it)."""
        shift = self.wake_shift
        return (shift.eta_b, shift.zeta_b) if shift is not None and t >= shift.time_s else (0.0, 0.0)


def scenario_names(directory: Path | None = None) -> list[str]:
    """Names of the scenarios under config/scenarios/."""
    d = (directory or config_dir()) / "scenarios"
    return sorted(p.stem for p in d.glob("*.yaml"))


def scenario_path(name_or_path: str, directory: Path | None = None) -> Path:
    """The file of a scenario given by name (config/scenarios/NAME.yaml) or as a path."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = (directory or config_dir()) / "scenarios" / f"{name_or_path}.yaml"
        if not path.is_file():
            names = ", ".join(scenario_names(directory)) or "none"
            raise FflightError(f"scenario '{name_or_path}' not found (available: {names})")
    return path


def _set(data: dict, key: str, value) -> None:
    """Put ``value`` at the dotted ``key`` of the raw scenario ``data`` (a list index as a number:
    ``commands.0.eta_b``); a missing section is created, an extremum_seeking one disabled."""
    parts = key.split(".")
    node = data
    for i, part in enumerate(parts):
        here = ".".join(parts[:i + 1])
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ConfigError(f"'{key}': '{here}' has items 0 to {len(node) - 1}")
            part = int(part)
        elif not isinstance(node, dict):
            raise ConfigError(f"'{key}': '{'.'.join(parts[:i])}' is a value, not a section")
        if last:
            node[part] = value
        else:
            if isinstance(node, dict) and node.get(part) is None:
                # a section the file does not have: setting one of its keys must not switch ES on
                node[part] = {"enabled": False} if here == "extremum_seeking" else {}
            node = node[part]


def load_scenario(name_or_path: str, directory: Path | None = None, overrides: dict | None = None, *,
                  es_base=None) -> Scenario:
    """A scenario by name (config/scenarios/NAME.yaml) or path; errors name the file and key.

    ``overrides``: {dotted key: value} put into the file's data before it is checked, e.g.
    {"initial.eta_b": 1.2, "extremum_seeking.period_s": 40.0, "turbulence": "moderate"}.
    ``es_base``: the ESParams the scenario's extremum_seeking section changes (default: those of
    ``directory``'s extremum_seeking.yaml; sim/setup.Configuration passes its own).
    """
    path = scenario_path(name_or_path, directory)
    data = read_yaml(path)
    where = str(path)
    for key, value in (overrides or {}).items():
        _set(data, key, value)
    commands = data.pop("commands", [])
    if not isinstance(commands, list):
        raise ConfigError(f"{where}: 'commands' must be a list of separations with time_s")
    changes = data.pop("turbulence_schedule", [])
    if not isinstance(changes, list):
        raise ConfigError(f"{where}: 'turbulence_schedule' must be a list of levels with time_s")
    for key in ("name", "es"):
        if key in data:
            raise ConfigError(f"{where}: unknown key '{key}'")
    es_data = data.pop("extremum_seeking", None)
    es = None
    if es_data is not None:
        if not isinstance(es_data, dict):
            raise ConfigError(f"{where}: 'extremum_seeking' must be a mapping")
        es_data = dict(es_data)
        enabled = es_data.pop("enabled", True)
        if not isinstance(enabled, bool):
            raise ConfigError(f"{where}: extremum_seeking: 'enabled' must be true or false")
        from ..control.extremum_seeking import ESParams, load_es
        try:    # checked even when disabled, so that a bad value is never silently ignored
            base = es_base if es_base is not None else load_es(directory or config_dir())
            es = build(ESParams, merge(as_data(base), es_data),
                       str((directory or config_dir()) / "extremum_seeking.yaml"))
        except ConfigError as exc:
            raise ConfigError(f"{where}: extremum_seeking: {exc}") from None
        es = es if enabled else None
    scen = build(Scenario, data, where)
    cmds = tuple(build(SeparationPoint, c, f"{where}: commands[{i}]") for i, c in enumerate(commands))
    if [c.time_s for c in cmds] != sorted(c.time_s for c in cmds):
        raise ConfigError(f"{where}: commands must be in time order")
    schedule = tuple(build(TurbulenceChange, c, f"{where}: turbulence_schedule[{i}]") for i, c in enumerate(changes))
    if [c.time_s for c in schedule] != sorted(c.time_s for c in schedule):
        raise ConfigError(f"{where}: turbulence_schedule must be in time order")
    return dataclasses.replace(scen, commands=cmds, turbulence_schedule=schedule, name=path.stem, es=es)
