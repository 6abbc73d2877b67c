"""Record several scenarios in-process at once (one process each, two at a time on two cores)."""
from concurrent.futures import ProcessPoolExecutor
from functools import cache
from pathlib import Path


def count(topic: str, ticks: int) -> int:
    """Messages a recording of ``ticks`` ticks from tick 0 holds on ``topic`` (the viewers' topics: every
    tenth tick; the static transforms: once)."""
    from fflight_ros.nodes.graph import TICK_TOPICS
    from fflight_ros.sim.standard import TF_STATIC_TOPIC, VIEWER_EVERY_TICKS
    if topic == TF_STATIC_TOPIC:
        return 1
    return ticks if topic in TICK_TOPICS else -(-ticks // VIEWER_EVERY_TICKS)


def record(name: str, path: str, changes: dict | None = None, models=None, config=None, topics=None,
           namespace: str = ""):
    """Run scenario ``name`` (a name or a YAML path; with dataclass ``changes``) in-process into ``path``
    with ``models`` (default: those of the ``config`` folder, or of the shipped config), recording
    ``topics`` (default: every one), frame ids as a launch in ROS ``namespace`` writes them; (path, run
    stats)."""
    import dataclasses

    from fflight_ros.sim.recorder import McapRecorder
    from fflight_ros.sim.runner import run
    from fflight_ros.sim.scenario import load_scenario
    from fflight_ros.sim.setup import Models
    scen = dataclasses.replace(load_scenario(name), **(changes or {}))
    with McapRecorder(path) as rec:
        stats = run(models or Models(config), scen, rec, progress=False, topics=topics, namespace=namespace)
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


#: E1's box: where every ES run must stop, around the optimum on the no-fly boundary (the still-air
#: E1 of the thesis, Figs. 7.11-7.14, L2375-L2421, with the margins of docs/extremum-seeking.md S9): eta [b] ...
E1_BOX_ETA_B = (0.98, 1.15)
#: ... and |zeta| [b]
E1_BOX_ZETA_B = 0.15


def assert_in_e1_box(rep: dict) -> None:
    """The report's final separation (``final_eta_b``, ``final_zeta_b``) lies in E1's box."""
    eta, zeta = rep["final_eta_b"], rep["final_zeta_b"]
    assert E1_BOX_ETA_B[0] <= eta <= E1_BOX_ETA_B[1] and abs(zeta) <= E1_BOX_ZETA_B, (eta, zeta)


@cache
def _models():
    from fflight_ros.sim.setup import Models
    return Models()


def allocated_trim_saving(eta: float, zeta: float) -> float:
    """Thrust saving [%] of the least-thrust trim at (eta, zeta) [b] from the wake (control/design.allocate,
    the split the ES runs' complementary filter realises): a model value, computed where the follower flew."""
    from fflight_ros.control.design import allocate
    m = _models()
    return 100.0 * (1.0 - allocate(m, eta, zeta).T_h / m.leader_trim.T_h)


#: the flown saving may exceed the trim's at the final separation by this much [points]: the window's
#: separations scatter about the final minute's mean (the turbulence, the hold's settling), and the
#: saving is convex around the optimum only to first order
TRIM_SAVING_TOLERANCE_PCT = 0.2


def assert_saving_at_most_the_trim(rep: dict, wake_zeta_b: float = 0.0) -> None:
    """The flown saving after convergence does not beat the least-thrust trim at the final separation
    from the wake (``wake_zeta_b``: how far the wake has moved down [b], es_wake_shift's 0.2)."""
    bound = allocated_trim_saving(rep["final_eta_b"], rep["final_zeta_b"] - wake_zeta_b) + TRIM_SAVING_TOLERANCE_PCT
    assert rep["es_thrust_saving_pct"] <= bound, (rep["es_thrust_saving_pct"], bound)
