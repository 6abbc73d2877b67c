"""The ``fflight`` command: trims, wake increments, linear models, maps and benchmarks.

Bad input gives one line on stderr naming the problem and exit status 2.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
from pathlib import Path

from .config import FflightError, RecordingFailed

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, as for every other bad input
        raise FflightError(f"{self.prog}: {message}")


def _models(args):
    from .sim.setup import Models
    return Models(args.config_dir)


def _fixed_pairs(items):
    out = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep:
            raise FflightError(f"--fix expects NAME=VALUE, found '{item}'")
        try:
            out[key.strip()] = float(value)
        except ValueError:
            raise FflightError(f"--fix {key}: '{value}' is not a number") from None
    return out


def _value(text: str):
    """A command-line value as YAML reads it: 1.5 a number, light a string, true a boolean."""
    import yaml
    try:
        return yaml.safe_load(text) if text.strip() else text
    except yaml.YAMLError:
        return text


def _assignment(text: str) -> tuple[str, object]:
    """--set KEY=VALUE: a dotted scenario key and its value."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise FflightError(f"--set expects KEY=VALUE (a dotted scenario key), found '{text}'")
    return key.strip(), _value(value)


def _grid(text: str) -> tuple[str, tuple]:
    """--grid KEY=START:STOP:STEP (STOP included) or KEY=V1,V2,...: a key and its values."""
    key, sep, spec = text.partition("=")
    key = key.strip()
    if not sep or not key or not spec.strip():
        raise FflightError(f"--grid expects KEY=START:STOP:STEP or KEY=V1,V2,..., found '{text}'")
    if "," in spec or ":" not in spec:
        return key, tuple(_value(v) for v in spec.split(","))
    parts = spec.split(":")
    try:
        start, stop, step = (float(v) for v in parts)
    except ValueError:
        raise FflightError(f"--grid {key}: '{spec}' is not START:STOP:STEP numbers") from None
    if not all(map(math.isfinite, (start, stop, step))) or step == 0.0 or (stop - start) / step < 0.0:
        raise FflightError(f"--grid {key}: '{spec}' does not step from START to STOP")
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    if n > 10000:
        raise FflightError(f"--grid {key}: '{spec}' gives {n} values (at most 10000)")
    integral = not any(c in spec.lower() for c in ".e")
    values = tuple(int(round(start + i * step)) if integral else round(start + i * step, 12) for i in range(n))
    return key, values


def _seeds(text: str) -> tuple[int, ...]:
    """--seeds 1-50 or 1,4,7-9: turbulence seeds, each once, in order."""
    seeds = []
    for part in text.split(","):
        lo, dash, hi = part.strip().partition("-")
        try:
            first, last = int(lo), int(hi if dash else lo)
        except ValueError:
            raise FflightError(f"--seeds expects FIRST-LAST or a list like 1,4,7-9, found '{text}'") from None
        if first < 0 or last < first:
            raise FflightError(f"--seeds: '{part.strip()}' is not a range of seeds >= 0")
        seeds.extend(range(first, last + 1))
    return tuple(dict.fromkeys(seeds))


def _warn_validity(eta: float) -> None:
    if abs(eta) < 1.0:
        print(f"fflight: warning: |eta| = {abs(eta):g} < 1: the wake model is valid only outside one span "
              "(thesis L897)", file=sys.stderr)


def _print(result: dict, as_json: bool, width: int = 16, decimals: int = 4) -> None:
    if as_json:
        print(json.dumps(result, indent=2))
        return
    for key, value in result.items():
        if isinstance(value, float):
            print(f"{key:>{width}s}  {value:.{decimals}f}")
        else:
            print(f"{key:>{width}s}  {value}")


def cmd_trim(args) -> int:
    """`fflight trim`: isolated trim of a Table 4.1 condition, or the follower's in the wake."""
    m = _models(args)
    fixed = _fixed_pairs(args.fix) or None
    if args.allocate and (args.eta is None or fixed):
        raise FflightError("--allocate needs --eta (the follower in the wake) and no --fix (it fixes nothing)")
    if args.eta is None:
        if args.zeta is not None:
            raise FflightError("--zeta needs --eta (the follower's lateral separation)")
        result = m.isolated_trim(args.condition, fixed)
        report = result.report()
    else:
        zeta = 0.0 if args.zeta is None else args.zeta
        _warn_validity(args.eta)
        if args.allocate:
            from .control.design import allocate
            result = allocate(m, args.eta, zeta)
        else:
            result = m.follower_trim(args.eta, zeta, args.mode, fixed)
        report = result.report()
        leader = m.leader_trim
        report["thrust_saving_pct"] = 100.0 * (1.0 - result.T_h / leader.T_h)
        report["fuel_saving_pct"] = 100.0 * (1.0 - result.fuel_flow / leader.fuel_flow)
        limit = m.airframe.actuators.aileron.max_deg
        if abs(report["aileron_deg"]) > limit:
            print(f"fflight: warning: aileron {report['aileron_deg']:.1f} deg beyond its +/-{limit:g} deg "
                  "limit: not trimmable with these surfaces", file=sys.stderr)
    _print(report, args.json)
    return 0


