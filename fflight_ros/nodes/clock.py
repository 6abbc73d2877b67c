"""The clock node: owns /clock and the tick; lockstep (as fast as the graph answers) or real time.

Tick k+1 is published only when command(k) - the end of the tick's causal chain - is in,
and at most RECORDER_WINDOW_TICKS ahead of what the recorder reports recorded; in
``realtime`` mode also not before t0 + (k+1) dt of wall time. Every other node pairs its
inputs by tick, so the values do not depend on timing in either mode.
"""
from __future__ import annotations

import time

from ..sim.messages import message_type
from ..sim.topics import CLOCK_TOPIC, EVENTS_TOPIC, RECORDED_PROGRESS_TOPIC, decode_event, encode_clock
from .base import EVENT_QOS, RECORDER_WINDOW_TICKS, FlightNode, entry_point, run_parameter

__all__ = ["ClockNode", "clock_main", "MODES"]

MODES = ("lockstep", "realtime")

#: a run that makes no progress for this long [s of wall time] is declared stalled
STALL_S = 30.0

#: the nodes must all be ready within this long [s of wall time] of the clock's start
START_TIMEOUT_S = 120.0


class ClockNode(FlightNode):
    """Publishes /clock tick by tick once every node of ``graph_nodes`` is ready; "done" at the end.

    Extra parameter ``mode``: lockstep | realtime.
    """

    def __init__(self, **kw):
        super().__init__("clock", sim_time=False, **kw)
        self.mode = run_parameter(self, "mode", "lockstep", "lockstep (as fast as the graph goes) or realtime")
        if self.mode not in MODES:
            from ..config import FflightError
            raise FflightError(f"mode '{self.mode}' unknown (choose from {', '.join(MODES)})")
        _, _, s = self.load_setup()
        self.dt_ns, self.dt = s.dt_ns, s.dt
        self.total = s.warmup_ticks + s.run_ticks
        self.waiting_for = set(self.graph_nodes) - {"clock"}
        self.next = 0            # next tick to publish
        self.answered = -1       # last tick whose command came back
        self.recorded = -1       # last tick the recorder has in full
        self.started = False
        self.stopped = ""
        self.t0 = 0.0
        self.last_change = time.monotonic()
        self.overruns = 0
        self.clock_pub = self.publisher(CLOCK_TOPIC)
        self._tick_of = message_type("ActuatorCommand").reader(("tick",))
        self.raw_subscription("/follower/command", self._on_command)
        self.raw_subscription(RECORDED_PROGRESS_TOPIC, self._on_recorded)
        self.raw_subscription(EVENTS_TOPIC, self._on_event, EVENT_QOS)
        self.create_timer(0.5, self._report, clock=self._steady)
        if self.mode == "realtime":
            self.create_timer(self.dt, self._advance, clock=self._steady)
        self.start_handshake()

    def _on_command(self, data) -> None:
        (self.answered,) = self._tick_of(data)
        self._advance()

    def _on_recorded(self, data) -> None:
        self.recorded = decode_event(data).tick
        self._advance()

    def _on_event(self, data) -> None:
        e = decode_event(data)
        if e.event == "ready":
            self.waiting_for.discard(e.node)
            self._advance()
        elif e.event in ("stopped", "error") and not self.stopped:
            self.stopped = f"{e.node}: {e.detail}"
            self._finish()

    def _advance(self) -> None:
        if self.finished.done() or self.stopped:
            return
        if not self.started:
            if self.waiting_for or not self._ready:
                return
            self.started = True
            self.t0 = time.monotonic()
            self.event("started", 0, self.mode)
        k = self.next
        if k >= self.total:
            if self.answered >= self.total - 1 and self.recorded >= self.total - 1:
                self._finish()
            return
        if self.answered < k - 1 or k - self.recorded > RECORDER_WINDOW_TICKS:
            return
        if self.mode == "realtime" and time.monotonic() < self.t0 + k * self.dt:
            return
        if self.mode == "realtime" and time.monotonic() > self.t0 + (k + 1) * self.dt:
            self.overruns += 1
        self.clock_pub.publish(encode_clock(k, self.dt_ns))
        self.next = k + 1
        self.last_change = time.monotonic()

    def _finish(self) -> None:
        if not self.finished.done():
            self.event("done", self.next, self.stopped, self.dt_ns)
            self.finished.set_result(self.next)

    def _report(self) -> None:
        """Progress for the launcher (and anybody watching /fflight/events); stall detection."""
        if self.finished.done():
            return
        if not self.started:
            if time.monotonic() - self.last_change > START_TIMEOUT_S:
                missing = ", ".join(sorted(self.waiting_for)) or "its own subscribers"
                self.stopped = f"clock: not started after {START_TIMEOUT_S:.0f} s, waiting for {missing}"
                self.event("error", 0, self.stopped, self.dt_ns)
                self._finish()
            return
        self.event("progress", self.next, f"overruns={self.overruns}", self.dt_ns)
        if time.monotonic() - self.last_change > STALL_S:
            self.stopped = (f"clock: no progress for {STALL_S:.0f} s at tick {self.next} "
                            f"(command of tick {self.answered}, recorder at {self.recorded})")
            self.event("error", self.next, self.stopped, self.dt_ns)
            self._finish()


clock_main = entry_point(ClockNode)
