"""Severe turbulence: when the follower leaves the wake, and when the air has calmed enough to return.

The thesis advises disengaging formation flight in severe turbulence (thesis §7.4, L2425-L2429); it
gives no test for it. The follower's own vertical acceleration says how rough the air is, as it does
for the extremum-seeking supervisor's rough-air mode (docs/extremum-seeking.md S16). Its standard
deviation separates the levels by window length (S17): over 5 s, moderate air stays below about
0.9 m/s^2 and severe air's median is 1.3; over 60 s, moderate stays below 0.8 and severe above 1.5.
So severe air is recognised fast, on the short window, and the air is called calm only on the long
one, filled afresh from the recognition: a quiet moment in severe air does not bring the follower back.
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
    recognise_accel_m_s2: float = field(metadata=field_range(0.0, 100.0, lo_open=True))
    calm_window_s: float = field(metadata=field_range(0.0, 3600.0, lo_open=True))
    calm_accel_m_s2: float = field(metadata=field_range(0.0, 100.0, lo_open=True))
    retreat_margin_b: float = field(metadata=field_range(0.0, 5.0))


class _WindowSpread:
    """Standard deviation of the last ``n`` samples (fewer at the start): a ring and its running sums."""

    __slots__ = ("ring", "s1", "s2")

    def __init__(self, n: int):
        self.ring = deque(maxlen=n)
        self.s1 = self.s2 = 0.0

    @property
    def full(self) -> bool:
        return len(self.ring) == self.ring.maxlen

    def step(self, x: float) -> float:
        if self.full:
            old = self.ring[0]
            self.s1 -= old
            self.s2 -= old * old
        self.ring.append(x)
        self.s1 += x
        self.s2 += x * x
        n = len(self.ring)
        mean = self.s1 / n
        return math.sqrt(max(self.s2 / n - mean * mean, 0.0))


class SevereAirWatch:
    """Severe air from the follower's vertical acceleration, one tick at a time.

    ``step(down_accel)`` [m/s^2] is True from the tick its standard deviation over the last
    ``recognise_window_s`` exceeds ``recognise_accel_m_s2`` until the tick its standard deviation over the
    last ``calm_window_s`` (a full window, all of it after the recognition) falls below ``calm_accel_m_s2``.
    """

    __slots__ = ("params", "short", "long", "severe")

    def __init__(self, params: SevereAirParams, dt: float):
        self.params = params
        self.short = _WindowSpread(max(int(round(params.recognise_window_s / dt)), 1))
        self.long = _WindowSpread(max(int(round(params.calm_window_s / dt)), 1))
        self.severe = False

    def step(self, down_accel: float) -> bool:
        p = self.params
        short = self.short.step(down_accel)
        long = self.long.step(down_accel)
        if not self.severe and self.short.full and short > p.recognise_accel_m_s2:
            self.severe = True
            self.long = _WindowSpread(self.long.ring.maxlen)    # calm means a whole window since
        elif self.severe and self.long.full and long < p.calm_accel_m_s2:
            self.severe = False
        return self.severe
