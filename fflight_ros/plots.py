"""Figures of the wake model and of the formation trim (matplotlib, Agg backend)."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["wake_map", "trim_map", "ETA_RANGE", "ZETA_RANGE"]

ETA_RANGE = (0.8, 3.0)
ZETA_RANGE = (-1.0, 1.0)
_LABELS = {"dCL": r"$\Delta C_L$", "dCD": r"$\Delta C_D$", "dCY": r"$\Delta C_Y$",
           "dCl": r"$\Delta C_l$", "dCm": r"$\Delta C_m$", "dCn": r"$\Delta C_n$"}


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def wake_map(models, points: int = 111):
    """Figure: the six increments over (eta, zeta) (Fig. 3.10) and the zeta = 0 slice (Fig. 3.11)."""
    from .models.wake import in_vortex_core, increments
    plt = _pyplot()
    eta = np.linspace(*ETA_RANGE, points)
    zeta = np.linspace(*ZETA_RANGE, points)
    CL = models.leader_trim.CL
    grid = np.full((6, points, points), np.nan)
    for j, z in enumerate(zeta):
        for i, e in enumerate(eta):
            if not in_vortex_core(e, z, models.wake_geometry):
                grid[:, j, i] = increments(models.wake_at(e, z, CL), CL)
    fig, axes = plt.subplots(3, 3, figsize=(14, 11), constrained_layout=True)
    for k, name in enumerate(_LABELS):
        ax = axes.flat[k]
        cs = ax.contourf(eta, zeta, grid[k], levels=30, cmap="coolwarm")
        fig.colorbar(cs, ax=ax)
        ax.invert_yaxis()
        ax.set(title=_LABELS[name], xlabel=r"$\eta$ [b]", ylabel=r"$\zeta$ [b] (below +)")
    j0 = int(np.argmin(np.abs(zeta)))
    for k, name in enumerate(_LABELS):
        ax = axes.flat[6 + k // 2]
        ax.plot(eta, grid[k, j0], label=_LABELS[name])
    for ax in axes.flat[6:]:
        ax.axvline(1.0, color="k", lw=0.6, ls=":")
        ax.grid(True, lw=0.3)
        ax.legend()
        ax.set(xlabel=r"$\eta$ [b] at $\zeta = 0$")
    fig.suptitle(f"Wake-induced increments on the follower (leader C_L = {CL:.4f}); "
                 "model valid for eta > 1 (L897)")
    return fig


def trim_map(models, points: int = 23, mode: str = "aileron", progress: bool = True):
    """Figure: follower trim thrust saving [%] over (eta, zeta), and the aileron it needs."""
    from tqdm import tqdm

    from .config import FflightError
    plt = _pyplot()
    eta = np.linspace(*ETA_RANGE, points)
    zeta = np.linspace(*ZETA_RANGE, points)
    leader = models.leader_trim
    saving = np.full((points, points), np.nan)
    aileron = np.full((points, points), np.nan)
    cells = [(j, i) for j in range(points) for i in range(points)]
    for j, i in tqdm(cells, desc="trim map", unit="trim", disable=not progress):
        try:
            tr = models.follower_trim(float(eta[i]), float(zeta[j]), mode)
        except FflightError:
            continue
        saving[j, i] = 100.0 * (1.0 - tr.T_h / leader.T_h)
        aileron[j, i] = math.degrees(tr.delta_a)
    fig, axes = plt.subplots(1, 3, figsize=(16, 5), constrained_layout=True)
    cs = axes[0].contourf(eta, zeta, saving, levels=np.arange(-5, 85, 5), cmap="viridis")
    fig.colorbar(cs, ax=axes[0], label="thrust saving [%]")
    lim = models.airframe.actuators.aileron.max_deg
    axes[0].contour(eta, zeta, np.abs(aileron), levels=[lim], colors="w", linestyles="--")
    axes[0].invert_yaxis()
    axes[0].set(title=f"Follower trim thrust saving ({mode}); dashed: |aileron| = {lim:g} deg",
                xlabel=r"$\eta$ [b]", ylabel=r"$\zeta$ [b] (below +)")
    j0 = int(np.argmin(np.abs(zeta)))
    axes[1].plot(eta, saving[j0])
    axes[1].set(title=r"saving at $\zeta = 0$", xlabel=r"$\eta$ [b]", ylabel="[%]")
    axes[2].plot(eta, aileron[j0])
    axes[2].axhline(-lim, color="r", ls=":")
    axes[2].axhline(lim, color="r", ls=":")
    axes[2].set(title=r"trim aileron at $\zeta = 0$", xlabel=r"$\eta$ [b]", ylabel="[deg]")
    for ax in axes[1:]:
        ax.grid(True, lw=0.3)
    return fig
