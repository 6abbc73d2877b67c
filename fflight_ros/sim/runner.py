"""The in-process runner: every component stepped in the tick order of the distributed system.

Tick k (docs/architecture.md): turbulence gives the leader's gusts and the follower's (the same
frozen field t* later); the leader reports state(k) and its autopilot answers; the
air-to-air link carries the leader's state (with the scenario's faults); the follower
reports state(k), its separation and the wake loads; the ES supervisor answers with the
separation command (seeing the link receiver's status of tick k-1); the receiver checks
and dead-reckons what the link delivered and formation-hold, on the separation command of
tick k-1, answers with a raw demand;
the complementary filter turns it into the actuator command; both
aircraft then integrate to k+1 with the commands of tick k. Every message of the
tick is handed to the recorder with the tick's sim time.
"""
from __future__ import annotations

import time
from typing import NamedTuple

from .components import (
    FollowerInWake,
    LeaderWithAutopilot,
    Link,
    LinkedFormationHold,
    RunSetup,
    RunStopped,
    SeparationCommander,
    TurbulenceSource,
    complementary_filter,
    stop_reason,
)
from .parameters import OWNED, to_json
from .standard import (
    MARKERS_TOPIC,
    STANDARD_TOPICS,
    TF_STATIC_TOPIC,
    TF_TOPIC,
    VIEWER_EVERY_TICKS,
    MarkerView,
    TransformView,
)
from .topics import CLOCK_TOPIC, TOPICS, TickEncoder, check_topics, frame_prefix, tick_messages, topic_type

__all__ = ["Formation", "run", "run_metadata", "parameters_metadata"]


class TickOutput(NamedTuple):
    """Everything one tick produced (what the nodes publish; a tuple: one is made every tick)."""

    tick: int
    gust_leader: object
    leader: object
    leader_cmd: object
    link: object          # LinkFrame
    follower: object      # FollowerReport
    sep_cmd: object
    demand: object
    cmd: object
    es: object
    link_diagnostics: object


class Formation:
    """Leader, follower and every controller of a scenario, stepped one tick at a time (the nodes' order)."""

    def __init__(self, models, scenario, gains: dict | None = None, parameters: dict | None = None):
        """``parameters``: node -> {ROS parameter: value} set for that node's component (sim/parameters.py)."""
        self.setup = s = RunSetup(models, scenario, gains, parameters)
        self.dt, self.dt_ns = s.dt, s.dt_ns
        self.turbulence = TurbulenceSource(s)
        self.leader = LeaderWithAutopilot(s)
        self.link = Link(s)
        self.follower = FollowerInWake(s)
        self.es = SeparationCommander(s)
        self.hold = LinkedFormationHold(s)
        self.cf = complementary_filter(s)
        self.k = 0
        self._link_status = None     # the receiver's status of the previous tick (the ES sees it)
        self._sep_cmd = None         # the ES supervisor's command of the previous tick (formation-hold's)

    def tick(self) -> TickOutput:
        """Run tick k: everybody answers state(k), then both aircraft integrate to k+1."""
        k = self.k
        g_l = self.turbulence.step(k)
        s_l, cmd_l = self.leader.step(k, g_l)
        link = self.link.step(k, s_l)
        rep = self.follower.report(k, g_l, s_l)
        sep_cmd, status = self.es.step(k, rep.sep, rep.state, self._link_status, link)
        demand, diag = self.hold.step(k, rep.state, link, self._sep_cmd)
        cmd = self.cf.step(demand)
        self.es.observe(cmd)
        self.follower.integrate(cmd)
        self._link_status, self._sep_cmd = diag.status, sep_cmd
        self.k += 1
        return TickOutput(k, g_l, s_l, cmd_l, link, rep, sep_cmd, demand, cmd, status, diag)


def run_metadata(models, scenario, mode: str, es_period_s: float | None = None) -> dict:
    """The "fflight" metadata record of a recording (``es_period_s``: the ES supervisor's dither period)."""
    meta = {"scenario": scenario.name, "seed": scenario.seed, "turbulence": scenario.turbulence,
            "complementary_filter": scenario.complementary_filter.mode,
            "steady_aileron": scenario.complementary_filter.steady_aileron,
            "turbulence_schedule": [{"time_s": c.time_s, "level": c.level} for c in scenario.turbulence_schedule],
            "span_m": models.span, "exchange_rate_hz": models.integration.exchange_rate_hz, "mode": mode}
    if scenario.es is not None and es_period_s is not None:   # `fflight report --plots` redraws the band-pass
        meta["es_period_s"] = es_period_s
    return meta


