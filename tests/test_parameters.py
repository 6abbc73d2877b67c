"""The nodes' tunables as ROS parameters: defaults from config/*.yaml, ranges from the config
dataclasses, params files and ``-p`` changing the run, the same values in-process and distributed,
and `fflight param` reading them from a running graph."""
import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from fflight_ros.config import ConfigError, FflightError, config_dir
from fflight_ros.nodes.params import params_file_values
from fflight_ros.sim.components import RunSetup
from fflight_ros.sim.parameters import OWNED
from fflight_ros.sim.report import read_topics, recording_metadata
from fflight_ros.sim.runner import Formation
from fflight_ros.sim.scenario import load_scenario

FFLIGHT = str(Path(sys.executable).parent / "fflight")

#: the ES supervisor from inside the green zone: its dither starts after one period of approach
GREEN = """description: "ES from inside the green zone (1.45, -0.45), no turbulence"
duration_s: 100.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 1.45, zeta_b: -0.45}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10}
extremum_seeking: {enabled: true}
"""
#: a 20 s dither (the YAML's is 30 s) and a formation-hold xi gain 1.5x the designed one
PARAMS = """es_supervisor:
  ros__parameters:
    extremum_seeking:
      period_s: 20.0
formation_hold:
  ros__parameters:
    gains.xi_hold.K_xi: {k_xi!r}
"""
#: the same gain alone
GAIN_ONLY = """formation_hold:
  ros__parameters:
    gains.xi_hold.K_xi: {k_xi!r}
"""


def _flat(prefix, value):
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            out.update(_flat(f"{prefix}.{k}", v))
        return out
    if isinstance(value, list):
        return {prefix: tuple(float(v) for v in np.ravel(value))}
    return {prefix: value}


@pytest.fixture(scope="module")
def setup(models):
    return RunSetup(models, load_scenario("es_nominal", models.dir))


def test_every_default_is_the_yaml_value(setup):
    """One source: each node's tunables are exactly the keys of its sections of config/*.yaml."""
    files = {section: yaml.safe_load((config_dir() / f"{section}.yaml").read_text())
             for section in ("gains", "autopilot", "link", "extremum_seeking")}
    for role, owned in OWNED.items():
        expected = {}
        for part in owned:
            section, *rest = part.split(".")
            data = files[section]
            for key in rest:
                data = data[key]
            expected.update(_flat(part, data))
        got = {t.name: t.default for t in setup.tunables(role)}
        assert got == expected, role
    assert {t.name for t in setup.tunables("follower")} == set()


def test_ranges_are_the_configuration_rules(setup):
    es = {t.name: t for t in setup.tunables("es_supervisor")}
    assert (es["extremum_seeking.period_s"].lo, es["extremum_seeking.period_s"].hi) == (1.0, 600.0)
    assert es["extremum_seeking.objective"].choices == ("pitch", "wake_lift")
    with pytest.raises(ConfigError, match="'period_s' = 0.5 out of range"):
        setup.set_parameters("es_supervisor", {"extremum_seeking.period_s": 0.5})
    with pytest.raises(ConfigError, match="has no parameter 'gains.xi_hold.K_xi'"):
        setup.set_parameters("es_supervisor", {"gains.xi_hold.K_xi": 0.1})


def test_a_node_parameter_changes_its_component_only(models):
    """formation_hold's gains.xi_hold.K_xi moves the follower's command, not the leader's own autopilot."""
    scenario = load_scenario("hold_light", models.dir)
    base, changed = Formation(models, scenario), None
    k_xi = base.setup.config("formation_hold", "gains").xi_hold.K_xi
    changed = Formation(models, scenario, parameters={"formation_hold": {"gains.xi_hold.K_xi": 1.5 * k_xi}})
    assert changed.setup.config("leader", "gains").xi_hold.K_xi == k_xi
    a = [base.tick() for _ in range(200)]
    b = [changed.tick() for _ in range(200)]
    assert all(x.leader_cmd == y.leader_cmd for x, y in zip(a, b))
    assert any(x.cmd != y.cmd for x, y in zip(a, b))


