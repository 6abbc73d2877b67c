"""`fflight sweep`: rows equal to serial runs wherever the cases ran, failed cases kept, resumable,
bad input refused with nothing written (issue: sweeps on Dask)."""
import csv
import json
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from fflight_ros.cli import _grid, _seeds
from fflight_ros.sim.report import summarize
from fflight_ros.sim.sweep import statistics

from processes import alive

BIN = Path(sys.executable).parent
FFLIGHT = str(BIN / "fflight")
#: 3 seeds x 2 start positions of a 60 s ES run in light turbulence, each reported from 10 s on
SEEDS, ETAS, DURATION, FROM = (1, 2, 3), (1.8, 2.0), 60.0, 10.0
SWEEP = ["es_light", "--seeds", "1-3", "--grid", "initial.eta_b=1.8:2.0:0.2", "--duration", str(DURATION),
         "--from", str(FROM), "--quiet"]


def _sweep(out, *extra, check=True):
    res = subprocess.run([FFLIGHT, "sweep", *SWEEP, *extra, "--out", str(out)], capture_output=True, text=True,
                         timeout=600)
    if check:
        assert res.returncode == 0, res.stderr
    return res


def _rows(out) -> dict:
    with open(Path(out) / "cases.csv", newline="") as f:
        return {r["case"]: r for r in csv.DictReader(f)}


