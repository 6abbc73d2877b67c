"""ROS params files for a whole run: what each node of the graph gets from one file, checked first.

`fflight launch --params-file FILE` hands FILE to every node (each takes its own section, the
``/**`` wildcard, and its namespace's section, as rcl does); `fflight run --in-process
--params-file FILE` gives the in-process components the same values. Both read the file here
first, so a name no node takes, a value of the wrong type or out of its range is one line and
exit status 2 before anything starts.
"""
from __future__ import annotations

from pathlib import Path

from ..config import FflightError
from ..sim.parameters import OWNED

__all__ = ["RUN_PARAMETERS", "params_file_values"]

#: the parameters `fflight launch` sets on the nodes from its own options (not a params file's)
RUN_PARAMETERS = ("scenario", "config_dir", "seed", "duration_s", "graph_nodes", "bag", "mode", "use_sim_time")

_ROS_TYPE = {bool: "a bool", int: "an integer", float: "a double", str: "a string", tuple: "a double array"}


def _section(path: Path, fqn: str) -> dict:
    """{name: python value} the node ``fqn`` takes from the file (rclpy's reading of a params file)."""
    from rclpy.parameter import parameter_dict_from_yaml_file, parameter_value_to_python
    try:
        msgs = parameter_dict_from_yaml_file(str(path), use_wildcard=True, target_nodes=[fqn])
    except RuntimeError as exc:
        if "does not contain any valid parameters" in str(exc):
            return {}
        raise FflightError(f"--params-file {path}: {exc}") from None
    return {name: parameter_value_to_python(m.value) for name, m in msgs.items()}


def params_file_values(path, setup, namespace: str = "") -> dict:
    """node -> {parameter: value} of the tunables ``path`` sets for each node of the run, checked
    against ``setup`` (sim/components.RunSetup: names, types, ranges) and applied to it."""
    import yaml
    path = Path(path)
    if not path.is_file():
        raise FflightError(f"--params-file {path}: no such file")
    try:
        yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise FflightError(f"--params-file {path}: not YAML ({str(exc).splitlines()[0]})") from None
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    out, stray, taken = {}, {}, set()
    for role in OWNED:
        given = _section(path, f"{ns}/{role}")
        known = {t.name: t for t in setup.tunables(role)}
        values = {}
        for name, value in given.items():
            if name in RUN_PARAMETERS:
                raise FflightError(f"--params-file {path}: '{name}' is the run's, set by fflight's own options")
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
