"""`fflight bench --soak`: one scenario flown distributed in lockstep for hours (docs/faults.md, "Long runs").

What a long run could hide: a message lost or delivered out of order on some topic, or a node whose
memory grows with the ticks. The recording answers the first: every recorded topic holds its message at
each of its ticks from the run's first to its last (every tick; the viewers' every tenth; /tf_static at
the first), once and in order, so a topic without messages, or one that starts late or stops early,
fails. Each node's resident memory, sampled while it flies, answers the second.
"""
from __future__ import annotations

import dataclasses
import os
import tempfile
import threading
from pathlib import Path

from ..sim.components import RunSetup
from ..sim.scenario import scenario_path
from ..sim.standard import STANDARD_TOPICS, TF_STATIC_TOPIC, VIEWER_EVERY_TICKS
from .bench import bench_scenario_file
from .graph import RECORDED_TOPICS
from .launch import Launch

__all__ = ["soak", "expected_ticks", "message_order", "memory_growth", "SETTLE_S", "MAX_GROWTH_PCT"]

#: the first simulated seconds are not growth: imports finish, caches and the first chunks fill
SETTLE_S = 600.0
#: a soak passes when no node's resident memory grows more than this after SETTLE_S [%]
MAX_GROWTH_PCT = 5.0
#: each node's resident memory is read this often [s of wall time]
SAMPLE_EVERY_S = 1.0


