"""Sweeps: one scenario over seeds and settings, each case an in-process run, on a Dask cluster.

A case is a turbulence seed and a set of scenario settings (dotted keys of the scenario file,
sim/scenario.load_scenario's overrides): the fixed ``settings`` of every case and one point of
the ``grid`` (the product of each grid key's values). Its row is the report of its run
(sim/report.summarize from ``from_s``), exactly what `fflight run` of that scenario, seed and
settings, then `fflight report --from`, print. A case that stops (loss of control, lost
formation) is a row with status ``failed`` and the reason; one whose run raised is ``error``.

The cases run on dask.distributed: a LocalCluster of worker processes on this machine, or an
existing scheduler's workers. Each finished row is kept in the output folder at once, so a second
sweep into the same folder runs only the cases it does not hold yet.
"""
from __future__ import annotations

import csv
import dataclasses
import itertools
import json
import math
import os
import re
import tempfile
import time
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from ..config import FflightError
from .scenario import OWN_OPTIONS

__all__ = ["Sweep", "Case", "run_case", "SweepStore", "statistics", "run_sweep", "HEADLINE_KEYS"]

#: the report keys whose distributions summary.png draws (those present in the sweep's rows)
HEADLINE_KEYS = ("thrust_saving_pct", "fuel_saving_pct", "eta_min_b", "es_converged_at_s")
#: the columns of a row before its report's keys
CASE_COLUMNS = ("case", "seed", "status", "reason")
_PERCENTILES = (("p5", 5.0), ("median", 50.0), ("p95", 95.0))


@dataclass(frozen=True)
class Case:
    """One run of a sweep: turbulence ``seed`` and {dotted scenario key: value} ``settings``
    (the sweep's fixed settings, then its grid point ``point``)."""

    seed: int
    settings: tuple[tuple[str, object], ...]
    point: tuple[tuple[str, object], ...] = ()

    @property
    def id(self) -> str:
        """A file-name-safe name that tells the case's seed and grid point."""
        text = f"seed{self.seed}" + "".join(f"_{k}={_text(v)}" for k, v in self.point)
        return re.sub(r"[^A-Za-z0-9._=+-]", "_", text)

    @property
    def group(self) -> str:
        """The grid point as ``key=value,...`` ("" without a grid): the summary's group."""
        return ",".join(f"{k}={_text(v)}" for k, v in self.point)

    def spec(self) -> dict:
        """The case as JSON (kept with its row: a resumed sweep matches on it)."""
        return {"seed": self.seed, "settings": [[k, v] for k, v in self.settings]}


def _text(value) -> str:
    return repr(value) if isinstance(value, float) else str(value)


