"""Configuration: YAML files under ``config/`` loaded into validated dataclasses.

Every parameter lives in a YAML file with its unit in the key name
(``mass_kg``, ``span_m``). A file is read into a frozen dataclass whose fields
declare their allowed range in ``metadata``; unknown keys, missing keys, wrong
types and values out of range raise :class:`ConfigError` naming the file and
the key, which the command line turns into a one-line message and exit
status 2.
"""
from __future__ import annotations

import dataclasses
import math
import os
import types
import typing
from pathlib import Path

import yaml

__all__ = [
    "FflightError",
    "ConfigError",
    "RecordingFailed",
    "config_dir",
    "read_yaml",
    "build",
    "load",
    "field_range",
    "as_data",
    "merge",
]


class FflightError(Exception):
    """An error a user can fix (bad input); the CLI prints it on one line."""


class RecordingFailed(FflightError):
    """A recording could not be written to the end (its disk is full): the run fails (exit status 1)."""


class ConfigError(FflightError, ValueError):
    """A configuration file or value is malformed."""


def share_dirs(package: str) -> list[Path]:
    """Where an installed ``package`` keeps its share/ files: the ament index's prefix (a colcon
    install on AMENT_PREFIX_PATH), then this Python's prefix (a pip or venv install)."""
    out = []
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
        try:
            out.append(Path(get_package_share_directory(package)))
        except (PackageNotFoundError, ValueError, OSError):
            pass                                  # OSError: AMENT_PREFIX_PATH not set
    except ImportError:
        pass
    out.append(Path(os.sys.prefix) / "share" / package)
    return out


def config_dir() -> Path:
    """Folder holding the YAML configuration.

    ``$FFLIGHT_CONFIG_DIR`` if set, else ``config/`` beside the package (a
    checkout), else ``share/fflight_ros/config`` of an installed prefix.
    """
    env = os.environ.get("FFLIGHT_CONFIG_DIR")
    if env:
        if not Path(env).is_dir():
            raise ConfigError(f"FFLIGHT_CONFIG_DIR={env}: not a folder")
        return Path(env)
    checkout = Path(__file__).resolve().parent.parent / "config"
    if checkout.is_dir():
        return checkout
    for candidate in (d / "config" for d in share_dirs("fflight_ros")):
        if candidate.is_dir():
            return candidate
    raise ConfigError("no config folder found: set FFLIGHT_CONFIG_DIR")


def read_yaml(path: str | os.PathLike) -> dict:
    """Read one YAML mapping; errors name the file."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such file") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read ({exc.__class__.__name__})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "syntax error"
        raise ConfigError(f"{path}:{where} YAML syntax error: {problem}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of keys, found {type(data).__name__}")
    return data


def field_range(lo: float | None = None, hi: float | None = None, *,
                lo_open: bool = False, doc: str = "") -> dict:
    """Field metadata declaring the allowed closed (or left-open) interval."""
    return {"lo": lo, "hi": hi, "lo_open": lo_open, "doc": doc}


def _check_number(value, name: str, meta: dict, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{where}: '{name}' must be a number, found {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ConfigError(f"{where}: '{name}' must be finite, found {value}")
    lo, hi = meta.get("lo"), meta.get("hi")
    if lo is not None and (value < lo or (meta.get("lo_open") and value == lo)):
        sign = ">" if meta.get("lo_open") else ">="
        raise ConfigError(f"{where}: '{name}' = {value:g} out of range (must be {sign} {lo:g})")
    if hi is not None and value > hi:
        raise ConfigError(f"{where}: '{name}' = {value:g} out of range (must be <= {hi:g})")
    return value


def _convert(value, tp, name: str, meta: dict, where: str):
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if value is None and len(args) < len(typing.get_args(tp)):
            return None
        return _convert(value, args[0], name, meta, where)
    if dataclasses.is_dataclass(tp):
        return build(tp, value, f"{where}: {name}")
    if tp is float:
        return _check_number(value, name, meta, where)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}: '{name}' must be an integer, found {value!r}")
        _check_number(value, name, meta, where)
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: '{name}' must be true or false, found {value!r}")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: '{name}' must be a string, found {value!r}")
        choices = meta.get("choices")
        if choices and value not in choices:
            raise ConfigError(f"{where}: '{name}' = {value!r} unknown (choose from {', '.join(choices)})")
        return value
    if origin is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            if not isinstance(value, (list, tuple)):
                raise ConfigError(f"{where}: '{name}' must be a list, found {value!r}")
            return tuple(_convert(v, args[0], f"{name}[{i}]", meta, where) for i, v in enumerate(value))
        if not isinstance(value, (list, tuple)) or len(value) != len(args):
            raise ConfigError(f"{where}: '{name}' must be a list of {len(args)} values, found {value!r}")
        return tuple(_convert(v, a, f"{name}[{i}]", meta, where) for i, (v, a) in enumerate(zip(value, args)))
    if origin is dict:
        key_t, val_t = typing.get_args(tp)
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: '{name}' must be a mapping, found {value!r}")
        return {str(k): _convert(v, val_t, f"{name}.{k}", meta, where) for k, v in value.items()}
    raise TypeError(f"unsupported config field type {tp!r}")  # a programming error, not user input


def build(cls, data, where: str):
    """Build dataclass ``cls`` from mapping ``data``, checking every key.

    Parameters
    ----------
    cls : dataclass type
        Fields with ``metadata`` from :func:`field_range` are range-checked;
        fields with a default are optional.
    data : mapping
    where : str
        Prefix for error messages (file and section).
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping, found {data!r}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(map(str, data)) - set(fields))
    if unknown:
        raise ConfigError(f"{where}: unknown key '{unknown[0]}'")
    kwargs = {}
    for name, f in fields.items():
        if name not in data:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise ConfigError(f"{where}: missing key '{name}'")
            continue
        kwargs[name] = _convert(data[name], hints[name], name, dict(f.metadata), where)
    obj = cls(**kwargs)
    check = getattr(obj, "check", None)
    if check is not None:
        try:
            check()
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None
    return obj


def load(cls, filename: str, section: str | None = None, directory: Path | None = None,
         overrides: dict | None = None):
    """Load ``cls`` from ``<config dir>/filename`` (optionally one top-level section).

    ``overrides`` (nested mapping) replaces values before validation, so a
    scenario can change any parameter and still be checked.
    """
    path = (directory or config_dir()) / filename
    data = read_yaml(path)
    where = str(path)
    if section is not None:
        if section not in data:
            raise ConfigError(f"{path}: missing section '{section}'")
        data = data[section]
        where = f"{path}: {section}"
    if overrides:
        data = merge(data, overrides)
    return build(cls, data, where)


def merge(base, extra):
    """Mapping ``base`` with ``extra``'s values put in, section by section (``extra`` wins)."""
    if not isinstance(base, dict) or not isinstance(extra, dict):
        return extra
    out = dict(base)
    for key, value in extra.items():
        out[key] = merge(base.get(key), value) if key in base else value
    return out


def as_data(obj):
    """A configuration dataclass as the nested mapping its YAML file holds (tuples as lists)."""
    if dataclasses.is_dataclass(obj):
        return {f.name: as_data(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {k: as_data(v) for k, v in obj.items()}
    if isinstance(obj, tuple):
        return [as_data(v) for v in obj]
    return obj
