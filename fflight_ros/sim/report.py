"""Summaries and plots of a recorded run (any MCAP of fflight_msgs topics, in-process or distributed)."""
from __future__ import annotations

import math
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ..config import FflightError
from ..control.link_receiver import LOST_STATUSES
from .bag import mcap_file
from .messages import PACKAGE, message_type

__all__ = ["SUMMARY_TOPICS", "REPORT_TOPICS", "open_recording", "read_topics", "summarize", "plot_run", "es_figures"]

#: the topics `summarize` needs (it also reads the ES status and the link diagnostics when recorded)
SUMMARY_TOPICS = _NEEDED = ("/leader/state", "/follower/state", "/follower/separation", "/follower/command")
_ES = "/follower/es_status"
_LINK = "/follower/link_diagnostics"
#: every topic the report reads
REPORT_TOPICS = (*_NEEDED, _ES, _LINK)


@contextmanager
def _reading(path: Path):
    """Any failure to read ``path`` as MCAP becomes one FflightError naming the file."""
    import struct

    from mcap.exceptions import McapError
    from rosbags.rosbag2 import ReaderError
    if not path.is_file():
        raise FflightError(f"{path}: no such recording")
    try:
        yield
    except (McapError, ReaderError, struct.error, ValueError, EOFError, OSError) as exc:
        raise FflightError(f"{path}: not a readable MCAP recording ({exc.__class__.__name__}: {exc})") from None


def _summary(path: Path):
    """The MCAP summary of a recording (file or bag folder), or an FflightError naming the file."""
    from mcap.reader import make_reader
    with _reading(path), open(path, "rb") as fh:
        summary = make_reader(fh).get_summary()
    if summary is None:
        raise FflightError(f"{path}: not a finished MCAP recording (no summary)")
    return summary


def open_recording(path):
    """({topic: schema name}, messages) of an MCAP file; ``messages()`` yields (topic, log_time_ns, data)
    in log-time order. Unreadable or truncated files give an FflightError naming the file."""
    from mcap.reader import make_reader

    path = mcap_file(path)
    summary = _summary(path)
    channels = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}

    def messages():
        with _reading(path), open(path, "rb") as fh:
            for _, channel, message in make_reader(fh).iter_messages(log_time_order=True):
                yield channel.topic, message.log_time, message.data
    return channels, messages


def recorded_offers(path) -> dict:
    """{topic: [offered QoS profile]} of a recording's channels: the ``offered_qos_profiles`` YAML list
    rosbag2 keeps in each MCAP channel's metadata (one profile per publisher the recorder saw; each a
    dict of policy names, depth and durations, as tests/test_rosbag2_qos.py reads them)."""
    import yaml
    summary = _summary(mcap_file(path))
    return {c.topic: yaml.safe_load(c.metadata.get("offered_qos_profiles", "[]")) or []
            for c in summary.channels.values()}


def recorded_schemas(path) -> dict:
    """{topic: (schema name, ros2msg text)} of a recording's channels, as its MCAP holds them."""
    summary = _summary(mcap_file(path))
    return {c.topic: (summary.schemas[c.schema_id].name, summary.schemas[c.schema_id].data.decode())
            for c in summary.channels.values()}


def recording_metadata(path) -> dict:
    """{name: {key: value}} of an MCAP file's metadata records (through mcap's summary index)."""
    from mcap.reader import make_reader
    path = mcap_file(path)
    with _reading(path), open(path, "rb") as fh:
        return {m.name: dict(m.metadata) for m in make_reader(fh).iter_metadata()}


