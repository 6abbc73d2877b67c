"""Figures of the wake model and of the formation trim (matplotlib, Agg backend)."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["sweep_figure", "wake_map", "trim_grid", "trim_map", "es_trim_request", "es_path", "es_signals", "ETA_RANGE",
           "ZETA_RANGE"]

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


def trim_grid(models, eta, zeta, mode: str = "aileron", fixed: dict | None = None, progress: bool = False):
    """Follower trim thrust saving [%] and aileron [deg] over the grid (rows zeta, columns eta [b]);
    NaN where no trim exists. ``mode`` names config/trim.yaml's formation entry, or ``fixed`` the
    quantities held (user units, e.g. {"delta_a_deg": 0.0, "delta_T_kN": 13.2})."""
    from tqdm import tqdm

    from .config import FflightError
    leader = models.leader_trim
    saving = np.full((len(zeta), len(eta)), np.nan)
    aileron = np.full((len(zeta), len(eta)), np.nan)
    cells = [(j, i) for j in range(len(zeta)) for i in range(len(eta))]
    for j, i in tqdm(cells, desc="trim map", unit="trim", disable=not progress):
        try:
            tr = models.follower_trim(float(eta[i]), float(zeta[j]), mode, fixed)
        except FflightError:
            continue
        saving[j, i] = 100.0 * (1.0 - tr.T_h / leader.T_h)
        aileron[j, i] = math.degrees(tr.delta_a)
    return saving, aileron


def trim_map(models, points: int = 23, mode: str = "aileron", progress: bool = True):
    """Figure: follower trim thrust saving [%] over (eta, zeta), and the aileron it needs."""
    plt = _pyplot()
    eta = np.linspace(*ETA_RANGE, points)
    zeta = np.linspace(*ZETA_RANGE, points)
    saving, aileron = trim_grid(models, eta, zeta, mode, progress=progress)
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


def es_trim_request(models, filter_mode: str, diff_thrust_kN: float, aileron_deg: float = 0.0) -> dict:
    """The trim that matches a run's complementary filter [user units]: config/trim.yaml's formation
    entry for the aileron's roll (filter off) or the rudder's (rudder), the rudder's with the
    differential thrust it flew (rudder_thrust) and the steady aileron it kept (``aileron_deg``, 0
    unless the filter kept an allocated share)."""
    fixed = dict(models.trim_config.formation["aileron" if filter_mode == "off" else "rudder"])
    if filter_mode == "rudder_thrust":
        fixed["delta_T_kN"] = diff_thrust_kN
    if filter_mode != "off" and aileron_deg:
        fixed["delta_a_deg"] = aileron_deg
    return fixed


#: the ES path plot's trim grid [b]: Table 7.1's green box and the boundary
ES_ETA = np.array([1.0, 1.025, 1.05, 1.1, 1.15, 1.2, 1.3, 1.4, 1.5, 1.6])
ES_ZETA = np.linspace(-0.6, 0.6, 9)


def es_path(models, eta, zeta, stop, fixed: dict, grid=(ES_ETA, ES_ZETA), progress: bool = False):
    """Figure: the flown separations ``eta``, ``zeta`` [b] (one point per tick) over the follower's trim
    thrust saving [%] (``fixed``, :func:`es_trim_request`), the inner wake (eta < 1) shaded, the start
    (the first point), the stop (``stop`` (eta, zeta) or None) and the grid's best trim marked (Figs. 7.11-7.17)."""
    plt = _pyplot()
    ge, gz = grid
    saving, _ = trim_grid(models, ge, gz, fixed=fixed, progress=progress)
    fig, ax = plt.subplots(figsize=(9, 7), constrained_layout=True)
    if np.isfinite(saving).any():
        lo, hi = np.nanmin(saving), np.nanmax(saving)
        from matplotlib.ticker import MaxNLocator
        cs = ax.contourf(ge, gz, saving, levels=MaxNLocator(15).tick_values(lo, hi), cmap="viridis")
        fig.colorbar(cs, ax=ax, label="trim thrust saving [%]")
        j, i = np.unravel_index(np.nanargmax(saving), saving.shape)
        ax.plot(ge[i], gz[j], "*", color="gold", ms=16, mec="k", label=f"best trim ({saving[j, i]:.1f} %)")
    ax.plot(eta, zeta, "-", color="tab:orange", lw=1.2, label="flown path")
    ax.plot(eta[0], zeta[0], "o", color="tab:blue", mec="k", ms=9, label="start")
    if stop is not None:
        ax.plot(*stop, "s", color="tab:red", mec="k", ms=9, label="ES stop")
    left = min(float(np.min(eta)), ge[0]) - 0.05
    ax.axvspan(left, 1.0, color="0.5", alpha=0.5, label="inner wake (eta < 1)")
    ax.set_xlim(left, max(float(np.max(eta)), ge[-1]) + 0.05)
    ax.set_ylim(max(float(np.max(zeta)), gz[-1]) + 0.05, min(float(np.min(zeta)), gz[0]) - 0.05)  # below +: down
    names = {"delta_a_deg": "aileron {:g} deg", "delta_T_kN": "differential thrust {:.1f} kN",
             "beta_deg": "sideslip {:g} deg"}
    held = ", ".join(names[k].format(v) for k, v in fixed.items())
    ax.set(title=f"Extremum-seeking path over the follower's trim saving\n(trimmed with {held})",
           xlabel=r"lateral separation $\eta$ [b]", ylabel=r"vertical separation $\zeta$ [b] (below +)")
    fig.legend(loc="outside lower center", ncol=5)
    return fig