def cmd_wake(args) -> int:
    """`fflight wake`: the six wake increments at a separation."""
    from .models.wake import increments
    m = _models(args)
    m.check_separation(args.eta, args.zeta)
    _warn_validity(args.eta)
    CL = m.leader_trim.CL
    inc = increments(m.wake_at(args.eta, args.zeta, CL), CL)
    _print(inc._asdict(), args.json, decimals=6)
    return 0


def cmd_linearize(args) -> int:
    """`fflight linearize`: eigenvalues by mode about the isolated or formation trim."""
    from .models.linearize import identify_modes, linearize
    m = _models(args)
    if args.eta is None:
        if args.zeta is not None:
            raise FflightError("--zeta needs --eta (the follower's lateral separation)")
        model = linearize(m.plant, m.leader_trim, m.span)
    else:
        zeta = 0.0 if args.zeta is None else args.zeta
        _warn_validity(args.eta)
        tr = m.follower_trim(args.eta, zeta, args.mode)
        model = linearize(m.plant, tr, m.span, m.wake_at, (args.eta, zeta))
    modes = identify_modes(model)
    if args.json:
        print(json.dumps(modes, indent=2))
        return 0
    for name, poles in modes.items():
        text = ", ".join(f"{re:+.5f}{im:+.5f}j" for re, im in poles) or "-"
        print(f"{name:>13s}  {text}")
    return 0


def _save_figure(fig, out: Path) -> None:
    """Write a figure atomically: nothing half-written on failure."""
    out = Path(out)
    if not out.parent.is_dir():
        raise FflightError(f"{out.parent}: no such folder for the plot")
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=out.parent)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def cmd_wake_map(args) -> int:
    """`fflight wake-map`: PNG of the wake increments."""
    from .plots import wake_map
    m = _models(args)
    _save_figure(wake_map(m, args.points), args.out)
    print(f"wrote {args.out}")
    return 0


def cmd_trim_map(args) -> int:
    """`fflight trim-map`: PNG of the follower's trim thrust saving."""
    from .plots import trim_map
    m = _models(args)
    _save_figure(trim_map(m, args.points, args.mode, progress=not args.quiet), args.out)
    print(f"wrote {args.out}")
    return 0


def cmd_design(args) -> int:
    """`fflight design`: derive every gain from config/design.yaml, fly them in moderate and severe
    turbulence, write config/gains.yaml (refused when a check loses control), print the loops."""
    import warnings

    from .control.design import design, write_gains
    m = _models(args)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        gains, reports = design(m)
    for r in reports:
        print(r.line())
    out = args.out or (m.dir / "gains.yaml")
    if args.check_s > 0.0:
        from .sim.gain_check import check_in_turbulence
        print(f"nonlinear check, the actuators' limits on ({args.check_s:g} s each, seed 1):")
        checks = check_in_turbulence(m, gains, duration_s=args.check_s)
        for c in checks:
            print(c.line())
        for c in checks:
            if c.lost:
                raise FflightError(f"the designed gains lose control in {c.level} turbulence ({c.lost}): "
                                   f"{out} not written")
    write_gains(gains, reports, out)
    print(f"wrote {out}")
    return 0


BAG_HELP = ("MCAP file to write, or without the .mcap suffix a rosbag2 bag folder (NAME/NAME_0.mcap and "
            "metadata.yaml; default: bags/<scenario>-<time>.mcap)")


def _bag_path(args, scenario_name: str) -> Path:
    if args.bag is not None:
        return Path(args.bag)
    import time as _time

    from .config import config_dir
    bags = config_dir().parent / "bags"
    bags.mkdir(exist_ok=True)
    return bags / f"{scenario_name}-{_time.strftime('%Y%m%d-%H%M%S')}.mcap"


def _scenario(args, m):
    """The scenario named on the command line, with --seed and --duration applied."""
    import dataclasses

    from .sim.scenario import OWN_OPTIONS
    settings = dict(getattr(args, "set", None) or ())
    for key in settings:
        if key in OWN_OPTIONS:
            raise FflightError(f"--set {key}: '{key}' has an option of its own: {OWN_OPTIONS[key]}")
    try:
        scen = m.config.scenario(args.scenario, settings)
    except FflightError as exc:
        raise FflightError(f"--set: {exc}" if settings else str(exc)) from None
    if args.seed is not None:
        if args.seed < 0:
            raise FflightError(f"--seed must be >= 0, found {args.seed}")
        scen = dataclasses.replace(scen, seed=args.seed)
    if args.duration is not None:
        scen = dataclasses.replace(scen, duration_s=args.duration)
    return scen


