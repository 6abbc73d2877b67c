"""`fflight bench --compare REV` (fflight_ros/compare.py): the same benchmark on this checkout and on a
git revision, alternately, in one invocation; the revision's worktree gone afterwards."""
import json
import subprocess
import sys
from pathlib import Path

FFLIGHT = str(Path(sys.executable).parent / "fflight")
ROOT = Path(__file__).resolve().parents[1]


def _worktrees() -> str:
    return subprocess.run(["git", "worktree", "list"], cwd=ROOT, capture_output=True, text=True).stdout


def test_compare_runs_both_and_reports_each_figure_and_ratio():
    before = _worktrees()
    done = subprocess.run([FFLIGHT, "bench", "--duration", "1", "--compare", "HEAD", "--rounds", "2", "--json"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-1000:]
    result = json.loads(done.stdout)
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    assert result["rounds"] == 2 and result["commit"] == head
    rtf = result["figures"]["real_time_factor"]
    assert rtf["this"] > 0 and rtf["HEAD"] > 0 and rtf["ratio_min"] <= rtf["ratio"] <= rtf["ratio_max"]
    assert done.stderr.count("round ") == 4                       # progress: each run of each revision
    assert _worktrees() == before


def test_compare_refuses_what_is_not_a_revision():
    done = subprocess.run([FFLIGHT, "bench", "--compare", "no-such-revision"], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.strip() == f"fflight: error: --compare no-such-revision: not a revision of {ROOT}"
