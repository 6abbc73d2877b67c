"""von Karman turbulence, MIL-F-8785C forms (thesis §3.9, Eq. 3.20; docs/model-choices.md E1-E3).

Band-limited white noise of power pi through forming filters gives body-axis gust
velocities (u_g, v_g, w_g) [m/s] and rates (p_g, q_g, r_g) [rad/s]. The rates are the
field's gradients as the aerodynamics see them (air-relative rate = body rate - gust rate,
models/dynamics.py): p_g = dw_g/dY, q_g = -dw_g/dX, r_g = dv_g/dX with X forward and Y to
starboard; flown through a frozen field, d/dX = (1/V) d/dt, so q_g = -w_g_dot / V and
r_g = +v_g_dot / V (tests/test_gust_gradient.py derives the signs). The printed
filters mix the MIL-F-8785C and MIL-HDBK-1797 conventions; with L_u = L_v = L_w =
762 m the 8785C forms are used (docs/model-choices.md). Each filter is built as a
python-control transfer function and discretised exactly for noise held over one
tick (zero-order hold), so the output variance is sigma^2 at any tick length.

The field is frozen: the follower flies through the leader's gusts t* = xi b / V
later (:class:`FrozenField`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..config import ConfigError, field_range, load
from ._jit import jitable, njit

__all__ = ["TurbulenceParams", "forming_filters", "Turbulence", "FrozenField", "load_turbulence"]

CHANNELS = ("u", "v", "w", "p", "q", "r")
_BLOCK = 1024


@dataclass(frozen=True)
class TurbulenceParams:
    """``config/turbulence.yaml``: scale length and the intensity of each named level."""

    scale_length_m: float = field(metadata=field_range(0.0, None, lo_open=True))
    noise_power: float = field(metadata=field_range(0.0, None, lo_open=True))
    intensity_m_s: dict[str, float] = field(metadata=field_range(0.0))
    # 'aerodynamics': the gusts move the air only, the sensors measure the rigid body;
    # 'states': L916 read literally, the gusts superimposed on the velocity and rate states
    # that the autopilots feed back (docs/controller-design.md, Known deviations)
    gust_injection: str = field(metadata={"choices": ("aerodynamics", "states")})

    def sigma(self, level: str) -> float:
        """Intensity [m/s] of a level ('none' is zero)."""
        if level == "none":
            return 0.0
        if level not in self.intensity_m_s:
            raise ConfigError(f"turbulence level '{level}' unknown (choose from none, "
                              f"{', '.join(self.intensity_m_s)})")
        return self.intensity_m_s[level]


def forming_filters(sigma: float, L: float, V: float, b: float):
    """Transfer functions (control.TransferFunction) of Eq. 3.20 from unit-power noise.

    Returns dict channel -> (tf, noise source); q is driven by w's noise, r by v's. Eq. 3.20
    prints H_q with a + sign; the pitch gradient's sign is minus (module docstring).
    sigma [m/s], L scale length [m], V airspeed [m/s], b span [m].
    """
    import control  # here, not at the top: nodes without turbulence start faster
    s = control.tf("s")
    T = L / V
    Hu = (sigma * math.sqrt(2.0 * L / (math.pi * V)) * (1 + 0.25 * T * s)
          / (1 + 1.357 * T * s + 0.1987 * T ** 2 * s ** 2))
    Hv = (sigma * math.sqrt(L / (math.pi * V)) * (1 + 2.7478 * T * s + 0.3398 * T ** 2 * s ** 2)
          / (1 + 2.9958 * T * s + 1.9754 * T ** 2 * s ** 2 + 0.1539 * T ** 3 * s ** 3))
    Hw = Hv
    Hp = (sigma * math.sqrt(0.8 / V) * (math.pi / (4.0 * b)) ** (1.0 / 6.0)
          / (L ** (1.0 / 3.0) * (1 + 4.0 * b / (math.pi * V) * s)))
    Hq = -(s / V) / (1 + 4.0 * b / (math.pi * V) * s) * Hw
    Hr = (s / V) / (1 + 3.0 * b / (math.pi * V) * s) * Hv
    return {"u": (Hu, 0), "v": (Hv, 1), "w": (Hw, 2), "p": (Hp, 3), "q": (Hq, 2), "r": (Hr, 1)}


@njit
def _shaping_step(A, B, C, D, x, n, sigma):
    """One tick of the forming filters: the gusts sigma (C x + D n); the state ``x`` advanced in
    place to A x + B n (a kernel's new array costs more to hand back than these products)."""
    y = sigma * (C @ x + D @ n)
    x[:] = A @ x + B @ n
    return y


class Turbulence:
    """Seeded discrete generator of the leader's gusts, one sample per tick.

    Parameters
    ----------
    params : TurbulenceParams
    level : str
        'none', 'light', 'moderate', 'severe' (or any level the config names).
    airspeed, span : float
        [m/s], [m].
    dt : float
        Tick [s]; the noise is held over a tick (variance noise_power / dt).
    rng : numpy.random.Generator
    always : bool
        Draw and shape the noise on every tick even while ``sigma`` is zero, so that the level can
        change (:attr:`sigma`, set between ticks) within one frozen field.
    """

    def __init__(self, params: TurbulenceParams, level: str, airspeed: float, span: float,
                 dt: float, rng: np.random.Generator, always: bool = False):
        #: the intensity [m/s] the unit-intensity field is scaled by: the forming filters are linear in it
        self.sigma = params.sigma(level)
        self.rng = rng
        self.noise_std = math.sqrt(params.noise_power / dt)
        import control
        blocks = []
        for ch in CHANNELS:
            tf, src = forming_filters(1.0, params.scale_length_m, airspeed, span)[ch]
            sysd = control.c2d(control.ss(tf), dt, method="zoh")
            blocks.append((np.asarray(sysd.A), np.asarray(sysd.B)[:, 0], np.asarray(sysd.C)[0],
                           float(np.asarray(sysd.D)[0, 0]), src))
        n = sum(b[0].shape[0] for b in blocks)
        self.A = np.zeros((n, n))
        self.B = np.zeros((n, 4))
        self.C = np.zeros((6, n))
        self.D = np.zeros((6, 4))
        i = 0
        for row, (A, B, C, D, src) in enumerate(blocks):
            k = A.shape[0]
            self.A[i:i + k, i:i + k] = A
            self.B[i:i + k, src] = B
            self.C[row, i:i + k] = C
            self.D[row, src] = D
            i += k
        self.x = np.zeros(n)
        self.active = always or self.sigma > 0.0
        self._noise = np.empty((0, 4))
        self._next = 0

    def step(self) -> np.ndarray:
        """Gusts of this tick, shape (6,): u, v, w [m/s], p, q, r [rad/s]; advances the filter state."""
        if not self.active:
            return np.zeros(6)
        if self._next == len(self._noise):
            # drawn in blocks: the same sequence as one draw per tick, with less overhead
            self._noise = self.rng.standard_normal((_BLOCK, 4)) * self.noise_std
            self._next = 0
        n = self._noise[self._next]
        self._next += 1
        return _shaping_step(self.A, self.B, self.C, self.D, self.x, n, self.sigma)


@jitable
def delayed_into(samples, newest: int, count: int, ticks: float, out) -> bool:
    """The sample ``ticks`` [ticks, >= 0] older than the newest into ``out`` (m,), linearly interpolated
    (zero before the history is that long); False when that is beyond the delay line.

    samples : (n, m), a ring whose row ``newest`` is the newest of ``count`` samples.
    """
    n = samples.shape[0]
    i = int(ticks)
    if i + 1 >= count:
        if i + 1 >= n:
            return False
        out[:] = 0.0
        return True
    f = ticks - i
    a, b = samples[(newest - i) % n], samples[(newest - i - 1) % n]
    for j in range(out.shape[0]):
        out[j] = a[j] + f * (b[j] - a[j])
    return True


class FrozenField:
    """Delay line: the follower sees the leader's gust history t* later (linear interpolation).

    ``push(gust)`` once per tick with the leader's sample; ``delayed(t_star)``
    returns the sample t_star seconds old (zero before the history is long enough).
    The history is a ring of rows, ``samples`` (n, 6), ``newest`` the row of the last push.
    """

    def __init__(self, dt: float, max_delay_s: float):
        self.dt = dt
        self.samples = np.zeros((int(math.ceil(max_delay_s / dt)) + 2, 6))
        self.newest = -1
        self.count = 0

    def push(self, gust) -> None:
        """Add the leader's gust sample of this tick, ndarray (6,)."""
        self.newest = (self.newest + 1) % len(self.samples)
        self.samples[self.newest] = gust
        if self.count < len(self.samples):
            self.count += 1

    def delayed(self, t_star: float) -> np.ndarray:
        """The gust sample of t_star seconds ago, ndarray (6,)."""
        if t_star < 0.0:
            raise ValueError("negative time separation: follower ahead of the leader")
        out = np.empty(6)
        if not delayed_into(self.samples, self.newest, self.count, t_star / self.dt, out):
            raise ValueError(f"time separation {t_star:.2f} s beyond the delay line")
        return out


def load_turbulence(directory=None, overrides=None) -> TurbulenceParams:
    """Turbulence parameters from ``config/turbulence.yaml``."""
    return load(TurbulenceParams, "turbulence.yaml", directory=directory, overrides=overrides)
