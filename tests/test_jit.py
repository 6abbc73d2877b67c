"""The compiled kernels and their plain-Python source give the same trajectories."""
import json
import os
import subprocess
import sys
from pathlib import Path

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


def test_recordings_identical_with_and_without_jit(tmp_path):
    """A whole run (turbulence, wake, every controller, the recorder) gives the same bytes either way."""
    fflight = Path(sys.executable).with_name("fflight")
    bags = {}
    for jit in ("1", "0"):
        bags[jit] = tmp_path / f"jit{jit}" / "run.mcap"    # one file name: the rosbag2 metadata holds it
        bags[jit].parent.mkdir()
        subprocess.run([str(fflight), "run", "hold_light", "--in-process", "--duration", "20", "--quiet",
                        "--bag", str(bags[jit])], env=dict(os.environ, FFLIGHT_JIT=jit), check=True,
                       capture_output=True)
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
