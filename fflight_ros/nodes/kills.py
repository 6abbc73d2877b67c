"""`fflight bench --kills N`: how long a launch takes to stop everything after one of its nodes is killed.

Each round launches the scenario distributed in lockstep (one process per node, recording), waits
until the run has flown KILL_AFTER_TICKS ticks, SIGKILLs one node, and times from the kill to the
launcher's return, by which every child has ended (docs/faults.md, "Crashes"). Every node is killed
N times, the nodes in turn. A round counts only if the launcher named the killed node and left no
child alive; the figures per node and over all are the median, the 99th percentile and the maximum.
"""
from __future__ import annotations

import dataclasses
import os
import signal
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from ..sim.components import RunSetup
from ..sim.scenario import scenario_path
from .bench import bench_scenario_file
from .graph import NODES
from .launch import Launch

__all__ = ["bench_kills", "KILL_AFTER_TICKS"]

#: the kill comes once the run has flown this many ticks (10 s of simulated flight at 50 Hz)
KILL_AFTER_TICKS = 500
#: a round whose run has not reached KILL_AFTER_TICKS after this long [s] is a failure
START_WAIT_S = 120.0


def _kill_when_flying(launch: Launch, name: str, out: dict) -> None:
    """In a thread beside ``launch.run()``: SIGKILL node ``name`` once the run is past KILL_AFTER_TICKS;
    ``out['t_kill']`` the monotonic time of the kill."""
    deadline = time.monotonic() + START_WAIT_S
    while time.monotonic() < deadline:
        child = launch.children.get(name)
        if child is not None and launch.tick >= KILL_AFTER_TICKS:
            os.kill(child.pid, signal.SIGKILL)
            out["t_kill"] = time.monotonic()
            return
        if launch.error or launch.done is not None:
            return
        time.sleep(0.01)


def _figures(times: list[float]) -> dict:
    return {"median_s": statistics.median(times), "p99_s": float(np.percentile(times, 99)), "max_s": max(times)}


def bench_kills(models, scenario_ref: str, rounds: int, progress: bool = True) -> dict:
    """Kill every node ``rounds`` times (module docstring); {'scenario', 'rounds', 'kills', 'nodes': {node:
    figures or None}, 'all': figures or None, 'failed': [reasons]}. Figures are seconds from the kill to
    the launcher's return."""
    source = scenario_path(scenario_ref, models.dir)
    scen = dataclasses.replace(models.config.scenario(str(source)), warmup_s=0.0)
    s = RunSetup(models, scen)
    scenario_file = bench_scenario_file(source, scen)
    times: dict[str, list[float]] = {name: [] for name in NODES}
    failed = []
    try:
        for r in range(rounds):
            for name in NODES:
                fd, bag = tempfile.mkstemp(suffix=".mcap", prefix=f"kill-{name}-")
                os.close(fd)
                launch = Launch(scenario_file, Path(bag), config_dir=models.dir.resolve(), progress=False,
                                total_ticks=s.run_ticks, dt=s.dt, label=f"kill {name}")
                out: dict = {}
                killer = threading.Thread(target=_kill_when_flying, args=(launch, name, out), daemon=True)
                killer.start()
                try:
                    stats = launch.run()
                    t_end = time.monotonic()
                finally:
                    killer.join()
                    os.unlink(bag)
                alive = [n for n, p in launch.children.items() if p.poll() is None]
                took = None
                if "t_kill" not in out:
                    failed.append(f"round {r + 1}, {name}: not killed ({stats['error'] or 'the run ended first'})")
                elif f"node '{name}' exited with status -9" not in stats["error"] or alive:
                    failed.append(f"round {r + 1}, {name}: {stats['error'] or 'no error'}; alive: {alive}")
                else:
                    took = t_end - out["t_kill"]
                    times[name].append(took)
                if progress:
                    shown = "failed" if took is None else f"{took:.3f} s"
                    print(f"round {r + 1}/{rounds} {name}: {shown}", file=sys.stderr, flush=True)
    finally:
        os.unlink(scenario_file)
    result = {"scenario": scen.name, "rounds": rounds, "kills": sum(len(t) for t in times.values()),
              "nodes": {name: _figures(t) if t else None for name, t in times.items()}}
    every = [x for t in times.values() for x in t]
    result["all"] = _figures(every) if every else None
    result["failed"] = failed
    return result