def _cell(value) -> str:
    """What cases.csv holds for a report value (csv writes str(); floats round-trip exactly)."""
    return "" if value is None else str(value)


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The report (from FROM) of each case run alone: `fflight run --in-process --seed --set`."""
    d = tmp_path_factory.mktemp("serial")

    def one(seed_eta):
        seed, eta = seed_eta
        bag = d / f"s{seed}_{eta}.mcap"
        subprocess.run([FFLIGHT, "run", "es_light", "--in-process", "--seed", str(seed), "--duration",
                        str(DURATION), "--set", f"initial.eta_b={eta}", "--quiet", "--bag", str(bag)],
                       check=True, capture_output=True, timeout=300)
        return (seed, eta), summarize(bag, FROM)
    with ThreadPoolExecutor(2) as pool:
        return dict(pool.map(one, [(s, e) for s in SEEDS for e in ETAS]))


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    """The sweep on a LocalCluster of two worker processes."""
    out = tmp_path_factory.mktemp("local") / "sweep"
    res = _sweep(out, "--workers", "2")
    return out, res


def _assert_rows_equal_serial(out, serial):
    rows = _rows(out)
    assert len(rows) == len(serial) == 6
    for (seed, eta), report in serial.items():
        row = rows[f"seed{seed}_initial.eta_b={eta!r}"]
        assert (row["seed"], row["initial.eta_b"], row["status"]) == (str(seed), repr(eta), "ok")
        assert {k: row[k] for k in report} == {k: _cell(v) for k, v in report.items()}


def test_local_cluster_rows_equal_serial_runs(local, serial):
    out, res = local
    _assert_rows_equal_serial(out, serial)
    assert "6 cases (6 run now on 2 workers, 0 kept): 6 ok, 0 failed" in res.stdout
    # the summary is the statistics of the rows, per grid point as well
    summary = json.loads((out / "summary.json").read_text())
    saving = [serial[(s, e)]["thrust_saving_pct"] for s in SEEDS for e in ETAS]
    assert summary["keys"]["thrust_saving_pct"]["mean"] == pytest.approx(np.mean(saving), rel=1e-12)
    assert summary["keys"]["thrust_saving_pct"]["p95"] == pytest.approx(np.percentile(saving, 95), rel=1e-12)
    group = summary["groups"]["initial.eta_b=1.8"]["eta_min_b"]
    assert group["min"] == min(serial[(s, 1.8)]["eta_min_b"] for s in SEEDS)
    assert (out / "summary.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_scheduler_and_workers_give_the_same_rows(local, serial, tmp_path):
    """A `dask scheduler` and two `dask worker` processes on localhost: the same rows; all gone after."""
    sched_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--no-dashboard", "--scheduler-file", str(sched_file)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)]
    try:
        deadline = time.monotonic() + 60
        while not sched_file.is_file() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        for _ in range(2):
            procs.append(subprocess.Popen([str(BIN / "dask"), "worker", address, "--nthreads", "1",
                                           "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                          start_new_session=True))
        from distributed import Client
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=120)
        res = _sweep(tmp_path / "sweep", "--scheduler", address)
        assert f"on scheduler {address}" in res.stdout
        _assert_rows_equal_serial(tmp_path / "sweep", serial)
        assert _rows(tmp_path / "sweep") == _rows(local[0])
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    # nothing of theirs left: not the commands, nor the worker processes their nannies started
    time.sleep(0.5)
    left = [int(q) for q in os.listdir("/proc") if q.isdigit() and alive(q)
            and _session(q) in {p.pid for p in procs}]
    assert left == []


def _session(pid) -> int:
    try:
        return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[3])
    except (OSError, IndexError, ValueError):
        return -1


def test_a_lost_formation_is_a_failed_row_and_a_rerun_runs_nothing(tmp_path):
    out = tmp_path / "sweep"
    argv = [FFLIGHT, "sweep", "es_light", "--grid", "initial.xi_b=1.0,10.0", "--duration", "20", "--workers", "2",
            "--quiet", "--out", str(out)]
    first = subprocess.run(argv, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0, first.stderr
    rows = _rows(out)
    lost, kept = rows["seed1_initial.xi_b=1.0"], rows["seed1_initial.xi_b=10.0"]
    assert lost["status"] == "failed" and "lost the formation at t = 0.0 s" in lost["reason"]
    assert kept["status"] == "ok" and float(kept["duration_s"]) > 19.9
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["ok"], summary["failed"]) == (1, 1)
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    second = subprocess.run(argv, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stderr
    assert "2 cases (0 run now on 2 workers, 2 kept): 1 ok, 1 failed" in second.stdout
    assert {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()} == stamps
    assert _rows(out) == rows
    # the kept rows print under other keys without a run; a key the report lacks is refused
    shown = subprocess.run([*argv, "--keys", "duration_s,xi_mean_b"], capture_output=True, text=True, timeout=300)
    assert shown.returncode == 0 and "xi_mean_b" in shown.stdout and "0 run now" in shown.stdout
    bad = subprocess.run([*argv, "--keys", "xi_mean"], capture_output=True, text=True, timeout=300)
    assert bad.returncode == 2 and "--keys: 'xi_mean' is not a numeric report key" in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1


def test_run_set_refuses_an_unknown_key(tmp_path):
    bag = tmp_path / "run.mcap"
    res = subprocess.run([FFLIGHT, "run", "es_light", "--in-process", "--duration", "2", "--set", "initial.eta_q=1",
                          "--bag", str(bag)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "unknown key 'eta_q'" in res.stderr
    assert not bag.exists()


@pytest.mark.parametrize("argv, words", [
    (["--set", "initial.eta_q=1.2"], "--set initial.eta_q=1.2: "),
    (["--set", "initial.eta_b=30"], "'eta_b' = 30 out of range"),
    (["--set", "turbulence=hurricane"], "'turbulence' = 'hurricane' unknown"),
    (["--set", "commands.3.eta_b=1.5"], "'commands.3' has items 0 to 0"),
    (["--set", "extremum_seeking.period_z=4"], "unknown key 'period_z'"),
    (["--set", "seed=4"], "'seed' has an option of its own: --seed"),
    (["--set", "eta"], "--set expects KEY=VALUE"),
    (["--grid", "initial.eta_b=1.0:2.0:-0.5"], "does not step from START to STOP"),
    (["--grid", "initial.eta_b=1:x:1"], "is not START:STOP:STEP numbers"),
    (["--grid", "initial.eta_b=1.0,25"], "--grid initial.eta_b: value 25"),
    (["--grid", "extremum_seeking.period_s=30,0"], "'period_s' = 0 out of range"),
    (["--seeds", "5-2"], "is not a range of seeds"),
    (["--workers", "0"], "--workers must be >= 1"),
])
def test_bad_input_one_line_exit_2_nothing_written(tmp_path, argv, words):
    out = tmp_path / "sweep"
    res = subprocess.run([FFLIGHT, "sweep", "es_light", "--duration", "10", *argv, "--out", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.stderr and words in lines[0], res.stderr
    assert not out.exists()


def test_a_folder_of_another_sweep_is_left_alone(tmp_path):
    out = tmp_path / "sweep"
    out.mkdir()
    (out / "sweep.json").write_text(json.dumps({"scenario": "hold_light", "duration_s": None, "from_s": 0.0,
                                                "settings": []}))
    res = subprocess.run([FFLIGHT, "sweep", "es_light", "--duration", "10", "--out", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "holds another sweep (hold_light" in res.stderr
    assert [p.name for p in out.iterdir()] == ["sweep.json"]


def test_grid_and_seed_specs():
    assert _grid("initial.eta_b=1.0:2.0:0.5") == ("initial.eta_b", (1.0, 1.5, 2.0))
    assert _grid("initial.eta_b=0.9:1.2:0.1") == ("initial.eta_b", (0.9, 1.0, 1.1, 1.2))
    assert _grid("link.latency_ticks=0:10:5") == ("link.latency_ticks", (0, 5, 10))
    assert _grid("turbulence=light,moderate") == ("turbulence", ("light", "moderate"))
    assert _seeds("1-3,7,2") == (1, 2, 3, 7)


def test_statistics_leave_out_failed_rows_and_none():
    rows = [{"status": "ok", "a": 1.0, "b": None, "m": "x"}, {"status": "ok", "a": 3.0, "b": 2.0, "m": "y"},
            {"status": "failed", "a": 100.0, "b": 5.0, "m": "z"}]
    st = statistics(rows, ["a", "b", "m"])
    assert st["a"] == {"n": 2, "failed": 1, "mean": 2.0, "std": pytest.approx(2 ** 0.5), "min": 1.0, "p5": 1.1,
                       "median": 2.0, "p95": 2.9, "max": 3.0}
    assert st["b"]["n"] == 1 and st["b"]["std"] == 0.0 and "m" not in st
