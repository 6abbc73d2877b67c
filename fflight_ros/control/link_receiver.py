"""The follower's receiver of the air-to-air link: validate, dead-reckon, and say when the link is lost.

Every frame that arrives is checked before any controller sees it: every field finite, each
field inside its plausible range (config/link.yaml ``receiver.limits``), newer than the state
in use (jitter delivers some out of order), and the position where dead reckoning expects it.
A rejected frame is counted and dropped. Between accepted states, and across the latency of
every state, the leader's position is dead-reckoned from its last accepted state with a
low-passed inertial velocity (the mean velocity between consecutive accepted states; the
first from the briefing state's body velocities turned to NED), so formation-hold always
sees the leader *now*; every other field is held.

When the newest accepted state is older than ``lost_after_s`` the link is lost: the ES
supervisor stops seeking and retreats (:func:`retreat`); once accepted states have kept the
age below that for ``recovered_after_s`` it resumes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

from ..config import ConfigError, field_range, load
from ..models.aircraft import State
from ..models.separation import state_ned_velocity
from .blocks import low_pass_step

__all__ = ["ReceiverParams", "RetreatParams", "LinkConfig", "load_link", "LinkDiagnostics", "LeaderReceiver",
           "limit_indices", "out_of_range", "retreat", "LOST_STATUSES"]

#: receiver statuses in which the follower must not rely on the leader's data
LOST_STATUSES = ("lost", "recovering")

_POSITION = ("north_m", "east_m", "down_m")


@dataclass(frozen=True)
class ReceiverParams:
    """``config/link.yaml: receiver``."""

    lost_after_s: float = field(metadata=field_range(0.0, 600.0, lo_open=True))
    recovered_after_s: float = field(metadata=field_range(0.0, 600.0))
    velocity_time_constant_s: float = field(metadata=field_range(0.0, 600.0, lo_open=True))
    max_position_jump_m: float = field(metadata=field_range(0.0, 1e5, lo_open=True))
    position_jump_growth_m_s: float = field(metadata=field_range(0.0, 1e4))
    limits: dict[str, tuple[float, float]]

    def check(self) -> None:
        known = set(State._fields) - set(_POSITION)
        for name, (lo, hi) in self.limits.items():
            if name not in known:
                raise ConfigError(f"limits: unknown field '{name}' (one of {', '.join(sorted(known))})")
            if not lo < hi:
                raise ConfigError(f"limits: '{name}' must be [low, high] with low < high")
        missing = sorted(known - set(self.limits))
        if missing:
            raise ConfigError(f"limits: missing field '{missing[0]}' (every linked field needs a range)")


@dataclass(frozen=True)
class RetreatParams:
    """``config/link.yaml: retreat``: where the follower goes while the link is lost."""

    safe_eta_b: float = field(metadata=field_range(1.0, 20.0))
    margin_b: float = field(metadata=field_range(0.0, 5.0))


@dataclass(frozen=True)
class LinkConfig:
    """``config/link.yaml``: the receiver's checks and timeouts, and the retreat."""

    receiver: ReceiverParams
    retreat: RetreatParams


def load_link(directory=None) -> LinkConfig:
    """The receiver and retreat parameters of ``config/link.yaml``."""
    return load(LinkConfig, "link.yaml", directory=directory)


class LinkDiagnostics(NamedTuple):
    """The LinkDiagnostics message's fields after the tick."""

    status: str
    accepted: bool
    data_age_s: float
    received: int
    accepted_total: int
    missing: int
    rejected_nonfinite: int
    rejected_range: int
    rejected_stale: int
    last_rejection: str


def limit_indices(limits: dict[str, tuple[float, float]], fields=None) -> list[tuple[int, float, float]]:
    """(State index, low, high) of each of ``fields`` (default: every one ``limits`` has), from
    ReceiverParams.limits: the range checks in the form the per-tick checks index with."""
    return [(State._fields.index(n), *limits[n]) for n in (limits if fields is None else fields)]


def out_of_range(state: State, indices) -> tuple[int, float, float] | None:
    """The entry (State index, low, high) of ``indices`` (:func:`limit_indices`) whose field is the first
    outside its range (a NaN always is), or None: the receiver's content check."""
    for entry in indices:
        if not entry[1] <= state[entry[0]] <= entry[2]:
            return entry
    return None