def read_topics(path, topics=None, t_from: float = 0.0, t_to: float = math.inf) -> dict:
    """{topic: (times [s], {field: ndarray})} for the fflight_msgs topics of an MCAP file, and
    "__metadata__": {name: {key: value}} of its metadata records.

    The messages come through rosbags' reader, which skips the other topics' records without
    decoding them (a 1500 s run's summary 10.7 -> 6.1 s against the mcap reader), and each topic's
    are decoded at once by ``MessageType.unpack_columns`` (-> about 5 s with the reading, most of it
    now); the metadata records through mcap's summary index.
    """
    # rosbags' MCAP storage reader itself: its Reader front end picks the format by file suffix,
    # and a recording may have any name (`fflight run --bag`)
    from rosbags.rosbag2.storage_mcap import McapReader

    path = mcap_file(path)
    out: dict = {}
    rows: dict = {}
    # a coarse window for the reader [ns, stop exclusive]; the exact one is applied below
    start = max(0, int((t_from - 1e-6) * 1e9)) if t_from > 0.0 else None
    stop = int((t_to + 1e-6) * 1e9) + 1 if math.isfinite(t_to) else None
    out["__metadata__"] = recording_metadata(path)
    # a run launched in a namespace (/f2/follower/state): its topics by their names in the run
    space = out["__metadata__"].get("fflight", {}).get("namespace", "")

    def name(topic: str) -> str:
        return topic[len(space):] if space and topic.startswith(space + "/") else topic
    with _reading(path):
        reader = McapReader(path)
        reader.open()
        try:
            wanted = [c for c in reader.connections if c.msgtype.startswith(PACKAGE + "/msg/")
                      and (topics is None or name(c.topic) in topics)]
            types = {c.id: message_type(c.msgtype.rsplit("/", 1)[1]) for c in wanted}
            # each topic's messages come in tick order (one writer per topic, log time = sim time)
            for conn, ns, data in reader.messages(connections=wanted, start=start, stop=stop):
                t = ns * 1e-9
                if t < t_from - 1e-9 or t > t_to + 1e-9:
                    continue
                bucket = rows.get(conn.id)
                if bucket is None:
                    bucket = rows[conn.id] = (name(conn.topic), types[conn.id], [], [])
                bucket[2].append(t)
                bucket[3].append(data)
        finally:
            reader.close()
    with _reading(path):         # a garbled message is a bad recording too
        for topic, mt, times, datas in rows.values():
            out[topic] = (np.array(times), mt.unpack_columns(datas))
    return out


#: the report's ``controlled``: the follower never banked beyond this [deg], the normal limit of
#: an airliner in cruise (a run itself stops only at components.LOSS_OF_CONTROL_BANK_DEG)
CONTROLLED_BANK_DEG = 30.0


def summarize(path, t_from: float = 0.0, t_to: float = math.inf, aileron=None) -> dict:
    """The report of a run between t_from and t_to [s] (JSON keys: a contract).

    ``aileron``: the ActuatorLimits of the airframe the run flew (default: the shipped airframe's).
    """
    if aileron is None:
        from ..models.airframe import load_airframe
        aileron = load_airframe().actuators.aileron
    data = read_topics(path, REPORT_TOPICS, t_from, t_to)
    missing = [t for t in _NEEDED if t not in data or len(data[t][0]) == 0]
    if missing:
        raise FflightError(f"{path}: no messages on {missing[0]} in the window")
    tl, L = data["/leader/state"]
    tf, F = data["/follower/state"]
    _, S = data["/follower/separation"]
    b = _span(data)
    stopped = data.get("__metadata__", {}).get("fflight_outcome", {}).get("stopped", "")
    deg = np.degrees
    da = F["aileron_rad"]
    sat = (da >= math.radians(aileron.max_deg) - 1e-9) | (da <= math.radians(aileron.min_deg) + 1e-9)
    lt, ft = L["thrust_n"].mean() / 1e3, F["thrust_n"].mean() / 1e3
    lf, ff = L["fuel_flow_kg_s"].mean(), F["fuel_flow_kg_s"].mean()
    bank = float(np.max(np.abs(deg(F["phi_rad"]))))
    rep = {
        "duration_s": float(tf[-1] - tf[0]) if len(tf) > 1 else 0.0,
        "leader_thrust_mean_kN": float(lt),
        "follower_thrust_mean_kN": float(ft),
        "thrust_saving_pct": float(100.0 * (1.0 - ft / lt)),
        "leader_fuel_mean_kg_s": float(lf),
        "follower_fuel_mean_kg_s": float(ff),
        "fuel_saving_pct": float(100.0 * (1.0 - ff / lf)),
        "xi_mean_b": float(S["xi_b"].mean()), "eta_mean_b": float(S["eta_b"].mean()),
        "zeta_mean_b": float(S["zeta_b"].mean()),
        "xi_std_b": float(S["xi_b"].std()), "eta_std_b": float(S["eta_b"].std()),
        "zeta_std_b": float(S["zeta_b"].std()),
        "eta_min_b": float(S["eta_b"].min()),
        "aileron_mean_deg": float(deg(F["aileron_rad"]).mean()), "aileron_std_deg": float(deg(F["aileron_rad"]).std()),
        "rudder_mean_deg": float(deg(F["rudder_rad"]).mean()), "rudder_std_deg": float(deg(F["rudder_rad"]).std()),
        "elevator_std_deg": float(deg(F["elevator_rad"]).std()),
        "beta_max_deg": float(np.max(np.abs(deg(F["beta_rad"])))),
        "beta_mean_deg": float(deg(F["beta_rad"]).mean()),
        "phi_mean_deg": float(deg(F["phi_rad"]).mean()),
        "diff_thrust_mean_kN": float(F["diff_thrust_n"].mean() / 1e3),
        "diff_thrust_std_kN": float(F["diff_thrust_n"].std() / 1e3),
        "follower_thrust_std_kN": float(F["thrust_n"].std() / 1e3),
        "aileron_saturated_pct": float(100.0 * sat.mean()),
        "follower_max_bank_deg": bank,
        "controlled": bool(bank < CONTROLLED_BANK_DEG and not stopped),
        "stopped": stopped,
        # the leader flies the conventional autopilot in isolated flight (Table 5.2)
        "leader_altitude_std_b": float(L["down_m"].std() / b),
        "leader_airspeed_std_b_s": float(L["airspeed_m_s"].std() / b),
        "leader_cross_track_std_b": float(L["east_m"].std() / b),
        "leader_aileron_std_deg": float(deg(L["aileron_rad"]).std()),
        "leader_rudder_std_deg": float(deg(L["rudder_rad"]).std()),
        "leader_elevator_std_deg": float(deg(L["elevator_rad"]).std()),
        "leader_thrust_std_kN": float(L["thrust_n"].std() / 1e3),
    }
    rep.update(_es_summary(data, tf, F, lt))
    rep.update(_link_summary(data))
    return rep