def _finish_run(path, stats, args, aileron) -> int:
    """Print where the run went and its report (``aileron``: the airframe's aileron ActuatorLimits);
    exit status 1 if it stopped."""
    from .sim.bag import mcap_file
    from .sim.report import SUMMARY_TOPICS, summarize
    where = f" on ROS domain {stats['domain']}" if "domain" in stats else ""
    print(f"recorded {path} ({stats['ticks']} ticks, real-time factor {stats['real_time_factor']:.1f}x){where}",
          file=sys.stderr if args.json else sys.stdout)
    if stats.get("error"):
        print(f"fflight: run failed: {stats['error']}", file=sys.stderr)
        return 1
    if stats["stopped"]:
        print(f"fflight: run stopped: {stats['stopped']}", file=sys.stderr)
    missing = [t for t in SUMMARY_TOPICS if t not in (getattr(args, "topics", None) or SUMMARY_TOPICS)]
    if missing:
        print(f"no report: it needs {', '.join(missing)} recorded", file=sys.stderr)
    elif stats["ticks"] and mcap_file(path).is_file():
        _print(summarize(path, aileron=aileron), args.json, width=28)
    return 1 if stats["stopped"] else 0


def cmd_run(args) -> int:
    """`fflight run SCENARIO --in-process`: run a scenario, record its topics (--topics, default every one)
    to MCAP, print the report."""
    from .sim.recorder import McapRecorder
    from .sim.runner import run
    if not args.in_process:
        raise FflightError("`fflight run` runs in-process only (say --in-process); the distributed run is "
                           "`fflight launch`")
    from .sim.components import RunSetup
    from .sim.topics import check_definitions, check_topics
    m = _models(args)
    scen = _scenario(args, m)
    s = RunSetup(m, scen)              # bad separations, gains or link parameters: refused before the file exists
    parameters = _parameters(args, s)   # ... and a bad params file
    check_definitions()             # ... and unreadable message definitions
    topics = None if args.topics is None else check_topics(args.topics)   # ... and unknown topics
    path = _bag_path(args, scen.name)
    rec = McapRecorder(path)
    try:
        stats = run(m, scen, rec, progress=not args.quiet, topics=topics, parameters=parameters)
    finally:
        rec.close()
    return _finish_run(path, stats, args, m.airframe.actuators.aileron)


def _parameters(args, setup, namespace: str = "") -> dict:
    """node -> {parameter: value} of --params-file (checked against ``setup``, the nodes in
    ``namespace``), {} without one."""
    if args.params_file is None:
        return {}
    from .nodes.params import params_file_values
    return params_file_values(args.params_file, setup, namespace)


def cmd_launch(args) -> int:
    """`fflight launch SCENARIO`: every node its own process (or --composed), recorded, then the report."""
    from .nodes.launch import Launch, check_namespace, check_nodes
    from .sim.components import RunSetup
    from .sim.topics import check_definitions
    nodes = check_nodes(args.nodes.split(",")) if args.nodes is not None else None
    namespace = check_namespace(args.namespace)
    if nodes is not None and args.composed:
        raise FflightError("--nodes and --composed exclude each other")
    m = _models(args)
    scen = _scenario(args, m)
    s = RunSetup(m, scen)              # bad separations, missing gains: refused before anything starts
    parameters = _parameters(args, s, namespace)  # ... and a bad params file
    check_definitions()
    from .nodes.base import check_messages
    check_messages()                # ... and message packages that are not built
    path = _bag_path(args, scen.name).resolve()
    if not path.parent.is_dir():
        raise FflightError(f"{path.parent}: no such folder for the recording")
    ref = args.scenario if not args.scenario.endswith((".yaml", ".yml")) else str(Path(args.scenario).resolve())
    launch = Launch(ref, path, mode=args.mode, seed=args.seed, duration_s=args.duration, composed=args.composed,
                    config_dir=m.dir.resolve(), progress=not args.quiet, total_ticks=s.warmup_ticks + s.run_ticks,
                    dt=s.dt, warmup_ticks=s.warmup_ticks, label=scen.name, nodes=nodes,
                    parameters=parameters, namespace=namespace, foxglove=args.foxglove)
    from .nodes.base import end_process
    try:
        stats = launch.run()
    except KeyboardInterrupt:
        end_process(_interrupted())
    # the launcher may have left its middleware without the teardown (Launch.run): the process ends
    # without the interpreter's, whose finalizers would run it, as a node process does
    if nodes is not None and "recorder" not in nodes:
        print(f"ran {', '.join(nodes)} ({stats['ticks']} ticks); the recording is the other host's",
              file=sys.stderr if args.json else sys.stdout)
        end_process(1 if stats["stopped"] or stats.get("error") else 0)
    end_process(_finish_run(path, stats, args, m.airframe.actuators.aileron))


