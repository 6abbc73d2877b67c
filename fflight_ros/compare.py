"""`fflight bench ... --compare REV`: one benchmark on this checkout and on revision REV, side by side.

This machine's speed drifts by up to 2x within a day, so a speed-up is a ratio measured in one
sitting: the two builds take turns, ``rounds`` times each, and every figure is reported as both
medians and the median (and range) of the per-round ratios, this checkout over REV. REV is checked
out as a git worktree in a temporary folder, removed afterwards, and runs on this checkout's
virtual environment with its own code and config/ (the installed message package is this
checkout's, so REV must use the same message types).
"""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .config import FflightError

__all__ = ["bench_compare"]

#: the checkout this package runs from
ROOT = Path(__file__).resolve().parents[1]


def _git(*args, cwd=ROOT) -> str:
    done = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True)
    if done.returncode != 0:
        raise FflightError(f"git {' '.join(args)}: {done.stderr.strip().splitlines()[-1] if done.stderr else 'failed'}")
    return done.stdout.strip()


def _revision(rev: str) -> str:
    """The commit ``rev`` names in this checkout's repository (FflightError: none)."""
    if not (ROOT / ".git").exists():
        raise FflightError(f"--compare needs a git checkout; {ROOT} is not one")
    try:
        return _git("rev-parse", "--verify", "--quiet", f"{rev}^{{commit}}")
    except FflightError:
        raise FflightError(f"--compare {rev}: not a revision of {ROOT}") from None


def _bench(where: Path, bench_args: list[str]) -> dict:
    """`fflight BENCH_ARGS --json` (the global options, `bench` and its own) with the code of ``where``."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(where), *filter(None, [os.environ.get("PYTHONPATH")])]))
    done = subprocess.run([sys.executable, "-m", "fflight_ros.cli", *bench_args, "--json"], cwd=where,
                          env=env, capture_output=True, text=True)
    if done.returncode != 0:
        last = done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit status {done.returncode}"
        raise FflightError(f"the benchmark at {where} failed: {last}")
    return json.loads(done.stdout)


def _compared(ours: list[dict], theirs: list[dict], rev: str) -> dict:
    """{figure: {'this', REV, 'ratio', 'ratio_min', 'ratio_max'}} of every number both runs report."""
    out = {}
    for key, value in ours[0].items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or key not in theirs[0]:
            continue
        a = [r[key] for r in ours]
        b = [r[key] for r in theirs]
        ratios = [x / y for x, y in zip(a, b) if y]
        out[key] = {"this": statistics.median(a), rev: statistics.median(b),
                    "ratio": statistics.median(ratios) if ratios else None,
                    "ratio_min": min(ratios) if ratios else None, "ratio_max": max(ratios) if ratios else None}
    return out


def bench_compare(bench_args: list[str], rev: str, rounds: int, progress: bool = True) -> dict:
    """Run `fflight BENCH_ARGS` (``[global options,] "bench", options``) ``rounds`` times on this checkout
    and on ``rev``, alternately; the figures both report, compared."""
    if rounds < 1:
        raise FflightError(f"--rounds must be at least 1, found {rounds}")
    commit = _revision(rev)
    ours, theirs = [], []
    with tempfile.TemporaryDirectory(prefix="fflight-compare-") as tmp:
        tree = Path(tmp) / "rev"
        _git("worktree", "add", "--detach", "--quiet", str(tree), commit)
        try:
            for i in range(rounds):
                for label, where, runs in (("this checkout", ROOT, ours), (rev, tree, theirs)):
                    t0 = time.monotonic()
                    runs.append(_bench(where, bench_args))
                    if progress:
                        print(f"round {i + 1}/{rounds}: {label} done in {time.monotonic() - t0:.0f} s",
                              file=sys.stderr, flush=True)
        finally:
            _git("worktree", "remove", "--force", str(tree))
    return {"revision": rev, "commit": commit, "rounds": rounds, "figures": _compared(ours, theirs, rev)}
