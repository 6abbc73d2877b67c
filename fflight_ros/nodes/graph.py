"""The graph of a distributed run: which node subscribes and publishes which topic (no rclpy).

The launcher, the ready handshake (how many subscribers a publisher must see before
the clock starts) and the docs all read this one table; who publishes a data topic is its record's
(sim/topics.DATA_TOPICS).
"""
from __future__ import annotations

from ..sim.standard import MARKERS_TOPIC, STANDARD_TOPICS, TF_STATIC_TOPIC, TF_TOPIC
from ..sim.topics import CLOCK_TOPIC, DATA_TOPICS, RECORDED_PROGRESS_TOPIC, TOPICS

__all__ = ["GRAPH", "PREVIOUS_TICK", "NODES", "RECORDED_TOPICS", "TICK_TOPICS", "expected_subscribers"]

#: what a node publishes besides its data topics (sim/topics.DATA_TOPICS name their publishers)
_ALSO_PUBLISHED = {
    "clock": (CLOCK_TOPIC,), "leader": ("/leader/odom",), "follower": ("/follower/odom",),
    "es_supervisor": (MARKERS_TOPIC, TF_TOPIC, TF_STATIC_TOPIC), "recorder": (RECORDED_PROGRESS_TOPIC,),
}
#: node -> the topics it subscribes to, in the order its on_tick takes them; the recorder takes every
#: data topic and /clock
_SUBSCRIBED = {
    "clock": ("/follower/command", RECORDED_PROGRESS_TOPIC),
    "turbulence": (CLOCK_TOPIC,),
    "leader": ("/leader/gust",),
    "state_link": ("/leader/state",),
    "follower": ("/leader/gust", "/leader/state", "/follower/command"),
    "es_supervisor": ("/follower/separation", "/follower/state", "/follower/command", "/follower/link_diagnostics",
                      "/leader/state", "/link/leader_state"),
    "formation_hold": ("/follower/state", "/link/leader_state", "/follower/separation_command"),
    "complementary_filter": ("/follower/demand",),
    "recorder": (CLOCK_TOPIC, *TOPICS, *STANDARD_TOPICS, TF_STATIC_TOPIC),
}
#: node -> (subscribed topics, published topics)
GRAPH = {name: (subscribed, (*(t.name for t in DATA_TOPICS if t.publisher == name), *_ALSO_PUBLISHED.get(name, ())))
         for name, subscribed in _SUBSCRIBED.items()}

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