def cmd_replay(args) -> int:
    """`fflight replay BAG`: republish a recording on its topics and clock."""
    import os

    from .sim.report import open_recording
    channels, _ = open_recording(args.bag)
    rate = 1.0 if args.rate is None else args.rate
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    from .nodes.base import main_for
    from .nodes.player import PlayerNode
    view = f"; Foxglove: ws://127.0.0.1:{args.foxglove}" if args.foxglove is not None else ""
    print(f"replaying {args.bag} ({len(channels)} topics) on ROS domain {os.environ.get('ROS_DOMAIN_ID', '0')}"
          f"{', as fast as possible' if args.fast else f', rate {rate:g}x'}{', looping' if args.loop else ''}{view}",
          file=sys.stderr)
    ros = ["fflight", "--ros-args", "-p", f"bag:={Path(args.bag).resolve()}", "-p", f"rate:={float(rate)!r}",
           "-p", f"fast:={'true' if args.fast else 'false'}", "-p", f"loop:={'true' if args.loop else 'false'}",
           "-p", f"wait_subscribers:={args.wait_subscribers}", "-p", f"foxglove:={args.foxglove or 0}"]
    return main_for(PlayerNode, args=ros)


def cmd_topic(args) -> int:
    """`fflight topic list|echo|hz`: inspect a live graph on this ROS_DOMAIN_ID (or --launch PID's)."""
    from .nodes import tools
    if args.launch is not None:
        tools.use_launch(args.launch)
    if args.action == "list":
        return tools.topic_list(args.wait)
    if not args.topic:
        raise FflightError(f"topic {args.action}: name the topic")
    if args.action == "echo":
        return tools.topic_echo(args.topic, args.count, args.wait)
    return tools.topic_hz(args.topic, args.duration, args.wait)


def cmd_param(args) -> int:
    """`fflight param list|get|dump NODE`: a running node's parameters."""
    from .nodes import tools
    if args.launch is not None:
        tools.use_launch(args.launch)
    if args.action == "get":
        if not args.names:
            raise FflightError("param get: name the parameters")
        return tools.param_get(args.node, args.names, args.wait)
    if args.names:
        raise FflightError(f"param {args.action}: takes only the node, found '{args.names[0]}'")
    return (tools.param_list if args.action == "list" else tools.param_dump)(args.node, args.wait)


def _print_table(table: str, rep: dict, meta: dict, as_json: bool) -> None:
    """The thesis' Table ``table`` entries beside the run's, and their ratio, one row each."""
    from .sim.thesis_tables import table_rows
    rows = table_rows(table, rep, meta)
    if as_json:
        print(json.dumps(rows, indent=2))
        return
    print(f"Table {table}, {meta.get('turbulence')} turbulence, seed {meta.get('seed')}")
    print(f"{'entry':>24s}  {'thesis':>9s}  {'run':>9s}  {'ratio':>6s}")
    for r in rows:
        print(f"{r['entry']:>24s}  {r['thesis']:9.4g}  {r['run']:9.4g}  {r['ratio']:6.2f}")


def cmd_report(args) -> int:
    """`fflight report RUN`: summary of a recording (and its plots)."""
    from .sim.report import plot_run, recording_metadata, summarize
    t_to = math.inf if args.to is None else args.to
    if args.from_ < 0 or t_to <= args.from_:
        raise FflightError(f"--from {args.from_:g} --to {t_to:g}: empty window")
    from .models.airframe import load_airframe
    rep = summarize(args.run, args.from_, t_to, load_airframe(args.config_dir).actuators.aileron)
    if args.table is not None:
        _print_table(args.table, rep, recording_metadata(args.run).get("fflight", {}), args.json)
        return 0
    _print(rep, args.json, width=28)
    if args.plots is not None:
        for f in plot_run(args.run, args.plots, args.from_, t_to, _models(args)):
            print(f"wrote {f}", file=sys.stderr)
    return 0