def es_signals(t, E, ts, S, band_passed, zones):
    """Figure: the ES's signals over time [s] (EsStatus fields ``E`` at ``t``; separations ``S`` at
    ``ts``): the objective and its band-pass [deg], the demodulated gradients [deg], the estimate
    against the flown separations [b], the mean pitch with Table 7.1's thresholds (``zones``, the ES's
    Zones), and the mode."""
    plt = _pyplot()
    fig, ax = plt.subplots(5, 1, figsize=(11, 13), sharex=True, constrained_layout=True)
    ax[0].plot(t, E["objective_deg"], label="objective")
    a2 = ax[0].twinx()
    a2.plot(t, band_passed, color="tab:orange", lw=0.8, label="band-passed (right)")
    ax[0].set_ylabel("objective [deg]")
    a2.set_ylabel("band-passed [deg]")
    ax[0].legend(handles=ax[0].lines + a2.lines, loc="upper right")
    ax[1].plot(t, E["gradient_eta"], label=r"$\eta$")
    ax[1].plot(t, E["gradient_zeta"], label=r"$\zeta$")
    ax[1].set_ylabel("demodulated gradient [deg]")
    ax[1].legend(loc="upper right")
    ax[2].plot(ts, S["eta_b"], color="tab:blue", lw=0.6, alpha=0.6, label=r"$\eta$ flown")
    ax[2].plot(t, E["eta_hat_b"], color="tab:blue", label=r"$\hat\eta$ estimate")
    ax[2].plot(ts, S["zeta_b"], color="tab:green", lw=0.6, alpha=0.6, label=r"$\zeta$ flown")
    ax[2].plot(t, E["zeta_hat_b"], color="tab:green", label=r"$\hat\zeta$ estimate")
    ax[2].axhline(1.0, color="0.4", ls=":", lw=0.8)
    ax[2].set_ylabel("separation [b]")
    ax[2].legend(loc="upper right", ncol=2)
    ax[3].plot(t, E["pitch_mean_deg"], label="one-period mean pitch")
    for level, name in ((zones.gain_pitch_deg, f"fine below {zones.gain_pitch_deg:g} deg"),
                        (zones.optimum_pitch_deg, f"stop below {zones.optimum_pitch_deg:g} deg")):
        ax[3].axhline(level, ls="--", lw=0.8, color="0.3")
        ax[3].annotate(name, (t[0], level), xytext=(4, 2), textcoords="offset points", fontsize=8)
    ax[3].set_ylabel("pitch [deg]")
    from .control.extremum_seeking import MODES
    index = {m: k for k, m in enumerate(MODES)}
    ax[4].step(t, [index[m] for m in E["mode"]], where="post")
    ax[4].set_yticks(range(len(MODES)), MODES)
    ax[4].set_ylabel("mode")
    ax[4].set_xlabel("time [s]")
    for a in ax:
        a.grid(True, lw=0.3)
    return fig


def sweep_figure(summary: dict, rows: list[dict], groups: list[str], keys):
    """Figure: the distributions over a sweep's ok cases of the report ``keys`` it has (the sweep's
    headline keys), one histogram per grid point; None when no case is ok."""
    keys = [k for k in keys if summary["keys"].get(k, {}).get("n")]
    if not keys:
        return None
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(keys), figsize=(4.2 * len(keys), 3.6), constrained_layout=True, squeeze=False)
    labels = list(dict.fromkeys(groups))
    for ax, key in zip(axes[0], keys):
        per = {label: [r[key] for r, g in zip(rows, groups)
                       if g == label and r["status"] == "ok" and r.get(key) is not None] for label in labels}
        every = [v for x in per.values() for v in x]
        edges = np.histogram_bin_edges(every, bins=min(30, max(8, len(every))))   # one set of bins for all
        for label, x in per.items():
            if x:
                ax.hist(x, bins=edges, histtype="step", linewidth=1.5, label=label or None)
        ax.set_xlabel(key)
        s = summary["keys"][key]
        ax.set_title(f"{key}\nmean {s['mean']:.3g}, p5-p95 {s['p5']:.3g}-{s['p95']:.3g}", fontsize=9)
        ax.set_ylabel("cases")
    if len(labels) > 1 and len(labels) <= 8:
        axes[0][0].legend(fontsize=7)
    fig.suptitle(f"{summary['scenario']}: {summary['ok']} of {summary['cases']} cases ok", fontsize=10)
    return fig
