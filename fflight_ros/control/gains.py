"""Controller gains: ``config/gains.yaml``, written by `fflight design` (control/design.py).

One frozen dataclass per cascade, one section of the file each; SI units and radians (the
file's header names each unit). The thesis prints no gains (Ch. 5-6): they are derived from
``config/design.yaml``'s specs on the linearized Condition One model.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config import ConfigError, FflightError, config_dir, field_range, load

__all__ = ["LongitudinalGains", "LateralGains", "XiHoldGains", "AllocationGains", "Gains", "load_gains", "partial"]

Matrix = tuple[tuple[float, ...], ...]


@dataclass(frozen=True, slots=True)
class LongitudinalGains:
    """The longitudinal cascade (thesis §5.1): DQ inner loop (pole placement, Table 5.1), climb
    rate, auto-thrust, altitude P and the altitude PID around it."""

    K_alpha: float          # DQ: elevator per angle-of-attack deviation [rad/rad]
    K_q: float              # DQ: elevator per pitch rate [rad/(rad/s)]
    K_zddot_i: float        # DQ: elevator per integrated normal-acceleration error [rad/(m/s)]
    K_zddot_f: float        # DQ: elevator per normal-acceleration command [rad/(m/s^2)]
    K_zdot: float           # climb rate: normal-acceleration command per climb-rate error [1/s]
    K_v_p: float            # auto-thrust: thrust per airspeed error [N/(m/s)]
    K_v_i: float            # auto-thrust: its integral [1/s]
    K_z: float              # altitude P: climb-rate command per altitude error [1/s]
    K_z_pid_p: float        # altitude PID K_i (K_d s^2 + K_p s + 1) / s: K_p [s]
    K_z_pid_i: float        # K_i [1/s]
    K_z_pid_d: float        # K_d [s^2]


@dataclass(frozen=True, slots=True)
class LateralGains:
    """The lateral cascade (thesis §5.2): the DPDR law (LQR), the roll-axis disturbance observer
    (docs/controller-design.md K18), cross-track velocity, P and the cross-track PID."""

    K_dpdr: Matrix          # 2 x 4: (aileron, rudder) per (beta, p, r, phi) [rad/rad, rad/(rad/s)]
    M_dpdr: Matrix          # 2 x 2: (aileron, rudder) per (phi_c, beta_c) [rad/rad]
    G0_dpdr: Matrix         # 2 x 2: the closed DPDR loop's steady (phi, beta) per unit (aileron, rudder)
    roll_model: tuple[float, ...]   # the design model's p-dot row: L_beta, L_p, L_r, L_da, L_dr
    T_roll_observer: float = field(metadata=field_range(0.0, lo_open=True))           # its low-pass [s]
    T_roll_observer_washout: float = field(metadata=field_range(0.0, lo_open=True))   # its wash-out [s]
    K_ydot: float           # bank command per cross-track velocity error [rad/(m/s)]
    K_y: float              # cross-track velocity command per cross-track error [1/s]
    K_y_pid_p: float        # cross-track PID K_i (K_d s^2 + K_p s + 1) / s: K_p [s]
    K_y_pid_i: float        # K_i [1/s]
    K_y_pid_d: float        # K_d [s^2]

    def check(self) -> None:
        """The matrices' shapes (the file's loader calls it)."""
        for name, shape in (("K_dpdr", (2, 4)), ("M_dpdr", (2, 2)), ("G0_dpdr", (2, 2)), ("roll_model", (5,))):
            value = getattr(self, name)
            try:
                ok = np.shape(value) == shape
            except ValueError:       # ragged rows
                ok = False
            if not ok:
                raise ConfigError(f"'{name}' must be {' x '.join(map(str, shape))}, found {list(value)}")


@dataclass(frozen=True, slots=True)
class XiHoldGains:
    """The longitudinal-separation hold (thesis §5.3, Eq. 5.15 with a relative-speed term)."""

    K_xi: float             # airspeed command per separation error [1/s]
    K_xi_ultimate: float    # the P law's ultimate gain (its linear gain margin) [1/s]: a design fact
    T_xi_d: float = field(metadata=field_range(0.0))   # the relative-speed term's time [s]


@dataclass(frozen=True, slots=True)
class AllocationGains:
    """The wake's roll trim over aileron, sideslip and differential thrust: the least-thrust trim at
    the complementary filter's design point (control/design.py ``allocate``)."""

    steady_aileron: float = field(metadata=field_range(0.0, math.pi / 2))   # aileron share kept [rad]


@dataclass(frozen=True)
class Gains:
    """``config/gains.yaml``: every loop's gains."""

    longitudinal: LongitudinalGains
    lateral: LateralGains
    xi_hold: XiHoldGains
    allocation: AllocationGains


def load_gains(directory: Path | None = None) -> Gains:
    """The gains from ``config/gains.yaml``; a missing file says to run `fflight design`."""
    path = (directory or config_dir()) / "gains.yaml"
    if not path.is_file():
        raise FflightError(f"{path}: no gains; run `fflight design` first")
    return load(Gains, "gains.yaml", directory=path.parent)


def partial(cls, values: dict):
    """``cls`` with the gains in ``values`` and NaN for every other: the design's loops before all of
    their gains are designed (a loop that reads one not designed yet gives NaN poles, not a plausible
    answer)."""
    return cls(**{f.name: values.get(f.name, math.nan) for f in dataclasses.fields(cls)})
