"""Every node of a run in one process, on one events executor, still talking over ROS topics.

Like ROS 2 composition: the same node classes, the same topics and QoS, one process.
"""
from __future__ import annotations

from .aircraft import FollowerNode, LeaderNode
from .base import entry_point
from .clock import ClockNode
from .control import ComplementaryFilterNode, EsSupervisorNode, FormationHoldNode
from .environment import StateLinkNode, TurbulenceNode
from .recorder import RecorderNode

__all__ = ["NODE_CLASSES", "composed_main"]

#: node name -> class, in start order
NODE_CLASSES = {
    "recorder": RecorderNode, "turbulence": TurbulenceNode, "leader": LeaderNode, "state_link": StateLinkNode,
    "follower": FollowerNode, "es_supervisor": EsSupervisorNode, "formation_hold": FormationHoldNode,
    "complementary_filter": ComplementaryFilterNode, "clock": ClockNode,
}


composed_main = entry_point(*NODE_CLASSES.values())
