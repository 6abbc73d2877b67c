"""The nodes' tunables (no rclpy): names, defaults from config/*.yaml, ranges, and their overrides.

A tunable is one value of a configuration section a node's component uses; its ROS parameter
name is the section and the key's path joined by dots: ``extremum_seeking.period_s``,
``gains.xi_hold.K_xi``, ``autopilot.formation.eta_command_rate_m_s``, ``link.retreat.safe_eta_b``.
Each node owns the sections of its own component (``OWNED``), so the leader's autopilot and
formation-hold each have their own ``gains.*``; a value set for one node changes that node's
component only, in a distributed run and in-process alike.

The default of each tunable is the run's configuration (the YAML files with the scenario's
changes); the range is the configuration dataclass's (config.field_range), so a parameter and
the YAML are checked by the same rule. Matrices (the DPDR gains) are flattened row-major into one array.
"""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass

import numpy as np

from ..config import ConfigError, as_data, build

__all__ = ["OWNED", "SECTIONS", "Tunable", "tunables", "configure", "check_overrides", "to_json"]

#: the configuration sections a run's tunables come from: name -> YAML file
SECTIONS = {"gains": "gains.yaml", "autopilot": "autopilot.yaml", "link": "link.yaml",
            "extremum_seeking": "extremum_seeking.yaml"}

#: node -> the sections (or their parts) its component uses, each its own copy
OWNED = {
    "leader": ("gains", "autopilot.limits", "autopilot.sideslip"),
    "formation_hold": ("gains", "autopilot.limits", "autopilot.sideslip", "autopilot.formation", "link.receiver"),
    "complementary_filter": ("autopilot.complementary_filter",),
    "es_supervisor": ("extremum_seeking", "link.retreat"),
}


@dataclass(frozen=True)
class Tunable:
    """One parameter: its name, default (float, int, str, bool or a tuple of floats) and range."""

    name: str
    default: object
    description: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple = ()


def _leaves(prefix: str, value, meta: dict, where: str):
    """(name, value, field metadata, file) of every scalar or array in a configuration value."""
    if dataclasses.is_dataclass(value):
        for f in dataclasses.fields(value):
            yield from _leaves(f"{prefix}.{f.name}", getattr(value, f.name), dict(f.metadata), where)
    elif isinstance(value, dict):
        for key, item in value.items():
            yield from _leaves(f"{prefix}.{key}", item, meta, where)
    else:
        yield prefix, value, meta, where


def tunables(role: str, sections: dict) -> list[Tunable]:
    """The tunables of node ``role`` with their defaults from ``sections`` (name -> configuration)."""
    out = []
    for owned in OWNED.get(role, ()):
        section, _, part = owned.partition(".")
        value = sections[section]
        if part:
            value = getattr(value, part)
        for name, default, meta, file in _leaves(owned, value, {}, SECTIONS[section]):
            doc = f"config/{file} {name.split('.', 1)[1]}"
            if meta.get("doc"):
                doc += f": {meta['doc']}"
            if meta.get("choices"):
                doc += f" (one of {', '.join(meta['choices'])})"
            if isinstance(default, (list, tuple)):
                if np.ndim(default) > 1:
                    doc += f" (shape {np.shape(default)}, row-major)"
                default = tuple(float(v) for v in np.ravel(np.asarray(default, dtype=float)))
            out.append(Tunable(name, default, doc, meta.get("lo"), meta.get("hi"), tuple(meta.get("choices", ()))))
    return out


def check_overrides(role: str, sections: dict, overrides: dict) -> None:
    """Refuse a value for a name ``role`` does not have (one line, naming it)."""
    known = {t.name for t in tunables(role, sections)}
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise ConfigError(f"node '{role}' has no parameter '{unknown[0]}'")


def configure(section: str, base, overrides: dict):
    """``base`` (the configuration of ``section``) with the overrides whose names start with it,
    validated by the configuration's own rules (a bad value: ConfigError naming the parameter)."""
    mine = {k[len(section) + 1:]: v for k, v in overrides.items() if k.startswith(section + ".")}
    if not mine:
        return base
    data = as_data(base)
    for path, value in mine.items():
        node = data
        *parents, leaf = path.split(".")
        for p in parents:
            node = node[p]
        if isinstance(value, (list, tuple)):
            # an array parameter: the configured value's shape, row-major
            shape = np.shape(node[leaf])
            if len(value) != int(np.prod(shape)):
                raise ConfigError(f"parameter {section}.{path}: {int(np.prod(shape))} values expected "
                                  f"(shape {shape}), found {len(value)}")
            value = np.reshape(np.asarray(value, dtype=float), shape).tolist()
        node[leaf] = value
    return build(type(base), data, f"parameters: {section}")


def to_json(values: dict) -> str:
    """A node's parameter values as one line of JSON (a recording's ``fflight_parameters`` record)."""
    return json.dumps({k: list(v) if isinstance(v, tuple) else v for k, v in sorted(values.items())})