def _link_summary(data) -> dict:
    """Link keys: how long the receiver had no usable leader data, what it rejected, the worst data age."""
    rejected = ("rejected_nonfinite", "rejected_range", "rejected_stale")
    if _LINK not in data:
        return {k: None for k in ("link_lost_s", "link_first_lost_at_s", "link_max_data_age_s", "link_missing_pct",
                                  *(f"link_{r}" for r in rejected), "link_final_status")}
    t, D = data[_LINK]
    lost = np.isin(D["status"], LOST_STATUSES)
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    # counts since the start of the run: the window's share is the difference (all of it from t = 0)
    count = {k: int(D[k][-1] - (D[k][0] if t[0] > 0.0 else 0)) for k in ("missing", *rejected)}
    rep = {"link_lost_s": float(lost.sum() * dt),
           "link_first_lost_at_s": float(t[np.argmax(lost)]) if lost.any() else None,
           "link_max_data_age_s": float(D["data_age_s"].max()),
           "link_missing_pct": float(100.0 * count["missing"] / len(t))}
    rep.update({f"link_{r}": count[r] for r in rejected})
    rep["link_final_status"] = str(D["status"][-1])
    return rep


def _es_summary(data, tf, F, leader_thrust_kN) -> dict:
    """ES keys: converged (reached optimum_hold), when, where, and the saving from then on."""
    if _ES not in data:
        return {"es_converged": False, "es_converged_at_s": None, "final_eta_b": None, "final_zeta_b": None,
                "es_thrust_saving_pct": None}
    te, E = data[_ES]
    ts, S = data["/follower/separation"]
    held = np.flatnonzero(E["mode"] == "optimum_hold")
    converged = bool(len(held))
    at = float(te[held[0]]) if converged else None
    tail = ts >= ts[-1] - 60.0
    after = tf >= at if converged else np.zeros(len(tf), dtype=bool)
    saving = float(100.0 * (1.0 - F["thrust_n"][after].mean() / 1e3 / leader_thrust_kN)) if after.any() else None
    return {"es_converged": converged, "es_converged_at_s": at,
            "final_eta_b": float(S["eta_b"][tail].mean()), "final_zeta_b": float(S["zeta_b"][tail].mean()),
            "es_thrust_saving_pct": saving,
            "es_final_mode": str(E["mode"][-1]),
            "es_phase_eta_deg": float(np.degrees(E["phase_eta_rad"][-1])),
            "es_phase_zeta_deg": float(np.degrees(E["phase_zeta_rad"][-1]))}


def _span(data) -> float:
    """The wingspan of the run, from the recording's 'fflight' metadata record."""
    meta = data.get("__metadata__", {}).get("fflight", {})
    try:
        return float(meta["span_m"])
    except (KeyError, ValueError):
        raise FflightError("recording has no 'fflight' metadata with span_m") from None


