"""The viz node: standard messages for RViz and Foxglove beside the thesis' own (sim/standard.py)."""
from __future__ import annotations

from ..sim.standard import Viewer
from .base import TickNode, entry_point

__all__ = ["VizNode", "viz_main"]


class VizNode(TickNode):
    """/leader/state, /follower/state, /follower/separation_command, /follower/es_status (k) ->
    /leader/odom, /follower/odom (k) and /formation/markers (every tenth tick: 5 Hz)."""

    NAME = "viz"

    def build(self, setup):
        self.viewer = Viewer(setup)

    def on_tick(self, k, leader, follower, command, status):
        return self.viewer.step(k, leader, follower, command, status)


viz_main = entry_point(VizNode)
