"""How well the severe-air watch's windows separate the turbulence levels: the RMS of the gust both aircraft
measure, pooled as control/rough_air.py pools it, over the field alone.

    .venv/bin/python scripts/gust_levels.py LEVEL DURATION_S [--seeds 7,11,12,13]

The von Karman field of config/turbulence.yaml (models/turbulence.py) is drawn for DURATION_S at the
exchange rate; the follower meets the leader's gust xi b / V later (10 spans at the trim airspeed,
about 2.5 s), so each window pools the leader's last samples with the same field that much earlier.
Prints, per seed and window of config/extremum_seeking.yaml's ``severe_air``, the largest, the
0.1 % / 99.9 % quantile and the share of windows beyond the window's threshold.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fflight_ros.control.extremum_seeking import load_es  # noqa: E402
from fflight_ros.models.turbulence import Turbulence  # noqa: E402
from fflight_ros.sim.setup import Models  # noqa: E402

XI_B = 10.0     # the formation's streamwise separation [b]


def pooled_rms(squares: np.ndarray, window: int, lag: int) -> np.ndarray:
    """RMS over ``window`` ticks of the leader's gust components and the same field ``lag`` ticks earlier
    (the follower's): ``squares`` is each tick's sum of the three squared components."""
    c = np.concatenate([[0.0], np.cumsum(squares)])
    per_window = c[window:] - c[:-window]
    return np.sqrt((per_window[lag:] + per_window[:-lag]) / (6 * window))


def main() -> None:
    """Print the window statistics of each seed (module docstring)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("level")
    ap.add_argument("duration_s", type=float)
    ap.add_argument("--seeds", default="7,11,12,13")
    a = ap.parse_args()
    models = Models()
    dt = 1.0 / models.integration.exchange_rate_hz
    watch = load_es().severe_air
    lag = int(round(XI_B * models.span / models.airspeed / dt))
    for seed in (int(s) for s in a.seeds.split(",")):
        field = Turbulence(models.turbulence, a.level, models.airspeed, models.span, dt, np.random.default_rng(seed))
        gusts = np.array([field.step()[:3] for _ in range(int(a.duration_s / dt))])
        squares = (gusts ** 2).sum(axis=1)
        for window_s, threshold in ((watch.recognise_window_s, watch.recognise_gust_m_s),
                                    (watch.calm_window_s, watch.calm_gust_m_s)):
            r = pooled_rms(squares, int(round(window_s / dt)), lag)
            print(f"{a.level} seed {seed} {window_s:g} s: max {r.max():.2f} m/s, 0.1 % {np.quantile(r, 0.001):.2f}, "
                  f"99.9 % {np.quantile(r, 0.999):.2f}, above {threshold:g} m/s {100 * np.mean(r > threshold):.2f} %")


if __name__ == "__main__":
    main()