def plot_run(path, out_dir, t_from: float = 0.0, t_to: float = math.inf, models=None) -> list:
    """PNG figures of a run like the thesis' Figs. 6.x: separations, attitude, surfaces, thrust; the
    link's when it was recorded; and for a run with ES, its path over the trim saving (``models``'
    trims, the shipped configuration's when None) and its signals (Figs. 7.11-7.17)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        raise FflightError(f"{out_dir}: no such folder for the plots")
    data = read_topics(path, None, t_from, t_to)
    ts, S = data["/follower/separation"]
    tc, C = data.get("/follower/separation_command", (ts, {"xi_b": S["xi_b"], "eta_b": S["eta_b"],
                                                              "zeta_b": S["zeta_b"]}))
    tf, F = data["/follower/state"]
    tl, L = data["/leader/state"]
    deg = np.degrees
    files = []

    def save(fig, name):
        p = out_dir / name
        fig.savefig(p, dpi=100)
        plt.close(fig)
        files.append(str(p))

    fig, ax = plt.subplots(3, 1, figsize=(10, 8), sharex=True, constrained_layout=True)
    for a, key, label in zip(ax, ("xi_b", "eta_b", "zeta_b"), (r"$\xi$", r"$\eta$", r"$\zeta$ (below +)")):
        a.plot(ts, S[key], label="separation")
        a.plot(tc, C[key], "--", label="command")
        a.set_ylabel(label + " [b]")
        a.grid(True, lw=0.3)
    ax[0].legend()
    ax[-1].set_xlabel("time [s]")
    save(fig, "separations.png")

    def degrees_panel(keys, labels, name):
        fig, ax = plt.subplots(len(keys), 1, figsize=(10, 8), sharex=True, constrained_layout=True)
        for a, key, label in zip(ax, keys, labels):
            a.plot(tf, deg(F[key]))
            a.set_ylabel(label + " [deg]")
            a.grid(True, lw=0.3)
        ax[-1].set_xlabel("time [s]")
        save(fig, name)

    degrees_panel(("theta_rad", "phi_rad", "beta_rad"), ("pitch", "roll", "sideslip"), "attitude.png")
    degrees_panel(("aileron_rad", "rudder_rad", "elevator_rad"), ("aileron", "rudder", "elevator"), "surfaces.png")

    fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True, constrained_layout=True)
    ax[0].plot(tl, L["thrust_n"] / 1e3, label="leader")
    ax[0].plot(tf, F["thrust_n"] / 1e3, label="follower")
    ax[0].set_ylabel("thrust [kN]")
    ax[0].legend()
    ax[1].plot(tf, F["diff_thrust_n"] / 1e3)
    ax[1].set_ylabel("differential thrust [kN]")
    ax[1].set_xlabel("time [s]")
    for a in ax:
        a.grid(True, lw=0.3)
    save(fig, "thrust.png")

    if _LINK in data:
        td, D = data[_LINK]
        fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True, constrained_layout=True)
        ax[0].plot(td, D["data_age_s"])
        ax[0].set_ylabel("leader data age [s]")
        lost = np.isin(D["status"], LOST_STATUSES)
        ax[1].plot(ts, S["eta_b"], label=r"$\eta$")
        ax[1].fill_between(td, 0, 1, where=lost, transform=ax[1].get_xaxis_transform(), alpha=0.2,
                           label="link lost / recovering")
        ax[1].set_ylabel(r"$\eta$ [b]")
        ax[1].set_xlabel("time [s]")
        ax[1].legend()
        for a in ax:
            a.grid(True, lw=0.3)
        save(fig, "link.png")
    if _ES in data:
        for name, fig in es_figures(data, models):
            save(fig, name)
    return files


def es_figures(data, models=None, grid=None):
    """(file name, figure) of the ES path (over ``models``' trims on ``grid``, plots.es_path's by
    default) and the ES signals, from a run's ``read_topics`` data."""
    from .. import plots
    from ..control.extremum_seeking import band_pass
    te, E = data[_ES]
    ts, S = data["/follower/separation"]
    meta = data["__metadata__"].get("fflight", {})
    tf, F = data["/follower/state"]
    held = np.flatnonzero(E["mode"] == "optimum_hold")
    stop = (float(np.interp(te[held[0]], ts, S["eta_b"])), float(np.interp(te[held[0]], ts, S["zeta_b"]))) \
        if len(held) else None
    if models is None:
        from .setup import Models
        models = Models()
    tail = tf >= tf[-1] - 60.0
    kept = math.degrees(float(F["aileron_rad"][tail].mean())) if meta.get("steady_aileron") == "allocated" else 0.0
    fixed = plots.es_trim_request(models, meta.get("complementary_filter", "off"),
                                  float(F["diff_thrust_n"][tail].mean() / 1e3), kept)
    yield "es_path.png", plots.es_path(models, S["eta_b"], S["zeta_b"], stop, fixed, *([grid] if grid else []))
    # the ES's band-pass of the objective, again: settled at the window's first engaged tick, as the ES is
    y = np.full(len(te), np.nan)
    engaged = np.flatnonzero(E["mode"] != "approach")
    if len(engaged) and "es_period_s" in meta and len(te) > 1:
        f = band_pass(float(meta["es_period_s"]), float(np.median(np.diff(te))))
        k0 = engaged[0]
        f.settle(float(E["objective_deg"][k0]))
        y[k0:] = [f.step(float(J)) for J in E["objective_deg"][k0:]]
    yield "es_signals.png", plots.es_signals(te, E, ts, S, y, models.config.extremum_seeking.zones)
