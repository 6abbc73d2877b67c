"""`fflight bench --distributed`: one scenario in-process, one process per node, and composed, on this machine."""
from __future__ import annotations

import dataclasses
import os
import tempfile
from pathlib import Path

from ..sim.bench import bench_scenario
from ..sim.components import RunSetup
from ..sim.scenario import scenario_path
from .launch import Launch

__all__ = ["bench_distributed", "bench_scenario_file"]


def bench_distributed(models, scenario_ref: str, duration_s: float, progress: bool = False) -> dict:
    """Real-time factors (sim s per wall s, start-up excluded) of the scenario ``scenario_ref`` (a name
    or a path) run for ``duration_s``: in-process (bare and recording), distributed in lockstep (one
    process per node, recording) and composed (every node in one process, one events executor,
    recording), with their ratios."""
    source = scenario_path(scenario_ref, models.dir)
    scen = dataclasses.replace(models.config.scenario(str(source)), warmup_s=0.0, duration_s=duration_s)
    inproc = bench_scenario(models, scen, duration_s)
    s = RunSetup(models, scen)
    out = {"sim_seconds": duration_s, "exchange_rate_hz": models.integration.exchange_rate_hz,
           "in_process_rtf": inproc["real_time_factor"],
           "in_process_recording_rtf": inproc["real_time_factor_recording"]}
    scenario_file = bench_scenario_file(source, scen)
    try:
        for label, composed in (("distributed", False), ("composed", True)):
            fd, bag = tempfile.mkstemp(suffix=".mcap")
            os.close(fd)
            try:
                stats = Launch(scenario_file, Path(bag), composed=composed, config_dir=models.dir.resolve(),
                               progress=progress, total_ticks=s.run_ticks, dt=s.dt, label=label).run()
            finally:
                os.unlink(bag)
            if stats["error"] or stats["stopped"]:
                raise RuntimeError(f"{label} run failed: {stats['error'] or stats['stopped']}")
            out[f"{label}_rtf"] = stats["real_time_factor"]
            out[f"{label}_ticks_per_s"] = stats["real_time_factor"] * models.integration.exchange_rate_hz
            out[f"{label}_startup_s"] = stats["wall_s"] - stats["run_wall_s"]
    finally:
        os.unlink(scenario_file)
    out["distributed_vs_in_process"] = out["distributed_rtf"] / out["in_process_recording_rtf"]
    out["composed_vs_in_process"] = out["composed_rtf"] / out["in_process_recording_rtf"]
    out["distributed_vs_composed"] = out["distributed_rtf"] / out["composed_rtf"]
    return out


def bench_scenario_file(source: Path, scen) -> str:
    """The scenario file ``source`` with the bench's duration, as a YAML file the nodes can load."""
    import yaml

    data = yaml.safe_load(source.read_text())
    data["duration_s"] = scen.duration_s
    data["warmup_s"] = 0.0
    fd, path = tempfile.mkstemp(suffix=".yaml", prefix=f"{scen.name}-bench-")
    with os.fdopen(fd, "w") as fh:
        yaml.safe_dump(data, fh)
    return path