@pytest.mark.parametrize("text, problem", [
    ("es_supervisor:\n  ros__parameters:\n    extremum_seeking.period_s: 20\n",
     "'extremum_seeking.period_s' must be a double, found 20"),
    ("es_supervisor:\n  ros__parameters:\n    extremum_seeking.period_s: 0.5\n", "'period_s' = 0.5 out of range"),
    ("es_supervisor:\n  ros__parameters:\n    gains.xi_hold.K_xi: 0.03\n",
     "node 'es_supervisor' has no parameter 'gains.xi_hold.K_xi'"),
    ("/**:\n  ros__parameters:\n    nothing_s: 1.0\n", "has no parameter 'nothing_s'"),
    ("- es_supervisor\n", "not a ROS params file"),
    ("es_supervisor:\n  ros__parameters: 3\n", "ros__parameters is not a mapping"),
])
def test_a_bad_params_file_is_one_line(setup, tmp_path, text, problem):
    path = tmp_path / "p.yaml"
    path.write_text(text)
    with pytest.raises(FflightError, match=problem.replace("(", r"\(").replace(")", r"\)")):
        params_file_values(path, RunSetup(setup.models, setup.scenario))


#: one value for the ES period, by rclpy's matching of section names (nodes/params.py): later sections win
WILDCARDS = """/**:
  ros__parameters:
    extremum_seeking.period_s: 21.0
    seed: 7
    bag: elsewhere.mcap
/*/es_supervisor:
  ros__parameters:
    extremum_seeking.period_s: 22.0
/**/es_supervisor:
  ros__parameters:
    extremum_seeking.amplitude_eta_b: 0.03
f2:
  es_supervisor:
    ros__parameters:
      extremum_seeking.amplitude_zeta_b: 0.05
"""


@pytest.mark.parametrize("namespace, expected", [
    ("", {"extremum_seeking.period_s": 21.0, "extremum_seeking.amplitude_eta_b": 0.03}),
    ("f2", {"extremum_seeking.period_s": 22.0, "extremum_seeking.amplitude_eta_b": 0.03,
            "extremum_seeking.amplitude_zeta_b": 0.05}),
    ("f3", {"extremum_seeking.period_s": 22.0, "extremum_seeking.amplitude_eta_b": 0.03}),
])
def test_params_file_sections_match_as_rclpy_matches_them(setup, tmp_path, namespace, expected):
    """``/**`` reaches every node, ``/*/es_supervisor`` one namespaced one level deep (not /es_supervisor),
    ``/**/es_supervisor`` both, nested namespace keys their own; a later section wins over an earlier; the
    run's own parameters (seed, bag: fflight's options set them) are left out."""
    path = tmp_path / "p.yaml"
    path.write_text(WILDCARDS)
    values = params_file_values(path, RunSetup(setup.models, setup.scenario), namespace)
    assert values == {"es_supervisor": expected}


