"""The turbulence node (gusts at the leader, one per clock tick) and the air-to-air state link."""
from __future__ import annotations

from ..sim.components import Link, TurbulenceSource
from .base import TickNode, entry_point

__all__ = ["TurbulenceNode", "StateLinkNode", "turbulence_main", "state_link_main"]


class TurbulenceNode(TickNode):
    """/clock(k) -> /leader/gust(k) (the follower applies its own frozen-field delay)."""

    NAME = "turbulence"

    def build(self, setup):
        self.source = TurbulenceSource(setup)

    def on_tick(self, k, _clock):
        return [("/leader/gust", self.source.step(k))]


class StateLinkNode(TickNode):
    """/leader/state(k) -> /link/leader_state(k): what of the leader reaches the follower (the scenario's faults)."""

    NAME = "state_link"

    def build(self, setup):
        self.link = Link(setup)

    def on_tick(self, k, leader):
        return [("/link/leader_state", self.link.step(k, leader))]


turbulence_main = entry_point(TurbulenceNode)
state_link_main = entry_point(StateLinkNode)
