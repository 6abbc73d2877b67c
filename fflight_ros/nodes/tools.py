"""`fflight topic list|echo|hz` and `fflight param list|get|dump`: a thin look at a live graph
(ros2cli is not on these wheels).

Without ROS_DOMAIN_ID they look on the domain of the newest `fflight launch` running on this
machine (the note it leaves, nodes/launch.py), with `--launch PID` on that launch's, and say so.
"""
from __future__ import annotations

import os
import sys
import time

import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.node import Node

from ..config import FflightError
from ..sim.messages import PACKAGE, message_type
from .base import EVENT_QOS, msg_class

__all__ = ["use_launch", "topic_list", "topic_echo", "topic_hz", "param_list", "param_get", "param_dump"]


def _find_launch() -> None:
    """Take the domain of the newest running launch when none is set (ROS_DOMAIN_ID wins)."""
    from .launch import running_launches
    if os.environ.get("ROS_DOMAIN_ID"):
        return
    launches = running_launches()
    if launches:
        _take(launches[-1])


def use_launch(pid: int) -> None:
    """Look at the running launch of process ``pid`` (`--launch PID`), whatever ROS_DOMAIN_ID says;
    FflightError naming the running ones if there is none."""
    from .launch import running_launches
    launches = running_launches()
    for note in launches:
        if int(note["pid"]) == pid:
            _take(note)
            return
    running = ", ".join(f"{n['pid']} ({n['scenario']})" for n in launches) or "none"
    raise FflightError(f"--launch {pid}: no fflight launch of that pid runs here (running: {running})")


def _take(note: dict) -> None:
    """Look on the domain of the launch its ``note`` describes, and say which."""
    os.environ["ROS_DOMAIN_ID"] = str(note["domain"])
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    ns = f", namespace {note['namespace']}" if note.get("namespace") else ""
    print(f"fflight: the launch of {note['scenario']} (pid {note['pid']}{ns}) on ROS domain {note['domain']}",
          file=sys.stderr)


def _session(wait_s: float):
    _find_launch()
    rclpy.init()
    node = Node("fflight_topic")
    ex = EventsExecutor()
    ex.add_node(node)
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        ex.spin_once(timeout_sec=0.05)
    return node, ex


def _close(node, ex) -> None:
    ex.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()


def _type_of(node, topic: str, wait_s: float, ex) -> str:
    deadline = time.monotonic() + wait_s
    while True:
        types = dict(node.get_topic_names_and_types())
        if topic in types:
            return types[topic][0]
        if time.monotonic() > deadline:
            raise FflightError(f"topic {topic} not found in the graph (is a run on this ROS_DOMAIN_ID?)")
        ex.spin_once(timeout_sec=0.1)


def topic_list(wait_s: float, out=sys.stdout) -> int:
    """Print every topic with its type after ``wait_s`` of discovery."""
    node, ex = _session(wait_s)
    try:
        for name, types in sorted(node.get_topic_names_and_types()):
            print(f"{name} [{', '.join(types)}]", file=out)
    finally:
        _close(node, ex)
    return 0


def _formatter(type_name: str):
    if type_name.startswith(PACKAGE + "/msg/"):
        mt = message_type(type_name.rsplit("/", 1)[1])

        def fmt(data):
            m = mt.unpack_fields(data)
            lines = [f"header: {{stamp: {m.sec}.{m.nanosec:09d}, frame_id: '{m.frame_id}'}}"]
            lines += [f"{name}: {value!r}" for name, value in m.fields.items()]
            return "\n".join(lines)
        return fmt
    if type_name == "rosgraph_msgs/msg/Clock":
        from ..sim.topics import header_ns
        return lambda data: f"clock: {header_ns(data) / 1e9:.9f}"
    import yaml
    from rclpy.serialization import deserialize_message
    cls = msg_class(type_name)
    return lambda data: yaml.safe_dump(_plain(deserialize_message(data, cls)), sort_keys=False).rstrip()


def _plain(value):
    """A deserialized ROS message as nested dicts and lists, field by field (what echo prints)."""
    if hasattr(value, "get_fields_and_field_types"):
        return {name: _plain(getattr(value, name)) for name in value.get_fields_and_field_types()}
    if isinstance(value, (list, tuple)) or hasattr(value, "tolist"):
        return [_plain(v) for v in (value.tolist() if hasattr(value, "tolist") else value)]
    return value