def _rss_kb(pid: int) -> int | None:
    """Resident memory of process ``pid`` [kB] (None: gone)."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


def expected_ticks(topic: str, first: int, last: int) -> range:
    """The ticks of [first, last] at which the recorder must hold a message of ``topic``: every tick, the
    viewers' every VIEWER_EVERY_TICKS-th (k % VIEWER_EVERY_TICKS == 0), /tf_static the first only."""
    if topic == TF_STATIC_TOPIC:
        return range(first, first + 1)
    every = VIEWER_EVERY_TICKS if topic in STANDARD_TOPICS else 1
    return range(-(-first // every) * every, last + 1, every)


def message_order(path, dt_ns: int, first: int, last: int) -> dict:
    """Per recorded topic: {'messages', 'lost', 'out_of_order', 'unexpected'} for a run recorded from
    tick ``first`` to tick ``last``, in the order the file holds them.

    'lost' counts the ticks of :func:`expected_ticks` without a message (before a topic's first message
    and after its last too, so a topic with none has lost them all), 'out_of_order' the messages not later
    than one before them, 'unexpected' those at a tick the topic has none, or a second at one.
    """
    from mcap.reader import make_reader
    seen: dict = {t: set() for t in RECORDED_TOPICS}
    latest: dict = {}
    out = {t: {"messages": 0, "lost": 0, "out_of_order": 0, "unexpected": 0} for t in RECORDED_TOPICS}
    expected = {t: expected_ticks(t, first, last) for t in RECORDED_TOPICS}
    with open(path, "rb") as fh:
        for _, channel, message in make_reader(fh).iter_messages(log_time_order=False):
            topic, t = channel.topic, message.log_time
            if topic not in out:
                continue                 # the log and the run's events: not periodic
            row = out[topic]
            row["messages"] += 1
            if topic in latest and t <= latest[topic]:
                row["out_of_order"] += 1
            latest[topic] = max(t, latest.get(topic, t))
            k, off = divmod(t, dt_ns)
            if off or k not in expected[topic] or k in seen[topic]:
                row["unexpected"] += 1
            else:
                seen[topic].add(k)
    for topic, row in out.items():
        row["lost"] = len(expected[topic]) - len(seen[topic])
    return out


def memory_growth(samples, settle_s: float = SETTLE_S) -> dict:
    """{'rss_at_settle_kb', 'rss_max_kb', 'growth_pct'} of one node's [(sim s, RSS kB)] samples: the
    largest after ``settle_s`` against the first there."""
    after = [rss for sim, rss in samples if sim >= settle_s]
    if not after:
        return {"rss_at_settle_kb": None, "rss_max_kb": None, "growth_pct": None}
    return {"rss_at_settle_kb": after[0], "rss_max_kb": max(after),
            "growth_pct": 100.0 * (max(after) - after[0]) / after[0]}


def soak(models, scenario_ref: str, duration_s: float, progress: bool = False) -> dict:
    """Fly ``scenario_ref`` for ``duration_s`` distributed in lockstep (one process per node, recording),
    sampling each node's memory; the figures and whether the soak passed (on every recorded topic nothing
    lost, reordered or unexpected, :func:`message_order`; no node's memory grown more than MAX_GROWTH_PCT
    after SETTLE_S, or half the run if that is shorter)."""
    source = scenario_path(scenario_ref, models.dir)
    scen = dataclasses.replace(models.config.scenario(str(source)), warmup_s=0.0, duration_s=duration_s)
    s = RunSetup(models, scen)
    scenario_file = bench_scenario_file(source, scen)
    fd, bag = tempfile.mkstemp(suffix=".mcap", prefix=f"{scen.name}-soak-")
    os.close(fd)
    launch = Launch(scenario_file, Path(bag), config_dir=models.dir.resolve(), progress=progress,
                    total_ticks=s.run_ticks, dt=s.dt, label=f"soak {scen.name}")
    samples: dict = {}
    stop = threading.Event()

    def sample() -> None:
        while not stop.wait(SAMPLE_EVERY_S):
            sim = launch.tick * s.dt
            for name, p in list(launch.children.items()):
                rss = _rss_kb(p.pid)
                if rss is not None:
                    samples.setdefault(name, []).append((sim, rss))

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    try:
        stats = launch.run()
        stop.set()
        sampler.join()
        order = message_order(bag, s.dt_ns, 0, s.run_ticks - 1) if not stats["error"] else {}
    finally:
        stop.set()
        os.unlink(bag)
        os.unlink(scenario_file)
    settle_s = min(SETTLE_S, duration_s / 2.0)
    memory = {name: memory_growth(samples.get(name, []), settle_s) for name in launch.children}
    grown = [n for n, m in memory.items() if m["growth_pct"] is None or m["growth_pct"] >= MAX_GROWTH_PCT]
    complete = not stats["error"] and not stats["stopped"] and stats["ticks"] == s.run_ticks
    out = {"scenario": scen.name, "sim_seconds": duration_s, "settle_s": settle_s, "wall_s": stats["wall_s"],
           "real_time_factor": stats["real_time_factor"], "ticks": stats["ticks"],
           "error": stats["error"] or stats["stopped"],
           "messages": sum(r["messages"] for r in order.values()), "lost": sum(r["lost"] for r in order.values()),
           "out_of_order": sum(r["out_of_order"] for r in order.values()),
           "unexpected": sum(r["unexpected"] for r in order.values()),
           "topics_without_messages": sorted(t for t, r in order.items() if not r["messages"])}
    for name, m in memory.items():
        out[f"{name}_rss_mb"] = None if m["rss_max_kb"] is None else m["rss_max_kb"] / 1024.0
        out[f"{name}_growth_pct"] = m["growth_pct"]
    reasons = ([out["error"]] if out["error"] else []) + ([] if complete or out["error"] else ["run incomplete"])
    reasons += [f"{out[k]} messages {k.replace('_', ' ')}" for k in ("lost", "out_of_order", "unexpected") if out[k]]
    reasons += [f"no message on {t}" for t in out["topics_without_messages"]]
    reasons += [f"{n} memory grew {memory[n]['growth_pct']:.1f} %" if memory[n]["growth_pct"] is not None
                else f"{n} memory not sampled" for n in grown]
    out["passed"] = not reasons
    out["failed_because"] = "; ".join(reasons)
    return out
