"""ROS params files for a whole run: what each node of the graph gets from one file, checked first.

`fflight launch --params-file FILE` hands the nodes what FILE sets for them; `fflight run --in-process
--params-file FILE` gives the in-process components the same values. Both read the file here first, so a
name no node takes, a value of the wrong type or out of its range is one line and exit status 2 before
anything starts. A node takes each section whose name matches its fully qualified name, later sections
over earlier ones, by rclpy's rule (rclpy/src/rclpy/node.cpp, ``_populate_node_parameters_from_rcl_params``):
``/*`` stands for one namespace token and ``/**`` for any number, so ``/**``, ``/**/formation_hold``,
``/*/formation_hold`` (one namespace deep) and ``/f2/formation_hold`` all reach /f2/formation_hold.
The run's own parameters (RUN_PARAMETERS, and rclpy's) in a file, as `fflight param dump` writes them,
are left out: fflight's options set those.
"""
from __future__ import annotations

import re
from pathlib import Path

from ..config import FflightError
from ..sim.parameters import OWNED

__all__ = ["RUN_PARAMETERS", "params_file_values", "params_file_sections", "write_params_file"]

#: the parameters fflight sets on the nodes from its own options (not a params file's), and rclpy's own
RUN_PARAMETERS = ("scenario", "config_dir", "seed", "duration_s", "graph_nodes", "bag", "mode", "use_sim_time",
                  "start_type_description_service")

_ROS_TYPE = {bool: "a bool", int: "an integer", float: "a double", str: "a string", tuple: "a double array"}


def _flat(tree: dict, prefix: str = "") -> dict:
    """Parameters nested at their dots, flattened: {"a": {"b": 1}} -> {"a.b": 1}."""
    out = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(_flat(value, name + "."))
        else:
            out[name] = value
    return out


def params_file_sections(doc, path: Path, keys: tuple = ()) -> list:
    """[(node name pattern, {parameter: value})] of a params file's YAML ``doc``, in file order: a
    section is a mapping with ``ros__parameters``; the keys above it, joined by '/', name its node
    (namespaces may nest, as rcl_yaml_param_parser reads them)."""
    if not isinstance(doc, dict):
        raise FflightError(f"--params-file {path}: not a ROS params file ({'/'.join(keys) or 'the top'} "
                           "is not a mapping of node names)")
    out = []
    for key, value in doc.items():
        here = (*keys, str(key).strip("/"))
        if not isinstance(value, dict):
            raise FflightError(f"--params-file {path}: not a ROS params file ('{'/'.join(here)}' holds no "
                               "ros__parameters)")
        if "ros__parameters" in value:
            params = value["ros__parameters"]
            if not isinstance(params, dict):
                raise FflightError(f"--params-file {path}: '{'/'.join(here)}': ros__parameters is not a mapping")
            out.append(("/" + "/".join(here), _flat(params)))
        rest = {k: v for k, v in value.items() if k != "ros__parameters"}
        if rest:
            out += params_file_sections(rest, path, here)
    return out


def _matches(pattern: str, fqn: str) -> bool:
    """rclpy's match of a section's node name against a node's fully qualified name."""
    return re.fullmatch(pattern.replace("/*", r"(/\w+)"), fqn) is not None


def params_file_values(path, setup, namespace: str = "") -> dict:
    """node -> {parameter: value} of the tunables ``path`` sets for each node of the run, checked
    against ``setup`` (sim/components.RunSetup: names, types, ranges) and applied to it."""
    import yaml
    path = Path(path)
    if not path.is_file():
        raise FflightError(f"--params-file {path}: no such file")
    try:
        doc = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise FflightError(f"--params-file {path}: not YAML ({str(exc).splitlines()[0]})") from None
    sections = params_file_sections(doc or {}, path)
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    out, stray, taken = {}, {}, set()
    for role in OWNED:
        given = {}
        for pattern, params in sections:
            if _matches(pattern, f"{ns}/{role}"):
                given.update(params)
        known = {t.name: t for t in setup.tunables(role)}
        values = {}
        for name, value in given.items():
            if name in RUN_PARAMETERS:
                continue
            if name not in known:
                stray.setdefault(name, role)
                continue
            taken.add(name)
            values[name] = _typed(path, role, known[name], value)
        out[role] = values
    loose = sorted(set(stray) - taken)
    if loose:
        raise FflightError(f"--params-file {path}: node '{stray[loose[0]]}' has no parameter '{loose[0]}'")
    for role, values in out.items():
        setup.set_parameters(role, values)
    return {role: values for role, values in out.items() if values}


def write_params_file(values: dict, path: Path, namespace: str = "") -> Path:
    """Write node -> {parameter: value} (params_file_values') as a params file of one section per node
    in ``namespace``: what the launched nodes get, exactly what the check accepted."""
    import yaml
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    doc = {f"{ns}/{role}": {"ros__parameters": {k: list(v) if isinstance(v, tuple) else v for k, v in params.items()}}
           for role, params in values.items()}
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def _typed(path: Path, role: str, tunable, value):
    """``value`` as the tunable's ROS type, or the one-line refusal rcl would give."""
    want = tuple if isinstance(tunable.default, tuple) else type(tunable.default)
    have = tuple if isinstance(value, list) else type(value)
    if want is tuple and have is tuple and all(isinstance(v, float) for v in value):
        return tuple(value)
    if have is not want:
        raise FflightError(f"--params-file {path}: {role}: '{tunable.name}' must be {_ROS_TYPE[want]}, "
                           f"found {value!r}")
    return value
