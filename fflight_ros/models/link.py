"""The air-to-air link as a faulty channel: latency, jitter, dropouts, bursts, blackouts, loss, corruption.

The leader sends its state report every tick. The channel decides, from the scenario's
``link`` section and its own seeded random stream, what happens to it: lost (a random
dropout, a burst, a scheduled blackout, total loss from some time on), corrupted (one field
made NaN or absurd), and how many ticks it is in flight (fixed latency plus uniform jitter).
At each tick it delivers the newest state arriving then, so a jittered older state that
arrives after a newer one is delivered later and the receiver must reject it as stale.

What the follower does with it is control/link_receiver.py; this module only models the radio.
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field
from typing import NamedTuple

from ..config import ConfigError, field_range
from .aircraft import State

__all__ = ["Window", "LinkFaults", "LinkFrame", "Channel"]


@dataclass(frozen=True)
class Window:
    """A time window [start_s, start_s + duration_s) of the run's sim time."""

    start_s: float = field(metadata=field_range(0.0))
    duration_s: float = field(metadata=field_range(0.0, lo_open=True))

    def contains(self, t: float) -> bool:
        return self.start_s <= t < self.start_s + self.duration_s


@dataclass(frozen=True)
class LinkFaults:
    """A scenario's ``link`` section (all off by default: the ideal link).

    latency_ticks, jitter_ticks : every state is in flight latency + U{0..jitter} ticks
    dropout_probability : each state is lost with this probability (independently)
    burst_rate_per_s, burst_duration_s : bursts start at this mean rate; a burst loses every
        state for its duration
    corruption_probability : a delivered state has one field (chosen uniformly) corrupted:
        ``corruption`` nan (NaN), out_of_range (set to ``out_of_range_value``) or mixed (either)
    blackouts : windows in which every state is lost; lost_from_s : total loss from then on
    """

    latency_ticks: int = field(default=0, metadata=field_range(0, 1000))
    jitter_ticks: int = field(default=0, metadata=field_range(0, 1000))
    dropout_probability: float = field(default=0.0, metadata=field_range(0.0, 1.0))
    burst_rate_per_s: float = field(default=0.0, metadata=field_range(0.0, 10.0))
    burst_duration_s: float = field(default=0.0, metadata=field_range(0.0, 3600.0))
    corruption_probability: float = field(default=0.0, metadata=field_range(0.0, 1.0))
    corruption: str = field(default="mixed", metadata={"choices": ("nan", "out_of_range", "mixed")})
    out_of_range_value: float = field(default=1.0e9, metadata=field_range(-1e300, 1e300))
    blackouts: tuple[Window, ...] = ()
    lost_from_s: float | None = field(default=None, metadata=field_range(0.0))

    def check(self) -> None:
        if self.burst_rate_per_s > 0.0 and self.burst_duration_s <= 0.0:
            raise ConfigError("'burst_duration_s' must be > 0 when 'burst_rate_per_s' is")


class LinkFrame(NamedTuple):
    """What the link delivers at one tick: the LinkFrame message's fields after the tick."""

    received: bool
    fault: str               # what the channel did to the state sent this tick (msg/LinkFrame.msg lists them)
    sent_tick: int           # when the leader measured ``state`` (0 when nothing arrived)
    state: State | None      # as received, possibly corrupted


class Channel:
    """The radio between the aircraft; ``step(k, state)`` once per tick.

    rng : numpy Generator of this channel alone (so link faults never change the turbulence);
    it is drawn the same number of times every tick, so a fault never shifts later draws.
    """

    def __init__(self, faults: LinkFaults, dt: float, rng):
        self.f = faults
        self.dt = dt
        self.rng = rng
        self._ideal = faults == LinkFaults()   # every state straight through, no draws
        self._flight: list = []     # heap of (arrival tick, sent tick, state as sent)
        self._burst_end = -1        # first tick after the current burst
        self._burst_ticks = max(1, int(round(faults.burst_duration_s / dt)))

    def _fate(self, k: int, u) -> str:
        f, t = self.f, k * self.dt
        if f.lost_from_s is not None and t >= f.lost_from_s - 1e-9:
            return "lost"
        if any(w.contains(t + 1e-9) for w in f.blackouts):
            return "blackout"
        if k < self._burst_end:
            return "burst"
        if u[1] < f.burst_rate_per_s * self.dt:
            self._burst_end = k + self._burst_ticks
            return "burst"
        if u[0] < f.dropout_probability:
            return "dropped"
        if u[2] < f.corruption_probability:
            nan = f.corruption == "nan" or (f.corruption == "mixed" and u[4] < 0.5)
            return "corrupt_nan" if nan else "corrupt_range"
        return "none"

    def _corrupt(self, state: State, fault: str, u: float) -> State:
        values = list(state)
        i = min(int(u * len(values)), len(values) - 1)
        values[i] = math.nan if fault == "corrupt_nan" else self.f.out_of_range_value
        return State(*values)

    def step(self, k: int, state: State) -> LinkFrame:
        """Send the leader's ``state`` of tick k; return what arrives at the follower at tick k."""
        if self._ideal:
            return LinkFrame(True, "none", k, state)
        # drop, burst, corrupt?, which field, nan or range, jitter
        u = self.rng.random(6)
        fault = self._fate(k, u)
        if fault in ("none", "corrupt_nan", "corrupt_range"):
            sent = state if fault == "none" else self._corrupt(state, fault, u[3])
            delay = self.f.latency_ticks + min(int(u[5] * (self.f.jitter_ticks + 1)), self.f.jitter_ticks)
            heapq.heappush(self._flight, (k + delay, k, sent))
        newest = None
        while self._flight and self._flight[0][0] <= k:
            _, sent_tick, sent = heapq.heappop(self._flight)
            if newest is None or sent_tick > newest[0]:
                newest = (sent_tick, sent)
        if newest is None:
            return LinkFrame(False, fault, 0, None)
        return LinkFrame(True, fault, newest[0], newest[1])