@dataclass(frozen=True)
class Sweep:
    """What `fflight sweep` runs: ``scenario`` (a name or path) for every seed and grid point.

    ``settings`` apply to every case, ``grid`` is (key, values) per key; ``duration_s`` None keeps
    the scenario's; the report of each run covers ``from_s`` on; ``bag`` keeps each case's MCAP.
    """

    scenario: str
    seeds: tuple[int, ...]
    settings: tuple[tuple[str, object], ...] = ()
    grid: tuple[tuple[str, tuple], ...] = ()
    duration_s: float | None = None
    from_s: float = 0.0
    bag: bool = False

    def cases(self) -> list[Case]:
        """Every case: the seeds outermost, then the grid points in the order of the keys."""
        keys = [k for k, _ in self.grid]
        points = [tuple(zip(keys, values)) for values in itertools.product(*(v for _, v in self.grid))]
        return [Case(seed, (*self.settings, *point), point) for seed in self.seeds for point in points]

    def definition(self) -> dict:
        """What a folder's rows depend on besides the case (a resumed sweep must match it)."""
        return {"scenario": self.scenario, "duration_s": self.duration_s, "from_s": self.from_s,
                "settings": [[k, v] for k, v in self.settings]}

    def check(self, directory: Path | None = None) -> None:
        """Every case's scenario loads and validates (before anything runs or is written).

        Raises FflightError naming the setting and the problem.
        """
        from .components import RunSetup
        from .setup import Models
        for key, _ in (*self.settings, *self.grid):
            if key in OWN_OPTIONS:
                raise FflightError(f"'{key}' has an option of its own: {OWN_OPTIONS[key]}")
        if not self.seeds:
            raise FflightError("no seeds")
        for key, values in self.grid:
            if not values:
                raise FflightError(f"--grid {key}: no values")
        models = Models(directory)
        for key, value in self.settings:
            _load(models.config, self.scenario, ((key, value),), f"--set {key}={_text(value)}")
        for key, values in self.grid:
            for value in values:
                _load(models.config, self.scenario, ((key, value),), f"--grid {key}: value {_text(value)}")
        cases = self.cases()
        for case in cases[:len(cases) // len(self.seeds)]:   # one seed's cases: the seed changes nothing checked
            scen = _load(models.config, self.scenario, case.settings, f"case {case.id}")
            try:
                RunSetup(models, _with(scen, case.seed, self.duration_s))
            except FflightError as exc:
                raise FflightError(f"case {case.id}: {exc}") from None


def _load(config, scenario: str, settings, label: str):
    try:
        return config.scenario(scenario, dict(settings))
    except FflightError as exc:
        raise FflightError(f"{label}: {exc}") from None


def _with(scen, seed: int, duration_s: float | None):
    scen = dataclasses.replace(scen, seed=seed)
    return scen if duration_s is None else dataclasses.replace(scen, duration_s=duration_s)


@cache
def _models(directory: str | None):
    """The model bundle of a config folder, once per worker process."""
    from .setup import Models
    return Models(None if directory is None else Path(directory))


def run_case(scenario: str, case: Case, duration_s: float | None, from_s: float, bag: str | None = None,
             directory: str | None = None) -> dict:
    """Run one case in-process and return its row (CASE_COLUMNS, then the report's keys).

    ``bag``: the MCAP to keep (otherwise a temporary file with the report's topics only);
    ``directory``: the config folder (None: the shipped one). Runs on a Dask worker.
    """
    from .recorder import McapRecorder
    from .report import REPORT_TOPICS, summarize
    from .runner import run
    row = {"case": case.id, "seed": case.seed, **dict(case.settings), "status": "ok", "reason": ""}
    tmp = None
    try:
        models = _models(directory)
        scen = _with(models.config.scenario(scenario, dict(case.settings)), case.seed, duration_s)
        if bag is None:
            fd, tmp = tempfile.mkstemp(suffix=".mcap")
            os.close(fd)
        path = bag or tmp
        with McapRecorder(path) as rec:
            stats = run(models, scen, rec, progress=False, topics=None if bag else REPORT_TOPICS)
        if stats["stopped"]:
            row.update(status="failed", reason=stats["stopped"])
        try:
            row.update(summarize(path, from_s, aileron=models.airframe.actuators.aileron))
        except FflightError as exc:      # stopped before the window: the reason says why
            if row["status"] == "ok":
                row.update(status="failed", reason=str(exc))
    except Exception as exc:  # noqa: BLE001 - one case's error is its row; the sweep goes on
        row.update(status="error", reason=f"{exc.__class__.__name__}: {exc}")
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
    return row


class SweepStore:
    """A sweep's output folder.

    ``sweep.json`` (the definition), ``cases/<id>.json`` (each finished case: its spec and row),
    ``cases.csv`` (one row per case), ``summary.json`` (:func:`statistics`), ``summary.png``,
    ``bags/<id>.mcap`` with ``bag``.
    """

    def __init__(self, out: Path, sweep: Sweep):
        self.out, self.sweep = Path(out), sweep
        self.rows_dir = self.out / "cases"
        self.bags = self.out / "bags"

    def check(self) -> None:
        """Refuse a folder that is not a sweep's, or holds another sweep (nothing written yet)."""
        if self.out.exists() and not self.out.is_dir():
            raise FflightError(f"--out {self.out}: not a folder")
        meta = self.out / "sweep.json"
        if meta.is_file():
            try:
                held = json.loads(meta.read_text())
            except (OSError, ValueError):
                raise FflightError(f"--out {self.out}: sweep.json is unreadable") from None
            if held != self.sweep.definition():
                raise FflightError(f"--out {self.out} holds another sweep ({held['scenario']}, "
                                   f"settings {held['settings']}): choose another folder")
        elif self.out.is_dir() and any(self.out.iterdir()):
            raise FflightError(f"--out {self.out}: a folder that holds other files")

    def open(self) -> None:
        """Create the folder and write the definition."""
        self.rows_dir.mkdir(parents=True, exist_ok=True)
        if self.sweep.bag:
            self.bags.mkdir(exist_ok=True)
        _write_text(self.out / "sweep.json", json.dumps(self.sweep.definition(), indent=2))

    def done(self, case: Case) -> dict | None:
        """The row kept for ``case`` (None if it has not run, or last ran into an error)."""
        path = self.rows_dir / f"{case.id}.json"
        if not path.is_file():
            return None
        kept = json.loads(path.read_text())
        if kept.get("spec") != case.spec() or kept["row"]["status"] == "error":
            return None
        return kept["row"]

    def save(self, case: Case, row: dict) -> None:
        _write_text(self.rows_dir / f"{case.id}.json", json.dumps({"spec": case.spec(), "row": row}))

    def bag(self, case: Case) -> str | None:
        return str(self.bags / f"{case.id}.mcap") if self.sweep.bag else None

    def write_tables(self, cases: list[Case], rows: dict) -> dict:
        """cases.csv and summary.json of ``rows`` {case id: row}; returns the summary."""
        ordered = [rows[c.id] for c in cases]
        setting_keys = list(dict.fromkeys(k for c in cases for k, _ in c.settings))
        report_keys = list(dict.fromkeys(k for r in ordered for k in r
                                         if k not in CASE_COLUMNS and k not in setting_keys))
        columns = ["case", "seed", *setting_keys, "status", "reason", *report_keys]
        with tempfile.NamedTemporaryFile("w", dir=self.out, suffix=".csv", delete=False, newline="") as f:
            writer = csv.writer(f)
            writer.writerow(columns)
            for r in ordered:
                writer.writerow(["" if r.get(k) is None else r[k] for k in columns])
        os.replace(f.name, self.out / "cases.csv")
        summary = {"scenario": self.sweep.scenario, "cases": len(ordered),
                   "ok": sum(r["status"] == "ok" for r in ordered),
                   "failed": sum(r["status"] != "ok" for r in ordered),
                   "keys": statistics(ordered, report_keys)}
        groups = list(dict.fromkeys(c.group for c in cases if c.group))
        if groups:
            summary["groups"] = {g: statistics([rows[c.id] for c in cases if c.group == g], report_keys)
                                 for g in groups}
        _write_text(self.out / "summary.json", json.dumps(summary, indent=2))
        return summary


def _write_text(path: Path, text: str) -> None:
    """Write atomically: a reader sees the old file or the new one, never half of it."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def statistics(rows: list[dict], keys) -> dict:
    """Per numeric report key, over the rows with status ok: mean, std, min, p5, median, p95, max,
    n (values), and failed (rows not ok). Booleans count as 0 / 1; None values are left out."""
    ok = [r for r in rows if r["status"] == "ok"]
    failed = len(rows) - len(ok)
    out = {}
    for key in keys:
        values = [r.get(key) for r in ok]
        if any(isinstance(v, str) for v in values):
            continue
        x = np.array([float(v) for v in values if v is not None and math.isfinite(float(v))])
        stats = {"n": int(x.size), "failed": failed}
        if x.size:
            stats.update(mean=float(x.mean()), std=float(x.std(ddof=1)) if x.size > 1 else 0.0,
                         min=float(x.min()),
                         **{name: float(np.percentile(x, q)) for name, q in _PERCENTILES}, max=float(x.max()))
        out[key] = stats
    return out


def run_sweep(sweep: Sweep, out: Path, workers: int | None = None, scheduler: str | None = None,
              directory: Path | None = None, progress: bool = True) -> dict:
    """Check ``sweep``, then run the cases ``out`` does not hold yet on Dask and write the tables.

    ``workers``: LocalCluster worker processes (default: one per core); ``scheduler``: the
    address of a running scheduler instead. Returns {'cases', 'ran', 'kept', 'ok', 'failed',
    'wall_s', 'cases_per_minute', 'summary'}; wall_s from the first case submitted to the last row
    (the cluster's start-up left out).
    """
    store = SweepStore(out, sweep)
    store.check()
    sweep.check(directory)
    cases = sweep.cases()
    rows = {}
    for case in cases:
        kept = store.done(case) if (store.out / "sweep.json").is_file() else None
        if kept is not None:
            rows[case.id] = kept
    todo = [c for c in cases if c.id not in rows]
    store.open()
    wall = 0.0
    if todo:
        ran, wall = _run_on_dask(sweep, store, todo, workers, scheduler, directory, progress)
        rows.update(ran)
    summary = store.write_tables(cases, rows)
    if "summary.png" not in os.listdir(store.out) or todo:
        from ..plots import sweep_figure
        fig = sweep_figure(summary, [rows[c.id] for c in cases], [c.group for c in cases], HEADLINE_KEYS)
        if fig is not None:
            fig.savefig(store.out / "summary.png.tmp", dpi=100, format="png")
            os.replace(store.out / "summary.png.tmp", store.out / "summary.png")
    return {"cases": len(cases), "ran": len(todo), "kept": len(cases) - len(todo), "ok": summary["ok"],
            "failed": summary["failed"], "wall_s": wall,
            "cases_per_minute": len(todo) / wall * 60.0 if todo and wall > 0 else 0.0, "summary": summary}


def _run_on_dask(sweep: Sweep, store: SweepStore, todo: list[Case], workers, scheduler, directory,
                 progress: bool) -> tuple[dict, float]:
    """Submit ``todo`` and keep each row as it arrives; ({case id: row}, wall seconds of the cases)."""
    import logging

    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm
    cluster = None
    try:
        if scheduler is not None:
            try:
                client = Client(scheduler, timeout="10s")
            except (OSError, TimeoutError) as exc:
                raise FflightError(f"--scheduler {scheduler}: no scheduler answers ({exc})") from None
        else:
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                   processes=True, dashboard_address=None, silence_logs=logging.ERROR)
            client = Client(cluster)
    except BaseException:
        if cluster is not None:
            cluster.close()
        raise
    config = None if directory is None else str(directory)
    rows, failed = {}, 0
    bar = tqdm(total=len(todo), unit="case", disable=not progress, desc=Path(sweep.scenario).stem)
    try:
        slots = max(1, sum(client.nthreads().values()))
        t0 = time.perf_counter()
        futures, by_key = [], {}
        for case in todo:
            fut = client.submit(run_case, sweep.scenario, case, sweep.duration_s, sweep.from_s,
                                store.bag(case), config, pure=False)
            futures.append(fut)
            by_key[fut.key] = case
        for n, fut in enumerate(as_completed(futures), start=1):
            case = by_key[fut.key]
            try:
                row = fut.result()
            except Exception as exc:  # noqa: BLE001 - a worker lost mid-case: that case's row says so
                row = {"case": case.id, "seed": case.seed, **dict(case.settings), "status": "error",
                       "reason": f"{exc.__class__.__name__}: {exc}"}
            failed += row["status"] != "ok"
            store.save(case, row)
            rows[case.id] = row
            bar.update(1)
            bar.set_postfix_str(f"failed {failed}, running {min(slots, len(todo) - n)}", refresh=False)
        wall = time.perf_counter() - t0
    finally:
        bar.close()
        client.close()
        if cluster is not None:
            cluster.close()
    return rows, wall