def test_launch_refuses_an_out_of_range_value_before_starting(tmp_path):
    params = tmp_path / "p.yaml"
    params.write_text("es_supervisor:\n  ros__parameters:\n    extremum_seeking.period_s: 900.0\n")
    bag = tmp_path / "run.mcap"
    p = subprocess.run([FFLIGHT, "launch", "es_nominal", "--duration", "2", "--bag", str(bag), "--quiet",
                        "--params-file", str(params)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    assert p.stderr.strip().count("\n") == 0 and "'period_s' = 900 out of range" in p.stderr
    assert not bag.exists()


def test_node_executable_refuses_an_out_of_range_value():
    """``-p`` on a node: the descriptor's range refuses it, one line, exit 2."""
    p = subprocess.run([sys.executable, "-m", "fflight_ros.nodes", "es_supervisor", "--ros-args", "-p",
                        "extremum_seeking.period_s:=0.5"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip()
    assert "\n" not in line and "extremum_seeking.period_s" in line and "Traceback" not in line


def _dither_period(path) -> float:
    """Mean spacing [s] of the eta command's upward crossings of its mean in the phase
    synchronisation (the estimate held still, the dither alone), its first 5 s left out."""
    data = read_topics(path, ["/follower/separation_command", "/follower/es_status"])
    t, c = data["/follower/separation_command"]
    sync = data["/follower/es_status"][1]["mode"] == "phase_sync"
    sel = sync & (t > t[np.argmax(sync)] + 5.0)
    x = c["eta_b"][sel] - np.mean(c["eta_b"][sel])
    up = t[sel][1:][np.diff(np.sign(x)) > 0]
    return float(np.mean(np.diff(up)))


@pytest.fixture(scope="module")
def green_runs(models, tmp_path_factory):
    """In-process runs without and with the params file and with the gain alone, and the nine-process
    launch with the params file."""
    d = tmp_path_factory.mktemp("params")
    scenario, params, gain_only = d / "green.yaml", d / "params.yaml", d / "gain.yaml"
    scenario.write_text(GREEN)
    k_xi = RunSetup(models, load_scenario(str(scenario))).config("formation_hold", "gains").xi_hold.K_xi
    params.write_text(PARAMS.format(k_xi=1.5 * k_xi))
    gain_only.write_text(GAIN_ONLY.format(k_xi=1.5 * k_xi))
    runs = {}
    for name, extra in (("default", []), ("in_process", ["--params-file", str(params)]),
                        ("gain", ["--params-file", str(gain_only)])):
        p = subprocess.run([FFLIGHT, "run", str(scenario), "--in-process", "--quiet", "--bag", str(d / f"{name}.mcap"),
                            *extra], capture_output=True, text=True, timeout=600)
        assert p.returncode == 0, p.stderr[-2000:]
        runs[name] = d / f"{name}.mcap"
    p = subprocess.run([FFLIGHT, "launch", str(scenario), "--quiet", "--bag", str(d / "launch.mcap"),
                        "--params-file", str(params)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    runs["launch"] = d / "launch.mcap"
    runs["k_xi"] = 1.5 * k_xi
    return runs


def test_params_file_sets_the_recorded_dither_period(green_runs):
    assert _dither_period(green_runs["default"]) == pytest.approx(30.0, abs=0.1)
    assert _dither_period(green_runs["launch"]) == pytest.approx(20.0, abs=0.1)
    assert recording_metadata(green_runs["launch"])["fflight"]["es_period_s"] == "20.0"


def test_params_file_gain_changes_the_recorded_command(green_runs):
    """The xi gain alone in the file: the follower's command differs from the default run's, the ES's
    dither is the YAML's 30 s, and the recording says the gain was 1.5x."""
    command = "/follower/command"
    a = read_topics(green_runs["default"], [command])[command][1]
    b = read_topics(green_runs["gain"], [command])[command][1]
    assert any(not np.array_equal(a[f], b[f]) for f in a)
    assert _dither_period(green_runs["gain"]) == pytest.approx(30.0, abs=0.1)
    recorded = recording_metadata(green_runs["gain"])["fflight_parameters"]
    assert json.loads(recorded["formation_hold"])["gains.xi_hold.K_xi"] == green_runs["k_xi"]


def test_params_file_gives_the_same_run_distributed_and_in_process(green_runs):
    """Each node took its own section of the file: every data topic equal, and the recorded
    parameters of every node with tunables the same."""
    a, b = read_topics(green_runs["in_process"]), read_topics(green_runs["launch"])
    for topic in (k for k in a if k.startswith("/")):
        assert all(np.array_equal(a[topic][1][f], b[topic][1][f]) for f in a[topic][1]), topic
    pa = recording_metadata(green_runs["in_process"])["fflight_parameters"]
    pb = recording_metadata(green_runs["launch"])["fflight_parameters"]
    assert pa == pb and set(pa) == set(OWNED)
    assert json.loads(pb["formation_hold"])["gains.xi_hold.K_xi"] == green_runs["k_xi"]


@contextlib.contextmanager
def _running_launch(tmp_path, *extra):
    """A real-time launch of es_nominal without ROS_DOMAIN_ID (it picks and notes its own domain)."""
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    launch = subprocess.Popen([FFLIGHT, "launch", "es_nominal", "--mode", "realtime", "--duration", "60",
                               "--quiet", "--bag", str(tmp_path / "rt.mcap"), *extra], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        first = launch.stderr.readline()
        assert "on ROS domain" in first, first
        yield launch, env, first
    finally:
        launch.send_signal(signal.SIGINT)
        try:
            launch.wait(timeout=30)
        except subprocess.TimeoutExpired:
            launch.kill()
            launch.wait()


def _param(env, *args, timeout=60):
    deadline = time.monotonic() + timeout
    while True:
        p = subprocess.run([FFLIGHT, "param", *args, "--wait", "10"], capture_output=True, text=True, env=env,
                           timeout=120)
        if p.returncode == 0 or time.monotonic() > deadline:
            return p
        time.sleep(1.0)


def test_launch_pid_picks_that_launch_over_the_newest_and_the_domain_set(tmp_path, monkeypatch, capsys):
    """`--launch PID` (docs/ros-interface.md, Finding a running launch): that launch's domain, whatever
    ROS_DOMAIN_ID says and however many newer launches run; a pid with no running launch is one line
    naming those that run, exit 2, before any ROS is started."""
    import tempfile

    from fflight_ros.cli import main
    from fflight_ros.nodes.tools import use_launch
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    monkeypatch.setenv("ROS_DOMAIN_ID", "7")
    dead = 2 ** 22 + 1          # above Linux's largest pid_max: no process has it
    notes = {os.getppid(): (41, "hold_light", 1.0), os.getpid(): (42, "es_nominal", 2.0), dead: (43, "gone", 3.0)}
    for pid, (domain, scenario, started) in notes.items():
        (tmp_path / f"fflight-launch-{pid}.json").write_text(json.dumps(
            {"pid": pid, "domain": domain, "scenario": scenario, "namespace": "", "started": started}))
    use_launch(os.getppid())
    assert os.environ["ROS_DOMAIN_ID"] == "41"
    assert f"the launch of hold_light (pid {os.getppid()}) on ROS domain 41" in capsys.readouterr().err
    assert main(["param", "list", "es_supervisor", "--launch", str(dead)]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line == (f"fflight: error: --launch {dead}: no fflight launch of that pid runs here "
                    f"(running: {os.getppid()} (hold_light), {os.getpid()} (es_nominal))")


def test_param_dump_of_a_running_node_lists_the_yaml_gains(tmp_path):
    """`fflight param` finds the launch from its note (no ROS_DOMAIN_ID set, or --launch PID) and reads
    its nodes."""
    gains = yaml.safe_load((config_dir() / "gains.yaml").read_text())
    with _running_launch(tmp_path) as (launch, env, first):
        domain = first.split("on ROS domain ")[1].split()[0]
        assert f"(pid {launch.pid}) on ROS domain" in first
        p = _param(env, "dump", "formation_hold")
        assert p.returncode == 0, p.stderr
        assert f"on ROS domain {domain}" in p.stderr and f"pid {launch.pid}" in p.stderr
        dumped = yaml.safe_load(p.stdout)["/formation_hold"]["ros__parameters"]
        for loop, section in gains.items():
            for name, value in section.items():
                got = dumped["gains"][loop][name]
                assert np.array_equal(np.ravel(got), np.ravel(value)), f"{loop}.{name}"
        assert dumped["use_sim_time"] is True
        p = _param(env, "get", "es_supervisor", "extremum_seeking.period_s")
        assert p.stdout.strip() == "extremum_seeking.period_s: 30.0"
        # --launch PID wins over a ROS_DOMAIN_ID that names another domain
        p = _param(dict(env, ROS_DOMAIN_ID="0"), "get", "es_supervisor", "extremum_seeking.period_s",
                   "--launch", str(launch.pid))
        assert p.stdout.strip() == "extremum_seeking.period_s: 30.0" and f"pid {launch.pid}" in p.stderr
        p = _param(env, "get", "es_supervisor", "nothing_s", timeout=0)
        assert p.returncode == 2 and "has no parameter 'nothing_s'" in p.stderr
        # the dump is a params file fflight takes back (its run parameters left out, nodes/params.py)
        dump = tmp_path / "dump.yaml"
        dump.write_text(_param(env, "dump", "formation_hold").stdout)
        run = subprocess.run([FFLIGHT, "run", "hold_light", "--in-process", "--duration", "1", "--quiet",
                              "--bag", str(tmp_path / "again.mcap"), "--params-file", str(dump)],
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        _assert_run_parameters_refuse_a_set(int(domain))
    assert launch.returncode is not None


def _assert_run_parameters_refuse_a_set(domain: int):
    """A run parameter of a running node (the recorder's bag, the clock's mode, a node's seed) is
    read-only with a description: set_parameters is refused and the value stays."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node("set_probe", context=context)
    ex = SingleThreadedExecutor(context=context)
    ex.add_node(node)
    try:
        for target, name, value in (("/recorder", "bag", "x.mcap"), ("/clock", "mode", "lockstep"),
                                    ("/leader", "seed", 5)):
            client = AsyncParameterClient(node, target)
            assert client.wait_for_services(timeout_sec=30.0), target
            future = client.describe_parameters([name])
            ex.spin_until_future_complete(future, timeout_sec=30.0)
            (descriptor,) = future.result().descriptors
            assert descriptor.read_only and descriptor.description, (target, name)
            future = client.set_parameters([Parameter(name, value=value)])
            ex.spin_until_future_complete(future, timeout_sec=30.0)
            (result,) = future.result().results
            assert not result.successful and "read-only" in result.reason, (target, name, result.reason)
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