def parameters_metadata(setup) -> dict:
    """The "fflight_parameters" metadata record: node -> its tunables' values as JSON."""
    return {role: to_json(setup.parameter_values(role)) for role in OWNED}


def run(models, scenario, recorder=None, duration_s: float | None = None, progress: bool = True,
        topics=None, parameters: dict | None = None, namespace: str = "") -> dict:
    """Run ``scenario`` in-process; returns {'ticks', 'sim_s', 'wall_s', 'real_time_factor'}.

    ``recorder`` gets /clock and the data ``topics`` (default: every one, `topics.TOPICS` and the
    viewers' `standard.STANDARD_TOPICS`); ``parameters`` as :class:`Formation`'s; the frame ids as a
    launch in ROS ``namespace`` writes them (topics.frame_prefix; the topic names stay the run's own).
    """
    from tqdm import tqdm

    f = Formation(models, scenario, parameters=parameters)
    n = f.setup.run_ticks if duration_s is None else int(round(duration_s / f.dt))
    warmup = f.setup.warmup_ticks
    recorded = (*TOPICS, *STANDARD_TOPICS, TF_STATIC_TOPIC) if topics is None else check_topics(topics)
    per_tick = tuple(t for t in recorded if t in TOPICS)
    odometry = tuple(t for t in recorded if t in STANDARD_TOPICS and t not in (MARKERS_TOPIC, TF_TOPIC))
    prefix = frame_prefix(namespace)
    markers = MarkerView(f.setup, prefix) if MARKERS_TOPIC in recorded else None
    #: the transform tree, as the ES supervisor node publishes it (only what is recorded is written)
    transforms = TransformView(f.dt_ns, warmup, prefix) if {TF_TOPIC, TF_STATIC_TOPIC} & set(recorded) else None
    if recorder is not None:
        for topic in (CLOCK_TOPIC, *recorded):
            recorder.add_topic(topic, topic_type(topic))
        es = f.setup.es_params
        recorder.add_metadata("fflight", run_metadata(models, scenario, "in-process", es and es.period_s))
        recorder.add_metadata("fflight_parameters", parameters_metadata(f.setup))
    encode = TickEncoder(per_tick, f.dt_ns, prefix) if recorder is not None else None
    t0 = time.perf_counter()
    bar = tqdm(total=n + warmup, unit="tick", disable=not progress, mininterval=0.5, desc=scenario.name or "run")
    every = max(1, int(round(1.0 / f.dt)))
    stopped = ""
    try:                    # the bar closed first, so an error prints on a line of its own
        for i in range(n + warmup):
            try:
                out = f.tick()
            except (RunStopped, FloatingPointError) as exc:
                stopped = stop_reason(exc, i * f.dt)
                break
            if recorder is not None and i >= warmup:
                recorder.write_many(encode.topics, out.tick * f.dt_ns, encode(out))
                if out.tick % VIEWER_EVERY_TICKS == 0:
                    for topic, data in tick_messages(out.tick, f.dt_ns, out, odometry, prefix):
                        recorder.write(topic, out.tick * f.dt_ns, data)
                    if markers is not None:
                        recorder.write(MARKERS_TOPIC, out.tick * f.dt_ns,
                                       markers.step(out.tick, out.leader, out.follower.state, out.sep_cmd, out.es))
                if transforms is not None:
                    for topic, data in transforms.step(out.tick, out.leader, out.follower.state):
                        if topic in recorded:
                            recorder.write(topic, out.tick * f.dt_ns, data)
            if (i + 1) % every == 0 and progress:
                wall = time.perf_counter() - t0
                bar.update(every)
                sim = (i + 1) * f.dt
                bar.set_postfix_str(f"sim {sim:.0f} s, RTF {sim / max(wall, 1e-9):.0f}x", refresh=False)
    finally:
        bar.close()
    wall = time.perf_counter() - t0
    done = f.k
    if recorder is not None:
        recorder.add_metadata("fflight_outcome", {"stopped": stopped, "ticks": max(0, done - warmup)})
    sim = done * f.dt
    return {"ticks": max(0, done - warmup), "sim_s": sim, "wall_s": wall,
            "real_time_factor": sim / max(wall, 1e-9), "stopped": stopped}