class LeaderReceiver:
    """``step(k, frame) -> (leader estimate at tick k, LinkDiagnostics)`` once per tick.

    Parameters
    ----------
    params : ReceiverParams; dt : tick [s]
    initial : the leader's state of tick 0 (known before the run starts: the formation's briefing)
    """

    def __init__(self, params: ReceiverParams, dt: float, initial: State):
        self.params, self.dt = params, dt
        self.last, self.last_tick = initial, 0
        self._linked = False        # a state of the link accepted yet (else ``last`` is the briefing's)
        self.velocity = state_ned_velocity(initial)
        self._limits = limit_indices(params.limits)
        self._recover_ticks = int(round(params.recovered_after_s / dt))
        self._velocity_step = low_pass_step(params.velocity_time_constant_s, dt)
        self._good_ticks = 0
        self.status = "ok"
        self.counts = dict(received=0, accepted_total=0, missing=0, rejected_nonfinite=0, rejected_range=0,
                           rejected_stale=0)
        self.last_rejection = ""

    def predict(self, k: int) -> State:
        """The leader at tick k: position dead-reckoned from the last accepted state, the rest held."""
        if k == self.last_tick:
            return self.last
        n, e, d = self._position(k)
        return self.last._replace(north_m=n, east_m=e, down_m=d)

    def _position(self, k: int) -> tuple[float, float, float]:
        """The leader's (N, E, D) [m] at tick k, dead-reckoned from the last accepted state."""
        age = (k - self.last_tick) * self.dt
        s, v = self.last, self.velocity
        return s.north_m + v[0] * age, s.east_m + v[1] * age, s.down_m + v[2] * age

    def _reject_reason(self, k: int, sent_tick: int, s: State) -> tuple[str, str] | None:
        """(counter, reason) when the frame must be rejected, else None."""
        if not math.isfinite(sum(s)):     # a NaN or an infinity makes the sum one (or it overflowed)
            for name, value in zip(State._fields, s):
                if not math.isfinite(value):
                    return "rejected_nonfinite", f"tick {k}: {name} is {value}"
        outside = out_of_range(s, self._limits)
        if outside is not None:
            i, lo, hi = outside
            return "rejected_range", f"tick {k}: {State._fields[i]} = {s[i]:g} outside [{lo:g}, {hi:g}]"
        jump = math.dist((s.north_m, s.east_m, s.down_m), self._position(sent_tick))
        gap = abs(sent_tick - self.last_tick) * self.dt
        allowed = self.params.max_position_jump_m + self.params.position_jump_growth_m_s * gap
        if jump > allowed:
            return "rejected_range", f"tick {k}: position {jump:.0f} m from where it was expected (> {allowed:.0f} m)"
        # content first, so a corrupt frame counts as corrupt even when it also arrived late
        if sent_tick > k or sent_tick < self.last_tick or (sent_tick == self.last_tick and self._linked):
            return "rejected_stale", f"tick {k}: state of tick {sent_tick} not newer than tick {self.last_tick}"
        return None

    def _accept(self, sent_tick: int, s: State) -> None:
        ticks = sent_tick - self.last_tick
        if ticks > 0:
            span, last = ticks * self.dt, self.last
            # the velocity's low-pass over the span (one tick's step kept: nearly every frame is the next tick's)
            a = self._velocity_step if ticks == 1 else low_pass_step(self.params.velocity_time_constant_s, span)
            vn, ve, vd = self.velocity
            self.velocity = (vn + a * ((s.north_m - last.north_m) / span - vn),
                             ve + a * ((s.east_m - last.east_m) / span - ve),
                             vd + a * ((s.down_m - last.down_m) / span - vd))
        self.last, self.last_tick, self._linked = s, sent_tick, True

    def step(self, k: int, frame) -> tuple[State, LinkDiagnostics]:
        """``frame``: a models.link.LinkFrame (received, fault, sent_tick, state); its fault is never read."""
        c = self.counts
        accepted = False
        if frame.received:
            c["received"] += 1
            why = self._reject_reason(k, frame.sent_tick, frame.state)
            if why is None:
                self._accept(frame.sent_tick, frame.state)
                c["accepted_total"] += 1
                accepted = True
            else:
                c[why[0]] += 1
                self.last_rejection = why[1]
        else:
            c["missing"] += 1
        age = (k - self.last_tick) * self.dt
        fresh = age <= self.params.lost_after_s + 1e-9
        if not fresh:
            self.status, self._good_ticks = "lost", 0
        elif self.status in LOST_STATUSES:
            self._good_ticks += 1
            self.status = "ok" if self._good_ticks > self._recover_ticks else "recovering"
        else:
            self.status = "ok" if accepted else "extrapolating"
        diag = LinkDiagnostics(self.status, accepted, age, c["received"], c["accepted_total"], c["missing"],
                               c["rejected_nonfinite"], c["rejected_range"], c["rejected_stale"],
                               self.last_rejection)
        return self.predict(k), diag


def retreat(command, retreat_params: RetreatParams):
    """The separation command moved out of the strong wake, on the same side: |eta| at least
    safe_eta_b + margin_b. The follower closes in on a command asymptotically, so a command at the
    boundary itself would be crossed only in the limit; the margin makes it cross in a bounded time
    and stay beyond against its own offset (docs/faults.md).

    command : anything with xi_b, eta_b, zeta_b [b]; returns (xi, eta, zeta) [b].
    """
    least = retreat_params.safe_eta_b + retreat_params.margin_b
    eta = math.copysign(max(abs(command.eta_b), least), command.eta_b if command.eta_b != 0.0 else 1.0)
    return command.xi_b, eta, command.zeta_b
