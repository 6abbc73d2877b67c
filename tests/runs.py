"""Record several scenarios in-process at once (one process each, two at a time on two cores)."""
from concurrent.futures import ProcessPoolExecutor
from functools import cache
from pathlib import Path


def count(topic: str, ticks: int) -> int:
    """Messages a recording of ``ticks`` ticks from tick 0 holds on ``topic`` (the markers: every tenth tick)."""
    from fflight_ros.nodes.graph import TICK_TOPICS
    from fflight_ros.sim.standard import VIEWER_EVERY_TICKS
    return ticks if topic in TICK_TOPICS else -(-ticks // VIEWER_EVERY_TICKS)


def record(name: str, path: str, changes: dict | None = None, models=None, config=None, topics=None):
    """Run scenario ``name`` (a name or a YAML path; with dataclass ``changes``) in-process into ``path``
    with ``models`` (default: those of the ``config`` folder, or of the shipped config), recording
    ``topics`` (default: every one); (path, run stats)."""
    import dataclasses

    from fflight_ros.sim.recorder import McapRecorder
    from fflight_ros.sim.runner import run
    from fflight_ros.sim.scenario import load_scenario
    from fflight_ros.sim.setup import Models
    scen = dataclasses.replace(load_scenario(name), **(changes or {}))
    with McapRecorder(path) as rec:
        stats = run(models or Models(config), scen, rec, progress=False, topics=topics)
    return Path(path), stats


def record_all(names, directory: Path, workers: int = 2, topics=None) -> dict:
    """{key: (path, stats)}: ``names`` are scenario names (each its own key), or a mapping
    {key: (name, changes)} or {key: (name, changes, config folder)} for variants of a scenario;
    recorded under ``directory`` as KEY.mcap, each with ``topics`` (default: every one)."""
    jobs = names if isinstance(names, dict) else {n: (n, None) for n in names}
    with ProcessPoolExecutor(workers) as pool:
        futures = {k: pool.submit(record, job[0], str(directory / f"{k}.mcap"), job[1], None,
                                  job[2] if len(job) > 2 else None, topics)
                   for k, job in jobs.items()}
        return {k: f.result() for k, f in futures.items()}


@cache
def summary(path, t_from: float = 0.0, t_to: float = float("inf")) -> dict:
    """sim.report.summarize, once per recording and window (several tests read the same run)."""
    from fflight_ros.sim.report import summarize
    return summarize(path, t_from, t_to)