def cmd_sweep(args) -> int:
    """`fflight sweep SCENARIO --out DIR`: the scenario over seeds and settings on Dask (sim/sweep.py)."""
    from .sim.scenario import load_scenario
    from .sim.sweep import HEADLINE_KEYS, Sweep, run_sweep
    if args.workers is not None and args.workers < 1:
        raise FflightError(f"--workers must be >= 1, found {args.workers}")
    if args.workers is not None and args.scheduler is not None:
        raise FflightError("--workers and --scheduler: choose one (a scheduler has its own workers)")
    if args.from_ < 0.0 or (args.duration is not None and args.from_ >= args.duration):
        raise FflightError(f"--from {args.from_:g}: outside the run")
    seeds = args.seeds or (load_scenario(args.scenario, args.config_dir).seed,)
    sweep = Sweep(args.scenario, seeds, tuple(args.set or ()), tuple(args.grid or ()), args.duration, args.from_,
                  args.bag)
    out = run_sweep(sweep, args.out, args.workers, args.scheduler, args.config_dir, progress=not args.quiet)
    summary = out["summary"]
    where = f"scheduler {args.scheduler}" if args.scheduler else f"{args.workers or os.cpu_count()} workers"
    print(f"{out['cases']} cases ({out['ran']} run now on {where}, {out['kept']} kept): "
          f"{out['ok']} ok, {out['failed']} failed"
          + (f"; {out['cases_per_minute']:.1f} cases per minute" if out["ran"] else ""))
    if args.keys:
        unknown = [k for k in args.keys if k not in summary["keys"]]
        if unknown:
            raise FflightError(f"--keys: '{unknown[0]}' is not a numeric report key (the rows are kept; "
                               f"the keys: {', '.join(summary['keys'])})")
    keys = [k for k in (args.keys or HEADLINE_KEYS) if summary["keys"].get(k, {}).get("n")]
    if keys:
        width = max(20, *map(len, keys))
        print(f"{'key':>{width}s}  {'mean':>9s}  {'std':>9s}  {'min':>9s}  {'p5':>9s}  {'median':>9s}  "
              f"{'p95':>9s}  {'max':>9s}")
        for k in keys:
            st = summary["keys"][k]
            print(f"{k:>{width}s}  " + "  ".join(f"{st[c]:9.4g}" for c in ("mean", "std", "min", "p5", "median", "p95",
                                                                       "max")))
        for group, stats in summary.get("groups", {}).items():
            means = ", ".join(f"{k} {stats[k]['mean']:.4g}" for k in keys if stats.get(k, {}).get("n"))
            print(f"  {group}: {means or 'no case ok'}")
    print(f"wrote {args.out}/cases.csv, summary.json, summary.png")
    return 0


def _bench_compare(args) -> int:
    """`fflight bench ... --compare REV`: the same benchmark here and on REV, alternately."""
    from .compare import bench_compare
    if args.soak:
        raise FflightError("--soak and --compare exclude each other (a soak checks, it does not race)")
    bench_args = ["bench", *(["--duration", repr(args.duration)] if args.duration else []),
                  "--turbulence", args.turbulence, "--seed", str(args.seed),
                  *(["--scenario", args.scenario] if args.scenario else []),
                  *(["--distributed"] if args.distributed else [])]
    if args.config_dir is not None:
        bench_args = ["--config-dir", str(Path(args.config_dir).resolve()), *bench_args]
    result = bench_compare(bench_args, args.compare, args.rounds)      # its progress: a line a run, on stderr
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    rev = result["revision"]
    print(f"this checkout against {rev} ({result['commit'][:12]}), {result['rounds']} rounds each, alternately; "
          "medians, and the ratio this / REV per round:")
    print(f"{'figure':>28s}  {'this':>12s}  {rev[:12]:>12s}  ratio (range)")
    for key, f in result["figures"].items():
        ratio = "" if f["ratio"] is None else f"{f['ratio']:.3f} ({f['ratio_min']:.3f}-{f['ratio_max']:.3f})"
        print(f"{key:>28s}  {f['this']:12.4g}  {f[rev]:12.4g}  {ratio}")
    return 0


def _bench_kills(m, args) -> int:
    """`fflight bench --kills N`: the stop after a killed node, per node (nodes/kills.py)."""
    if args.kills < 1:
        raise FflightError(f"--kills must be at least 1 (got {args.kills})")
    if args.soak or args.distributed or args.sweep or args.breakdown:
        raise FflightError("--kills excludes --soak, --distributed, --sweep and --breakdown (it launches by itself)")
    from .nodes.kills import bench_kills
    result = bench_kills(m, args.scenario or "es_nominal", args.kills, progress=not args.json)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"{result['kills']} kills of {result['scenario']} ({result['rounds']} per node): seconds from the kill "
              "to every process stopped")
        print(f"{'node':>22s}  {'median':>7s}  {'p99':>7s}  {'max':>7s}")
        for name, f in (*result["nodes"].items(), ("all", result["all"])):
            print(f"{name:>22s}  " + ("  ".join(f"{f[k]:7.3f}" for k in ("median_s", "p99_s", "max_s")) if f
                                     else "no stop measured"))
    for reason in result["failed"]:
        print(f"fflight: kill failed: {reason}", file=sys.stderr)
    return 1 if result["failed"] else 0


#: a soak's default length [simulated s]: two hours
SOAK_DURATION_S = 7200.0


