"""What building one node's component costs a new process: CPU seconds of its imports and of its
build, and which of the heavy libraries it pulled in. Each role is measured in a process of its own.

    .venv/bin/python scripts/startup_cost.py [SCENARIO]

The build is the component made and stepped once: the trims, and where a kernel runs, numba's
import (the first kernel call imports it, models/_jit.py) and its first load of the cached kernels;
rclpy's own start (context, node, endpoints) is not in it.
"""
import subprocess
import sys

ROLES = {
    "leader": "C.LeaderWithAutopilot(s).report(0, np.zeros(6))",
    "follower": "C.FollowerInWake(s).report(0, np.zeros(6), s.initial_reports[0])",
    "formation_hold": "C.LinkedFormationHold(s)",
    "complementary_filter": "C.complementary_filter(s)",
    "es_supervisor": "C.SeparationCommander(s)",
    "turbulence": "C.TurbulenceSource(s).step()",
    "state_link": "C.Link(s).step(0, C.State(*[0.0] * len(C.State._fields)))",
}
HEAVY = ("numba", "scipy.signal", "scipy.optimize", "control")

CODE = """
import sys, time
t0 = time.process_time()
import numpy as np
import rclpy
from fflight_ros.nodes import base
from fflight_ros.sim import components as C
from fflight_ros.sim.setup import Models
t1 = time.process_time()
m = Models()
s = C.RunSetup(m, m.config.scenario({scenario!r}))
{build}
t2 = time.process_time()
print(f"{{t1 - t0:.2f}} {{t2 - t1:.2f}}", *[n for n in {heavy!r} if n in sys.modules])
"""


def main(scenario: str = "es_nominal") -> int:
    """Print one line per role; 1 if a role's build fails (its last error line on stderr)."""
    print(f"{'role':22s} {'imports':>8s} {'build':>6s}  [CPU s]  heavy imports")
    for role, build in ROLES.items():
        done = subprocess.run([sys.executable, "-c", CODE.format(scenario=scenario, build=build, heavy=HEAVY)],
                              capture_output=True, text=True)
        if done.returncode:
            print(f"{role}: {done.stderr.strip().splitlines()[-1]}", file=sys.stderr)
            return 1
        imports, built, *heavy = done.stdout.split()
        print(f"{role:22s} {imports:>8s} {built:>6s}           {' '.join(heavy) or '-'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:2]))
