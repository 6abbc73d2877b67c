"""Where a recorded in-process tick goes: microseconds per tick of the simulation's tick, the
encoding, the writer and the every-tenth-tick Odometry and markers, inside one recorded run.

    .venv/bin/python scripts/recording_cost.py [SCENARIO] [DURATION_S] [--inline-zstd]

A timer wraps each part of sim/runner.run (the wrappers add about 0.1 us each); an untimed
simulated second first loads the compiled kernels. ``--inline-zstd`` compresses each chunk on the
interpreter's thread instead of the writer's own, to show what the thread saves and costs.
"""
import argparse
import dataclasses
import os
import sys
import tempfile
import time
from concurrent.futures import Future
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fflight_ros.sim import mcap_writer, runner  # noqa: E402
from fflight_ros.sim.recorder import McapRecorder  # noqa: E402
from fflight_ros.sim.setup import Models  # noqa: E402

totals: dict = {}


def timed(name: str, fn):
    """``fn`` adding its seconds to ``totals[name]``."""
    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            totals[name] = totals.get(name, 0.0) + time.perf_counter() - t0
    return wrapper


class _Inline:
    """An executor that runs the compression at once, on the caller's thread."""

    def submit(self, fn, *args):
        done = Future()
        done.set_result(fn(*args))
        return done

    def shutdown(self):
        pass


def main() -> None:
    """Run the recorded scenario with the parts timed; print microseconds per tick."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="?", default="hold_light")
    p.add_argument("duration_s", nargs="?", type=float, default=300.0)
    p.add_argument("--inline-zstd", action="store_true")
    a = p.parse_args()
    models = Models()
    scenario = models.config.scenario(a.scenario)
    runner.run(models, dataclasses.replace(scenario, warmup_s=0.0, duration_s=1.0), None, progress=False)
    runner.Formation.tick = timed("tick", runner.Formation.tick)
    runner.TickEncoder.__call__ = timed("encode", runner.TickEncoder.__call__)
    runner.tick_messages = timed("odometry", runner.tick_messages)
    runner.MarkerView.step = timed("markers", runner.MarkerView.step)
    McapRecorder.write_many = timed("writer, a tick", McapRecorder.write_many)
    McapRecorder.write = timed("writer, alone", McapRecorder.write)
    if a.inline_zstd:
        init = mcap_writer.ChunkWriter.__init__

        def inline_init(self, *args, **kwargs):
            init(self, *args, **kwargs)
            self._pool = _Inline()
        mcap_writer.ChunkWriter.__init__ = inline_init
    fd, path = tempfile.mkstemp(suffix=".mcap")
    os.close(fd)
    try:
        with McapRecorder(path) as rec:
            out = runner.run(models, dataclasses.replace(scenario, warmup_s=0.0, duration_s=a.duration_s), rec,
                             progress=False)
    finally:
        os.unlink(path)
    n = out["ticks"]
    for name, seconds in totals.items():
        print(f"{name:>16s}  {1e6 * seconds / n:6.2f} us")
    print(f"{'whole tick':>16s}  {1e6 * out['wall_s'] / n:6.2f} us")


if __name__ == "__main__":
    main()
