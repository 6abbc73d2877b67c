"""Severe turbulence: when the follower leaves the wake, and when the air has calmed enough to return.

The thesis advises disengaging formation flight in severe turbulence (thesis §7.4, L2425-L2429); it
gives no test for it. Turbulence levels are gust intensities (MIL-F-8785C; config/turbulence.yaml:
moderate 1.3 m/s, severe 4.7 m/s), and an aircraft measures its gust directly: its inertial velocity
minus its air-relative one (models.aerodynamics.gust_velocity). The watch pools the follower's gust with
the leader's from the link: in the frozen field the leader meets the follower's gust xi/V earlier
(about 2.5 s), so the pool sees severe air before the follower does, and holds twice the samples.

The RMS of the pooled gust components separates the levels by window length (docs/extremum-seeking.md
S17; scripts/gust_levels.py): over 2 s, moderate air stays below 2.8 m/s and severe air's median is 4.4;
over 60 s, moderate stays below 1.7 and severe above 3.5. So severe air is recognised fast, on the short
window, and the air is called calm only on the long one, filled afresh from the recognition: a quiet
moment in severe air does not bring the follower back.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

from ..config import field_range

__all__ = ["SevereAirParams", "SevereAirWatch"]


@dataclass(frozen=True)
class SevereAirParams:
    """``config/extremum_seeking.yaml: severe_air``."""

    recognise_window_s: float = field(metadata=field_range(0.0, 600.0, lo_open=True))
    recognise_gust_m_s: float = field(metadata=field_range(0.0, 100.0, lo_open=True))
    calm_window_s: float = field(metadata=field_range(0.0, 3600.0, lo_open=True))
    calm_gust_m_s: float = field(metadata=field_range(0.0, 100.0, lo_open=True))
    retreat_margin_b: float = field(metadata=field_range(0.0, 5.0))


class _WindowRms:
    """RMS of the gust components of the last ``n`` ticks (fewer at the start): a ring of each tick's
    (sum of squares, count), and their running sums."""

    __slots__ = ("ring", "squares", "count")

    def __init__(self, n: int):
        self.ring = deque(maxlen=n)
        self.squares = 0.0
        self.count = 0

    @property
    def full(self) -> bool:
        return len(self.ring) == self.ring.maxlen

    def step(self, squares: float, count: int) -> float:
        if self.full:
            old_squares, old_count = self.ring[0]
            self.squares -= old_squares
            self.count -= old_count
        self.ring.append((squares, count))
        self.squares += squares
        self.count += count
        return math.sqrt(max(self.squares, 0.0) / self.count) if self.count else 0.0


class SevereAirWatch:
    """Severe air from the gusts the aircraft measure, one tick at a time.

    ``step(gusts)``: this tick's gust vectors [m/s] (the follower's, and the leader's when the link
    delivered a plausible one). True from the tick the RMS of every component over the last
    ``recognise_window_s`` exceeds ``recognise_gust_m_s`` until the tick the RMS over the last
    ``calm_window_s`` (a full window, all of it after the recognition) falls below ``calm_gust_m_s``.
    """

    __slots__ = ("params", "short", "long", "severe")

    def __init__(self, params: SevereAirParams, dt: float):
        self.params = params
        self.short = _WindowRms(max(int(round(params.recognise_window_s / dt)), 1))
        self.long = _WindowRms(max(int(round(params.calm_window_s / dt)), 1))
        self.severe = False

    def step(self, gusts) -> bool:
        p = self.params
        squares, count = 0.0, 0
        for g in gusts:
            squares += g[0] * g[0] + g[1] * g[1] + g[2] * g[2]
            count += 3
        short = self.short.step(squares, count)
        long = self.long.step(squares, count)
        if not self.severe and self.short.full and short > p.recognise_gust_m_s:
            self.severe = True
            self.long = _WindowRms(self.long.ring.maxlen)    # calm means a whole window since
        elif self.severe and self.long.full and long < p.calm_gust_m_s:
            self.severe = False
        return self.severe
