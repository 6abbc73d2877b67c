"""`fflight topic list|echo|hz`: a thin look at a live graph (ros2cli is not installable here)."""
from __future__ import annotations

import sys
import time

import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.node import Node

from ..config import FflightError
from ..sim.messages import PACKAGE, message_type
from .base import EVENT_QOS, msg_class

__all__ = ["topic_list", "topic_echo", "topic_hz"]


def _session(wait_s: float):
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
    return lambda data: f"<{len(data)} bytes of {type_name}>"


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
