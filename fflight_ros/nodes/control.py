"""The follower's controllers as nodes: formation-hold, the complementary filter, the ES supervisor."""
from __future__ import annotations

from ..sim.components import LinkedFormationHold, SeparationCommander, complementary_filter
from ..sim.standard import MARKERS_TOPIC, MarkerView, TransformView
from .base import TickNode, entry_point

__all__ = ["FormationHoldNode", "ComplementaryFilterNode", "EsSupervisorNode", "formation_hold_main",
           "complementary_filter_main", "es_supervisor_main"]


class FormationHoldNode(TickNode):
    """/follower/state, /link/leader_state (k), /follower/separation_command (k-1) -> /follower/demand,
    /follower/link_diagnostics (k): the link receiver checks what arrived, then formation-hold."""

    NAME = "formation_hold"

    def build(self, setup):
        self.hold = LinkedFormationHold(setup)
        self.link_status = None

    def on_tick(self, k, own, frame, previous_command):
        demand, diagnostics = self.hold.step(k, own, frame, previous_command)
        if diagnostics.status != self.link_status:
            self.get_logger().info(f"tick {k}: link {self.link_status or 'start'} -> {diagnostics.status}")
            self.link_status = diagnostics.status
        return [("/follower/demand", demand), ("/follower/link_diagnostics", diagnostics)]


class ComplementaryFilterNode(TickNode):
    """/follower/demand(k) -> /follower/command(k): aileron trim moved to rudder and differential thrust."""

    NAME = "complementary_filter"

    def build(self, setup):
        self.filter = complementary_filter(setup)

    def on_tick(self, k, demand):
        return [("/follower/command", self.filter.step(demand))]


class EsSupervisorNode(TickNode):
    """/follower/separation, /follower/state (k), /follower/command, /follower/link_diagnostics (k-1),
    /leader/state, /link/leader_state (k) -> separation command, ES status (k), and every tenth tick the formation's
    markers (both aircraft, the wake, its command and estimate) and the aircraft's transforms (/tf;
    /tf_static at the start and at the first recorded tick; sim/standard.py)."""

    NAME = "es_supervisor"

    def build(self, setup):
        self.es = SeparationCommander(setup)
        self.markers = MarkerView(setup, self.frame_prefix)
        self.transforms = TransformView(setup.dt_ns, setup.warmup_ticks, self.frame_prefix)
        self.mode = None

    def on_tick(self, k, separation, own, previous_command, previous_link, leader, frame):
        if previous_command is not None:
            self.es.observe(previous_command)
        command, status = self.es.step(k, separation[0], own,
                                       previous_link.status if previous_link is not None else None, frame)
        if status.mode != self.mode:
            self.get_logger().info(f"tick {k}: ES mode {self.mode or 'start'} -> {status.mode}")
            self.mode = status.mode
        out = [("/follower/separation_command", command), ("/follower/es_status", status)]
        markers = self.markers.step(k, leader, own, command, status)
        if markers is not None:
            out.append((MARKERS_TOPIC, markers))
        return out + self.transforms.step(k, leader, own)


formation_hold_main = entry_point(FormationHoldNode)
complementary_filter_main = entry_point(ComplementaryFilterNode)
es_supervisor_main = entry_point(EsSupervisorNode)
