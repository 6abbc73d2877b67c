"""The graph of a distributed run: which node subscribes and publishes which topic (no rclpy).

The launcher, the ready handshake (how many subscribers a publisher must see before
the clock starts) and the docs all read this one table.
"""
from __future__ import annotations

from ..sim.standard import STANDARD_TOPICS, TF_STATIC_TOPIC, TF_TOPIC
from ..sim.topics import CLOCK_TOPIC, RECORDED_PROGRESS_TOPIC, TOPICS

__all__ = ["GRAPH", "PREVIOUS_TICK", "NODES", "RECORDED_TOPICS", "TICK_TOPICS", "expected_subscribers"]

#: node -> (subscribed topics, published topics); the recorder takes every data topic and /clock
GRAPH = {
    "clock": (("/follower/command", RECORDED_PROGRESS_TOPIC), (CLOCK_TOPIC,)),
    "turbulence": ((CLOCK_TOPIC,), ("/leader/gust",)),
    "leader": (("/leader/gust",), ("/leader/state", "/leader/command", "/leader/odom")),
    "state_link": (("/leader/state",), ("/link/leader_state",)),
    "follower": (("/leader/gust", "/leader/state", "/follower/command"),
                 ("/follower/state", "/follower/separation", "/follower/wake_loads", "/follower/gust",
                  "/follower/odom")),
    "es_supervisor": (("/follower/separation", "/follower/state", "/follower/command",
                       "/follower/link_diagnostics", "/leader/state", "/link/leader_state"),
                      ("/follower/separation_command", "/follower/es_status", "/formation/markers", TF_TOPIC,
                       TF_STATIC_TOPIC)),
    "formation_hold": (("/follower/state", "/link/leader_state", "/follower/separation_command"),
                       ("/follower/demand", "/follower/link_diagnostics")),
    "complementary_filter": (("/follower/demand",), ("/follower/command",)),
    "recorder": ((CLOCK_TOPIC, *TOPICS, *STANDARD_TOPICS, TF_STATIC_TOPIC), (RECORDED_PROGRESS_TOPIC,)),
}

#: inputs a node takes from the previous tick (the follower's command of k-1 feeds tick k; the ES
#: supervisor reacts to the link receiver's status of k-1 and formation-hold follows the ES
#: supervisor's separation command of k-1, which keeps the supervisor off the tick's critical path)
PREVIOUS_TICK = {"follower": ("/follower/command",),
                 "es_supervisor": ("/follower/command", "/follower/link_diagnostics"),
                 "formation_hold": ("/follower/separation_command",)}

#: node names in start order (the clock last: it waits for everybody's "ready")
NODES = tuple(n for n in GRAPH if n != "clock") + ("clock",)

RECORDED_TOPICS = (CLOCK_TOPIC, *TOPICS, *STANDARD_TOPICS, TF_STATIC_TOPIC)

#: the recorded topics with one message every tick (the viewers' standard topics come every tenth, the
#: static transforms once)
TICK_TOPICS = tuple(t for t in RECORDED_TOPICS if t not in STANDARD_TOPICS and t != TF_STATIC_TOPIC)


def expected_subscribers(topic: str, nodes=tuple(GRAPH)) -> int:
    """Subscriptions a publisher of ``topic`` must have matched before the run starts."""
    return sum(topic in GRAPH[name][0] for name in nodes)