def cmd_bench(args) -> int:
    """`fflight bench`: real-time factor of the two aircraft models, or of a whole scenario."""
    from .sim.bench import bench_physics, bench_scenario
    if args.breakdown and (not args.scenario or args.distributed or args.soak or args.sweep):
        raise FflightError("--breakdown times an in-process --scenario (not --distributed, --soak or --sweep)")
    if args.compare is not None:
        return _bench_compare(args)
    m = _models(args)
    if args.kills is not None:
        return _bench_kills(m, args)
    if args.soak:
        if args.distributed:
            raise FflightError("--soak and --distributed exclude each other (a soak is distributed)")
        from .nodes.soak import soak
        result = soak(m, args.scenario or "es_light", args.duration or SOAK_DURATION_S, progress=not args.json)
        _print(result, args.json, width=32, decimals=2)
        if not result["passed"]:
            print(f"fflight: soak failed: {result['failed_because']}", file=sys.stderr)
        return 0 if result["passed"] else 1
    args.duration = args.duration or 120.0
    if args.sweep:
        from .sim.bench import bench_sweep
        result = bench_sweep(args.scenario or "es_light", args.duration, args.cases, args.config_dir,
                             progress=not args.json)
        _print(result, args.json, width=28, decimals=2)
        return 0
    if args.distributed:
        from .nodes.bench import bench_distributed
        result = bench_distributed(m, args.scenario or "es_nominal", args.duration, progress=not args.json)
    elif args.scenario:
        scen = m.config.scenario(args.scenario)
        if args.breakdown:
            from .sim.bench import bench_breakdown
            result = bench_breakdown(m, scen, args.duration)
        else:
            result = bench_scenario(m, scen, args.duration)
    else:
        result = bench_physics(m, args.duration, args.turbulence, seed=args.seed)
    _print(result, args.json, width=24, decimals=2)
    return 0


#: the Foxglove app's default WebSocket port (`--foxglove` without one)
DEFAULT_FOXGLOVE_PORT = 8765


