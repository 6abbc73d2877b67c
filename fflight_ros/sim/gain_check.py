"""A gain set flown in turbulence with the actuators' position and rate limits (`fflight design`).

The linear design (control/design.py) knows no saturation. This check flies the scenarios of
Table 5.2 (conventional_LEVEL: the leader on its conventional autopilot, the follower on
formation-hold 20 spans out, outside the wake), nonlinear, for a while, and reports whether both
aircraft stayed under control and how hard the surfaces worked.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .components import RunStopped, stop_reason
from .runner import Formation

__all__ = ["TurbulenceCheck", "check_in_turbulence"]


@dataclass(frozen=True)
class TurbulenceCheck:
    """One level's flight: how long, the largest bank of either aircraft, and the share of ticks
    either one had a surface on its limit [%]."""

    level: str
    duration_s: float
    flown_s: float
    max_bank_deg: float
    aileron_on_limit_pct: float
    rudder_on_limit_pct: float
    lost: str                      # why control was lost ('' when it was not)

    def line(self) -> str:
        verdict = f"LOST: {self.lost}" if self.lost else "ok"
        return (f"  turbulence {self.level:<9s} {self.flown_s:6.0f} of {self.duration_s:.0f} s  max bank "
                f"{self.max_bank_deg:5.1f} deg  aileron on its limit {self.aileron_on_limit_pct:4.1f} %  "
                f"rudder {self.rudder_on_limit_pct:4.1f} %  {verdict}")


def _on_limit(position_rad: float, limits) -> bool:
    lo, hi = math.radians(limits.min_deg), math.radians(limits.max_deg)
    return not (lo + 1e-9 < position_rad < hi - 1e-9)


def check_in_turbulence(models, gains, levels=("moderate", "severe"), duration_s: float = 300.0,
                        seed: int = 1) -> list[TurbulenceCheck]:
    """Fly conventional_LEVEL with ``gains`` for ``duration_s`` [s] in each turbulence level (seeded)."""
    act = models.airframe.actuators
    out = []
    for level in levels:
        scenario = dataclasses.replace(models.config.scenario(f"conventional_{level}"), seed=seed,
                                       duration_s=duration_s)
        f = Formation(models, scenario, gains)
        aileron = rudder = 0
        max_bank, lost = 0.0, ""
        try:
            while f.k < f.setup.run_ticks:           # f.k: the tick being flown
                tick = f.tick()
                states = (tick.leader, tick.follower.state)
                max_bank = max(max_bank, *(abs(s.phi_rad) for s in states))
                aileron += any(_on_limit(s.aileron_rad, act.aileron) for s in states)
                rudder += any(_on_limit(s.rudder_rad, act.rudder) for s in states)
        except (RunStopped, FloatingPointError) as exc:
            lost = stop_reason(exc, f.k * f.dt)
        n = max(f.k, 1)
        out.append(TurbulenceCheck(level, duration_s, f.k * f.dt, float(np.degrees(max_bank)),
                                   100.0 * aileron / n, 100.0 * rudder / n, lost))
    return out
