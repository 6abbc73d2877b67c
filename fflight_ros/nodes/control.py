"""The follower's controllers as nodes: formation-hold, the complementary filter, the ES supervisor."""
from __future__ import annotations

from ..sim.components import EsSide, complementary_filter, formation_hold
from .base import TickNode, main_for

__all__ = ["FormationHoldNode", "ComplementaryFilterNode", "EsSupervisorNode", "formation_hold_main",
           "complementary_filter_main", "es_supervisor_main"]


class FormationHoldNode(TickNode):
    """/follower/state, /link/leader_state, /follower/separation_command (k) -> /follower/demand(k)."""

    def __init__(self, **kw):
        super().__init__("formation_hold", **kw)
        self.hold = formation_hold(self.setup)
        self.add_input("/follower/state")
        self.add_input("/link/leader_state")
        self.add_input("/follower/separation_command")
        self.publisher("/follower/demand")
        self.listen_for_done()
        self.start_handshake()

    def on_tick(self, k, own, leader, command):
        return [("/follower/demand", self.hold.step(own, leader, command))]


class ComplementaryFilterNode(TickNode):
    """/follower/demand(k) -> /follower/command(k): aileron trim moved to rudder and differential thrust."""

    def __init__(self, **kw):
        super().__init__("complementary_filter", **kw)
        self.filter = complementary_filter(self.setup)
        self.add_input("/follower/demand")
        self.publisher("/follower/command")
        self.listen_for_done()
        self.start_handshake()

    def on_tick(self, k, demand):
        return [("/follower/command", self.filter.step(demand))]


class EsSupervisorNode(TickNode):
    """/follower/separation, /follower/state (k), /follower/command (k-1) -> separation command, ES status (k)."""

    def __init__(self, **kw):
        super().__init__("es_supervisor", **kw)
        self.es = EsSide(self.setup)
        self.add_input("/follower/separation")
        self.add_input("/follower/state")
        self.add_input("/follower/command", shift=1)
        self.publisher("/follower/separation_command")
        self.publisher("/follower/es_status")
        self.listen_for_done()
        self.start_handshake()

    def on_tick(self, k, separation, own, previous_command):
        if previous_command is not None:
            self.es.observe(previous_command)
        command, status = self.es.step(k, separation[0], own.theta_rad)
        return [("/follower/separation_command", command), ("/follower/es_status", status)]


def formation_hold_main(args=None) -> int:
    return main_for(FormationHoldNode, args=args)


def complementary_filter_main(args=None) -> int:
    return main_for(ComplementaryFilterNode, args=args)


def es_supervisor_main(args=None) -> int:
    return main_for(EsSupervisorNode, args=args)
