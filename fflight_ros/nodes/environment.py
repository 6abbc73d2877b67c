"""The turbulence node (gusts at the leader, one per clock tick) and the air-to-air state link."""
from __future__ import annotations

from ..sim.components import Link, TurbulenceSource
from ..sim.topics import CLOCK_TOPIC
from .base import TickNode, main_for

__all__ = ["TurbulenceNode", "StateLinkNode", "turbulence_main", "state_link_main"]


class TurbulenceNode(TickNode):
    """/clock(k) -> /leader/gust(k) (the follower applies its own frozen-field delay)."""

    def __init__(self, **kw):
        super().__init__("turbulence", **kw)
        self.source = TurbulenceSource(self.setup)
        self.add_input(CLOCK_TOPIC)
        self.publisher("/leader/gust")
        self.listen_for_done()
        self.start_handshake()

    def on_tick(self, k, _clock):
        return [("/leader/gust", self.source.step())]


class StateLinkNode(TickNode):
    """/leader/state(k) -> /link/leader_state(k): the leader as the follower receives it."""

    def __init__(self, **kw):
        super().__init__("state_link", **kw)
        self.link = Link()
        self.add_input("/leader/state")
        self.publisher("/link/leader_state")
        self.listen_for_done()
        self.start_handshake()

    def on_tick(self, k, leader):
        return [("/link/leader_state", self.link.step(leader))]


def turbulence_main(args=None) -> int:
    return main_for(TurbulenceNode, args=args)


def state_link_main(args=None) -> int:
    return main_for(StateLinkNode, args=args)
