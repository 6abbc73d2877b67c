"""The compiled kernels and their plain-Python source give the same trajectories."""
import json
import os
import subprocess
import sys

import numpy as np

from fflight_ros.models import _jit

SCRIPT = r"""
import json, numpy as np
from fflight_ros.models import _jit
from fflight_ros.sim.setup import Models
from fflight_ros.models.aircraft import Aircraft, Commands
m = Models()
tr = m.follower_trim(1.5, 0.0)
ac = Aircraft(m.plant, m.airframe, m.engine, tr, 0.02)
wake = m.wake_at(1.5, 0.0).vector()
gust = np.array([0.3, -0.2, 0.1, 0.001, -0.002, 0.0005])
for _ in range(500):
    x = ac.step(Commands(*tr.controls), gust, wake)
print(json.dumps({"jit": _jit.ENABLED, "x": x.tolist()}))
"""


def _run(jit: str):
    env = dict(os.environ, FFLIGHT_JIT=jit)
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def test_jit_matches_python():
    assert _jit.ENABLED, "numba is pinned in requirements.txt: the JIT should be on"
    compiled, plain = _run("1"), _run("0")
    assert compiled["jit"] and not plain["jit"]
    # 10 s of flight in gusts and wake: no fastmath, so the compiled code rounds as Python does
    np.testing.assert_array_equal(compiled["x"], plain["x"])


#: a run through every mode of the ES supervisor and every path of the link receiver: still air, the
#: search from inside the green zone to its stop (es_heldout_b's start), a faulty link (late, jittered,
#: lost and corrupted states: rejected as stale, non-finite and out of range) with a blackout after the
#: stop (link lost, recovering, a fresh approach), then severe air (retreat, a calm minute, the approach); the
#: wake laid along the leader's path
EVERY_PATH = """description: "every ES mode and link path, for the JIT identity (tests/test_jit.py)"
duration_s: 460.0
seed: 2
turbulence: none
turbulence_schedule:
  - {time_s: 330.0, level: severe}
  - {time_s: 345.0, level: none}
initial: {xi_b: 10.0, eta_b: 1.3, zeta_b: 0.2}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
link: {latency_ticks: 2, jitter_ticks: 3, dropout_probability: 0.1, corruption_probability: 0.01,
       corruption: mixed, blackouts: [{start_s: 290.0, duration_s: 3.0}]}
wake_frame: path
"""
#: the run in-process, then the kernels it never called (numba's dispatchers without a signature; the
#: compiled run gets an empty cache, since a kernel loaded from the cache leaves the kernels it calls
#: without one)
RUN_AND_COVER = r"""
import json, sys
from fflight_ros import cli
from fflight_ros.models import _jit
code = cli.main(["run", sys.argv[1], "--in-process", "--quiet", "--bag", sys.argv[2]])
print(json.dumps({"code": code, "uncalled": _jit.uncalled_kernels()}))
"""


def test_recordings_identical_with_and_without_jit(tmp_path):
    """A whole run through every ES mode and link path (EVERY_PATH: turbulence, wake, every controller,
    the recorder) gives the same bytes either way, and the compiled run called every kernel."""
    from fflight_ros.control.extremum_seeking import MODES
    from fflight_ros.sim.report import read_topics
    scenario = tmp_path / "every_path.yaml"
    scenario.write_text(EVERY_PATH)
    bags, out = {}, {}
    for jit in ("1", "0"):
        bags[jit] = tmp_path / f"jit{jit}" / "run.mcap"    # one file name: the rosbag2 metadata holds it
        bags[jit].parent.mkdir()
        env = dict(os.environ, FFLIGHT_JIT=jit, NUMBA_CACHE_DIR=str(tmp_path / "numba_cache"))
        done = subprocess.run([sys.executable, "-c", RUN_AND_COVER, str(scenario), str(bags[jit])], env=env,
                              capture_output=True, text=True, timeout=900)
        assert done.returncode == 0, done.stderr[-2000:]
        out[jit] = json.loads(done.stdout.splitlines()[-1])
    assert out["1"] == {"code": 0, "uncalled": []} and out["0"]["code"] == 0
    got = read_topics(bags["1"], ["/follower/es_status", "/follower/link_diagnostics"])
    assert set(got["/follower/es_status"][1]["mode"]) == set(MODES) - {"disengaged"}
    diag = got["/follower/link_diagnostics"][1]
    assert set(diag["status"]) == {"ok", "extrapolating", "lost", "recovering"}
    assert min(diag["rejected_nonfinite"][-1], diag["rejected_range"][-1], diag["rejected_stale"][-1]) > 0
    assert bags["1"].read_bytes() == bags["0"].read_bytes()


def test_numba_is_imported_by_the_first_kernel_call_only():
    """The clock, the recorder, the launcher's checks and the report import no numba (docs/speed.md);
    the first kernel call makes every kernel, in every module that imported it, a numba dispatcher,
    and leaves a jitable equation the plain function Python code calls."""
    code = ("import sys, numpy as np\n"
            "import fflight_ros.nodes.clock, fflight_ros.nodes.recorder, fflight_ros.sim.report\n"
            "from fflight_ros.sim.components import RunSetup\n"
            "from fflight_ros.sim.setup import Models\n"
            "m = Models()\n"
            "RunSetup(m, m.config.scenario('es_nominal'))\n"
            "before = 'numba' in sys.modules\n"
            "from fflight_ros.models import aircraft, dynamics, encounter, separation\n"
            "from fflight_ros.models.dynamics import NO_GUST, NO_WAKE_VECTOR\n"
            "x = np.array(m.leader_trim.state())\n"
            "aircraft.derivatives(m.plant.c, x, np.array(m.leader_trim.controls), NO_GUST, NO_WAKE_VECTOR)\n"
            "kinds = {type(f).__name__ for f in (aircraft.advance, aircraft.rk4, dynamics.derivatives,"
            " encounter.encounter)}\n"
            "plain = {type(f).__name__ for f in (separation.separation, encounter.separation)}\n"
            "print(before, 'numba' in sys.modules, sorted(kinds), sorted(plain))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "True", "['CPUDispatcher']", "['function']"], out.stdout + out.stderr[-2000:]