def topic_echo(topic: str, count: int, wait_s: float, out=sys.stdout) -> int:
    """Print ``count`` messages of ``topic`` (0: until Ctrl-C), fields by name."""
    node, ex = _session(0.0)
    got = [0]
    try:
        type_name = _type_of(node, topic, wait_s, ex)
        fmt = _formatter(type_name)

        def on_message(data):
            if count and got[0] >= count:
                return
            got[0] += 1
            print(fmt(data) + "\n---", file=out, flush=True)
        node.create_subscription(msg_class(type_name), topic, on_message, EVENT_QOS if topic.startswith("/fflight/")
                                 else 100, raw=True)
        while not count or got[0] < count:
            ex.spin_once(timeout_sec=0.1)
    except KeyboardInterrupt:
        pass
    finally:
        _close(node, ex)
    return 0


def topic_hz(topic: str, duration_s: float, wait_s: float, out=sys.stdout) -> int:
    """Print the message rate of ``topic`` every second (wall time) for ``duration_s`` (0: until Ctrl-C)."""
    node, ex = _session(0.0)
    stamps: list = []
    try:
        type_name = _type_of(node, topic, wait_s, ex)
        node.create_subscription(msg_class(type_name), topic, lambda data: stamps.append(time.monotonic()), 100,
                                 raw=True)
        t0 = last = time.monotonic()
        while not duration_s or time.monotonic() - t0 < duration_s:
            ex.spin_once(timeout_sec=0.05)
            now = time.monotonic()
            if now - last >= 1.0:
                window = [t for t in stamps if t > now - 1.0]
                print(f"{topic}: {len(window)} msg/s over the last second, {len(stamps)} in all", file=out, flush=True)
                last = now
    except KeyboardInterrupt:
        pass
    finally:
        _close(node, ex)
    return 0


def _target(name: str) -> str:
    return name if name.startswith("/") else "/" + name


def _client(node_name: str, wait_s: float):
    """(node, executor, AsyncParameterClient) of the running node ``node_name``, its services found."""
    from rclpy.parameter_client import AsyncParameterClient
    node, ex = _session(0.0)
    client = AsyncParameterClient(node, _target(node_name))
    deadline = time.monotonic() + wait_s
    while not client.services_are_ready():
        if time.monotonic() > deadline:
            _close(node, ex)
            raise FflightError(f"node {_target(node_name)} not found (is a run on this ROS_DOMAIN_ID?)")
        ex.spin_once(timeout_sec=0.1)
    return node, ex, client


def _call(ex, future, wait_s: float, what: str):
    deadline = time.monotonic() + wait_s
    while not future.done():
        if time.monotonic() > deadline:
            raise FflightError(f"{what}: no answer within {wait_s:g} s")
        ex.spin_once(timeout_sec=0.05)
    return future.result()


def _values(node_name: str, wait_s: float, names=None) -> dict:
    """{name: python value} of ``names`` (default: every parameter) of a running node."""
    from rclpy.parameter import parameter_value_to_python
    node, ex, client = _client(node_name, wait_s)
    try:
        known = sorted(_call(ex, client.list_parameters(), wait_s, "list_parameters").result.names)
        missing = [n for n in names or () if n not in known]
        if missing:
            raise FflightError(f"node {_target(node_name)} has no parameter '{missing[0]}'")
        names = known if names is None else list(names)
        values = _call(ex, client.get_parameters(list(names)), wait_s, "get_parameters").values
        out = {}
        for name, v in zip(names, values, strict=True):
            value = parameter_value_to_python(v)
            out[name] = list(value) if not isinstance(value, (bool, int, float, str)) else value
        return out
    finally:
        _close(node, ex)


def param_list(node_name: str, wait_s: float, out=sys.stdout) -> int:
    """Print the names of a running node's parameters, one a line."""
    for name in _values(node_name, wait_s):
        print(name, file=out)
    return 0


def param_get(node_name: str, names, wait_s: float, out=sys.stdout) -> int:
    """Print ``name: value`` of each of ``names``."""
    for name, value in _values(node_name, wait_s, names).items():
        print(f"{name}: {value!r}", file=out)
    return 0


def param_dump(node_name: str, wait_s: float, out=sys.stdout) -> int:
    """Print a running node's parameters as a ROS params file (names nested at their dots, as
    `ros2 param dump` writes them), which a node's ``--ros-args --params-file`` takes back."""
    import yaml
    tree: dict = {}
    for name, value in _values(node_name, wait_s).items():
        *parents, leaf = name.split(".")
        branch = tree
        for p in parents:
            branch = branch.setdefault(p, {})
        branch[leaf] = value
    print(yaml.safe_dump({_target(node_name): {"ros__parameters": tree}}, sort_keys=True), end="", file=out)
    return 0