def _port(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a port number") from None
    if not 1 <= v <= 65535:
        raise argparse.ArgumentTypeError(f"a port is 1-65535, found {text}")
    return v


def _positive(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not (v > 0 and math.isfinite(v)):
        raise argparse.ArgumentTypeError(f"must be positive, found {text}")
    return v


def _finite(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be finite, found {text}")
    return v


def _nonnegative(text):
    v = _finite(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be zero or positive, found {text}")
    return v


#: `fflight topic` and `fflight param`: which launch to look at when several run
LAUNCH_HELP = ("the launch of this launcher pid (its first line names it); default: ROS_DOMAIN_ID, "
               "else the newest launch running here")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    p = _Parser(prog="fflight", description=__doc__.splitlines()[0])
    p.add_argument("--config-dir", type=Path, default=None,
                   help="folder of the YAML configuration (default: the package's config/)")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    t = sub.add_parser("trim", help="trim the isolated aircraft (Table 4.1) or the follower in the wake")
    t.add_argument("--condition", default="1", help="Table 4.1 condition 1-4 (isolated)")
    t.add_argument("--eta", type=_finite, help="follower lateral separation [b] (starboard +)")
    t.add_argument("--zeta", type=_finite, help="follower vertical separation [b] (below +)")
    t.add_argument("--mode", default="aileron", help="follower: aileron | rudder | thrust carry the wake roll")
    t.add_argument("--fix", action="append", metavar="NAME=VALUE",
                   help="fix a trim quantity instead (e.g. beta_deg=1.5, delta_T_kN=31); repeatable")
    t.add_argument("--allocate", action="store_true",
                   help="follower: the least-thrust trim, the wake's roll over aileron, sideslip and differential "
                        "thrust within config/design.yaml's allocation limits")
    t.add_argument("--json", action="store_true")
    t.set_defaults(func=cmd_trim)

    w = sub.add_parser("wake", help="wake coefficient increments on the follower (Eq. 3.17)")
    w.add_argument("--eta", type=_finite, required=True)
    w.add_argument("--zeta", type=_finite, required=True)
    w.add_argument("--json", action="store_true")
    w.set_defaults(func=cmd_wake)

    li = sub.add_parser("linearize", help="linear models about a trim, eigenvalues by mode")
    li.add_argument("--eta", type=_finite)
    li.add_argument("--zeta", type=_finite)
    li.add_argument("--mode", default="aileron", help="follower trim mode (see trim)")
    li.add_argument("--json", action="store_true")
    li.set_defaults(func=cmd_linearize)

    wm = sub.add_parser("wake-map", help="PNG of the wake increments over eta, zeta (Figs. 3.10-3.11)")
    wm.add_argument("--out", type=Path, default=Path("wake_map.png"))
    wm.add_argument("--points", type=int, default=111, help="grid points per axis")
    wm.set_defaults(func=cmd_wake_map)

    tm = sub.add_parser("trim-map", help="PNG of the follower's trim thrust saving over eta, zeta (Fig. 4.3)")
    tm.add_argument("--out", type=Path, default=Path("trim_map.png"))
    tm.add_argument("--points", type=int, default=23, help="grid points per axis")
    tm.add_argument("--mode", default="aileron")
    tm.add_argument("--quiet", action="store_true", help="no progress bar")
    tm.set_defaults(func=cmd_trim_map)

    d = sub.add_parser("design", help="derive the controller gains from the specs (config/design.yaml)")
    d.add_argument("--out", type=Path, default=None, help="gains file (default: config/gains.yaml)")
    d.add_argument("--check-s", type=_nonnegative, default=300.0,
                   help="fly conventional_moderate and conventional_severe this long before writing [s]; 0: no check")
    d.set_defaults(func=cmd_design)

    r = sub.add_parser("run", help="run a scenario (config/scenarios/NAME.yaml or a path) and record it")
    r.add_argument("scenario")
    r.add_argument("--in-process", action="store_true", help="all components in this process")
    r.add_argument("--duration", type=_positive, help="simulated seconds (default: the scenario's)")
    r.add_argument("--seed", type=int, help="turbulence seed (default: the scenario's)")
    r.add_argument("--bag", type=Path, help=BAG_HELP)
    r.add_argument("--topics", nargs="+", metavar="TOPIC",
                   help="record only these topics and /clock (default: every topic; the report needs "
                        "/leader/state /follower/state /follower/separation /follower/command)")
    r.add_argument("--params-file", type=Path, metavar="FILE",
                   help="a ROS params file: each node's section sets its component's parameters")
    r.add_argument("--set", action="append", type=_assignment, metavar="KEY=VALUE",
                   help="change a scenario key (dotted: initial.eta_b=1.2, extremum_seeking.period_s=40)")
    r.add_argument("--json", action="store_true")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.set_defaults(func=cmd_run)

    sw = sub.add_parser("sweep", help="run a scenario over seeds and settings on Dask; a table of the reports")
    sw.add_argument("scenario")
    sw.add_argument("--seeds", type=_seeds, help="turbulence seeds: 1-50 or 1,4,7-9 (default: the scenario's)")
    sw.add_argument("--set", action="append", type=_assignment, metavar="KEY=VALUE",
                    help="a scenario key for every case (dotted: initial.eta_b=1.2)")
    sw.add_argument("--grid", action="append", type=_grid, metavar="KEY=START:STOP:STEP",
                    help="a scenario key over values (STOP included, or V1,V2,...); several: their product")
    sw.add_argument("--duration", type=_positive, help="simulated seconds of each case (default: the scenario's)")
    sw.add_argument("--from", dest="from_", type=_finite, default=0.0, help="each report's window start [s]")
    sw.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
    sw.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler, e.g. tcp://host:8786")
    sw.add_argument("--bag", action="store_true", help="keep each case's MCAP under OUT/bags")
    sw.add_argument("--keys", type=lambda t: [k.strip() for k in t.split(",") if k.strip()], metavar="K1,K2",
                    help="the report keys of the printed table (default: the savings, eta_min_b, ES convergence)")
    sw.add_argument("--out", type=Path, required=True, help="folder of the tables (a re-run resumes)")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    sw.set_defaults(func=cmd_sweep)

    la = sub.add_parser("launch", help="run a scenario distributed: every node its own process, recorded")
    la.add_argument("scenario", nargs="?", default="es_nominal", help="default: es_nominal")
    la.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep")
    la.add_argument("--duration", type=_positive, help="simulated seconds (default: the scenario's)")
    la.add_argument("--seed", type=int, help="turbulence seed (default: the scenario's)")
    la.add_argument("--bag", type=Path, help=BAG_HELP)
    la.add_argument("--composed", action="store_true", help="all nodes in one process (one executor)")
    la.add_argument("--foxglove", type=_port, nargs="?", const=DEFAULT_FOXGLOVE_PORT, metavar="PORT",
                    help=f"serve every topic live to Foxglove on ws://127.0.0.1:PORT (default {DEFAULT_FOXGLOVE_PORT})")
    la.add_argument("--nodes", help="start only these nodes here (comma-separated); the others run on another "
                    "host on the same ROS_DOMAIN_ID (docs/distributed.md, Across machines)")
    la.add_argument("--namespace", default="", metavar="NAME",
                    help="every node and topic under /NAME: several runs share one ROS domain")
    la.add_argument("--params-file", type=Path, metavar="FILE",
                    help="a ROS params file handed to every node (its section, /**, its namespace's)")
    la.add_argument("--json", action="store_true")
    la.add_argument("--quiet", action="store_true", help="no progress bar")
    la.set_defaults(func=cmd_launch)

    rl = sub.add_parser("replay", help="republish a recording on its topics and /clock")
    rl.add_argument("bag", type=Path, help="a recording: an MCAP file or a rosbag2 bag folder")
    pace = rl.add_mutually_exclusive_group()
    pace.add_argument("--rate", type=_positive, help="sim seconds per wall second (default 1)")
    pace.add_argument("--fast", action="store_true", help="as fast as the subscribers take it")
    rl.add_argument("--loop", action="store_true", help="start again at the end (until Ctrl-C)")
    rl.add_argument("--wait-subscribers", type=int, default=0, metavar="N",
                    help="wait (up to 10 s) until every topic has N subscribers")
    rl.add_argument("--foxglove", type=_port, nargs="?", const=DEFAULT_FOXGLOVE_PORT, metavar="PORT",
                    help=f"serve the replayed topics to Foxglove on ws://127.0.0.1:PORT "
                         f"(default {DEFAULT_FOXGLOVE_PORT})")
    rl.set_defaults(func=cmd_replay)

    tp = sub.add_parser("topic", help="inspect a live graph: list, echo TOPIC, hz TOPIC")
    tp.add_argument("action", choices=("list", "echo", "hz"))
    tp.add_argument("topic", nargs="?")
    tp.add_argument("--wait", type=_positive, default=5.0,
                    help="discovery: list waits this long [s]; echo and hz wait at most this long for the topic")
    tp.add_argument("--count", type=int, default=0, help="echo: stop after N messages")
    tp.add_argument("--duration", type=_positive, default=None, help="hz: stop after S seconds")
    tp.add_argument("--launch", type=int, metavar="PID", help=LAUNCH_HELP)
    tp.set_defaults(func=cmd_topic)

    pa = sub.add_parser("param", help="a running node's parameters: list NODE, get NODE NAME..., dump NODE")
    pa.add_argument("action", choices=("list", "get", "dump"))
    pa.add_argument("node", help="node name, e.g. es_supervisor or /f2/es_supervisor")
    pa.add_argument("names", nargs="*", help="get: the parameters")
    pa.add_argument("--wait", type=_positive, default=5.0, help="wait at most this long [s] for the node")
    pa.add_argument("--launch", type=int, metavar="PID", help=LAUNCH_HELP)
    pa.set_defaults(func=cmd_param)

    rp = sub.add_parser("report", help="summarise a recorded run")
    rp.add_argument("run", type=Path, help="a recording: an MCAP file or a rosbag2 bag folder")
    rp.add_argument("--from", dest="from_", type=_finite, default=0.0, help="window start [s]")
    rp.add_argument("--to", type=_finite, default=None, help="window end [s]")
    rp.add_argument("--json", action="store_true")
    rp.add_argument("--plots", type=Path, help="folder for the PNG figures")
    rp.add_argument("--table", choices=("5.2", "6.1", "6.2"),
                    help="the thesis' turbulence table's entries beside the run's, with their ratio")
    rp.set_defaults(func=cmd_report)

    b = sub.add_parser("bench", help="benchmark: simulated seconds per wall second of both aircraft")
    b.add_argument("--duration", type=_positive, help="simulated seconds (default 120; a soak 7200)")
    b.add_argument("--turbulence", default="light", help="aircraft-only bench: turbulence level")
    b.add_argument("--scenario", help="bench a whole scenario in-process (all controllers), e.g. hold_light")
    b.add_argument("--distributed", action="store_true",
                   help="the scenario (default es_nominal) in-process, one process per node, and composed")
    b.add_argument("--soak", action="store_true",
                   help="the scenario (default es_light) distributed in lockstep for hours: lost or reordered "
                        "messages, node memory growth (exit 1 if any)")
    b.add_argument("--kills", type=int, metavar="N",
                   help="kill every node of the scenario (default es_nominal) N times mid-run: seconds from the "
                        "kill to everything stopped, median, p99 and max per node (exit 1 if a stop failed)")
    b.add_argument("--breakdown", action="store_true",
                   help="with --scenario: microseconds per tick of each component, in-process")
    b.add_argument("--sweep", action="store_true",
                   help="cases per minute of `fflight sweep` (seeds 1..--cases) on 1 and on 2 workers")
    b.add_argument("--cases", type=int, default=8, help="with --sweep: cases per sweep")
    b.add_argument("--compare", metavar="REV",
                   help="run the same benchmark on git revision REV too, alternately, and print the ratios")
    b.add_argument("--rounds", type=int, default=4, help="with --compare: runs of each revision")
    b.add_argument("--seed", type=int, default=1)
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=cmd_bench)
    return p


def main(argv=None) -> int:
    """Entry point; returns the exit status (2 for bad input)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if getattr(args, "points", 10) < 5 or getattr(args, "points", 10) > 1001:
            raise FflightError(f"--points must be between 5 and 1001, found {args.points}")
        return args.func(args)
    except RecordingFailed as exc:      # the run failed (its disk full), not its input
        print(f"fflight: run failed: {exc}", file=sys.stderr)
        return 1
    except FflightError as exc:
        print(f"fflight: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return _interrupted()
    except BrokenPipeError:     # `fflight report ... | head`: the reader left; say nothing more
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


def _interrupted() -> int:
    """Ctrl-C: one line, and the shell's status for SIGINT."""
    print("fflight: interrupted", file=sys.stderr)
    return 130


if __name__ == "__main__":
    sys.exit(main())
