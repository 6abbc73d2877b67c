"""Bad input, table-driven: each case gives one line on stderr naming the problem, exit status 2, no
traceback, and writes nothing (no recording, no plot, no half-written file)."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fflight_ros.cli import main
from fflight_ros.sim.recorder import McapRecorder
from fflight_ros.sim.report import open_recording

ROOT = Path(__file__).resolve().parents[1]
GOOD = """description: a short hold
duration_s: 2.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 1.5, zeta_b: 0.0}
"""

#: (case, scenario file text or None, {config file: (old, new)}, argv after the scenario, the message's words)
SCENARIO_CASES = [
    ("yaml syntax", GOOD + "commands: [1, 2\n", {}, [], "YAML syntax error"),
    ("not a mapping", "- 1\n- 2\n", {}, [], "expected a mapping"),
    ("unknown key", GOOD + "durration_s: 3\n", {}, [], "unknown key 'durration_s'"),
    ("wrong type", GOOD.replace("duration_s: 2.0", "duration_s: long"), {}, [], "'duration_s' must be a number"),
    ("negative duration", GOOD.replace("duration_s: 2.0", "duration_s: -5"), {}, [], "'duration_s' = -5 out of range"),
    ("negative seed", GOOD.replace("seed: 1", "seed: -1"), {}, [], "'seed' = -1 out of range"),
    ("unknown turbulence", GOOD.replace("none", "hurricane"), {}, [], "'turbulence' = 'hurricane' unknown"),
    ("missing key", GOOD.replace("xi_b: 10.0, ", ""), {}, [], "missing key 'xi_b'"),
    ("vortex core", GOOD.replace("eta_b: 1.5", "eta_b: 0.3927"), {}, [], "vortex core"),
    ("commands out of order", GOOD + "commands:\n  - {time_s: 5, xi_b: 10, eta_b: 2, zeta_b: 0}\n"
     "  - {time_s: 1, xi_b: 10, eta_b: 2, zeta_b: 0}\n", {}, [], "time order"),
    ("ES period zero", GOOD + "extremum_seeking: {period_s: 0}\n", {}, [], "'period_s' = 0 out of range"),
    ("link latency negative", GOOD + "link: {latency_ticks: -2}\n", {}, [], "'latency_ticks' = -2 out of range"),
    ("link probability", GOOD + "link: {dropout_probability: 1.5}\n", {}, [], "'dropout_probability' = 1.5"),
    ("link unknown key", GOOD + "link: {lossy: true}\n", {}, [], "unknown key 'lossy'"),
    ("gust injection unknown", GOOD + "gust_injection: sensors\n", {}, [], "'gust_injection' = 'sensors' unknown"),
    ("link corruption", GOOD + "link: {corruption: bitflip}\n", {}, [], "'corruption' = 'bitflip' unknown"),
    ("blackout of zero", GOOD + "link: {blackouts: [{start_s: 1, duration_s: 0}]}\n", {}, [],
     "'duration_s' = 0 out of range"),
    ("burst without length", GOOD + "link: {burst_rate_per_s: 0.1}\n", {}, [], "'burst_duration_s' must be > 0"),
    ("negative mass", GOOD, {"airframe.yaml": ("mass_kg: 288770.0", "mass_kg: -5.0")}, [], "'mass_kg' = -5"),
    ("negative span", GOOD, {"airframe.yaml": ("span_m: 59.7", "span_m: -59.7")}, [], "'span_m' = -59.7"),
    ("command rate zero", GOOD, {"autopilot.yaml": ("eta_command_rate_m_s: 1.0", "eta_command_rate_m_s: 0.0")}, [],
     "'eta_command_rate_m_s' = 0 out of range"),
    ("exchange rate zero", GOOD, {"sim.yaml": ("exchange_rate_hz: 50.0", "exchange_rate_hz: 0.0")}, [],
     "'exchange_rate_hz' = 0 out of range"),
    ("link limits unknown field", GOOD, {"link.yaml": ("lift_coefficient: [", "lift_coef: [")}, [],
     "unknown field 'lift_coef'"),
    ("link timeout zero", GOOD, {"link.yaml": ("lost_after_s: 1.0", "lost_after_s: 0.0")}, [],
     "'lost_after_s' = 0 out of range"),
    ("config yaml syntax", GOOD, {"link.yaml": ("receiver:", "receiver: [")}, [], "YAML syntax error"),
    ("gain missing", GOOD, {"gains.yaml": ("  K_zdot: 0.16126557651358037\n", "")}, [], "missing key 'K_zdot'"),
    ("gain unknown", GOOD, {"gains.yaml": ("xi_hold:\n", "xi_hold:\n  K_xi_i: 0.1\n")}, [],
     "unknown key 'K_xi_i'"),
    ("gain matrix shape", GOOD, {"gains.yaml": ("M_dpdr:\n  - - ", "M_dpdr:\n  - - 1.0\n    - ")}, [],
     "'M_dpdr' must be 2 x 2"),
    ("gain not a number", GOOD, {"gains.yaml": ("  K_xi: ", "  K_xi: fast #")}, [], "'K_xi' must be a number"),
    ("duration zero on the command line", GOOD, {}, ["--duration", "0"], "--duration"),
]


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """A real, finished two-second recording, a truncated copy of it, and a copy with one message garbled."""
    d = tmp_path_factory.mktemp("rec")
    scen = d / "short.yaml"
    scen.write_text(GOOD)
    assert main(["run", str(scen), "--in-process", "--bag", str(d / "good.mcap"), "--quiet", "--json"]) == 0
    data = (d / "good.mcap").read_bytes()
    (d / "truncated.mcap").write_bytes(data[: len(data) // 2])
    (d / "tiny.mcap").write_bytes(data[:4])          # shorter than the MCAP magic
    channels, messages = open_recording(d / "good.mcap")
    with McapRecorder(d / "garbled.mcap") as rec:    # a whole file whose one state message is cut short
        for topic, full in channels.items():
            rec.add_topic(topic, full.rsplit("/", 1)[1] if full.startswith("fflight_msgs/") else full)
        cut = False
        for topic, t_ns, payload in messages():
            if topic == "/follower/state" and not cut:
                payload, cut = payload[:20], True
            rec.write(topic, t_ns, payload)
    return d


def _check(capsys, argv, words, out_dir: Path, before: set):
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, err
    assert err.count("\n") == 1 and words in err and "Traceback" not in err, err
    assert set(out_dir.rglob("*")) == before, "something was written"


@pytest.mark.parametrize("case, text, edits, extra, words", SCENARIO_CASES, ids=[c[0] for c in SCENARIO_CASES])
def test_bad_run_input(tmp_path, capsys, case, text, edits, extra, words):
    cfg = tmp_path / "config"
    shutil.copytree(ROOT / "config", cfg)
    for name, (old, new) in edits.items():
        body = (cfg / name).read_text()
        assert old in body, (name, old)
        (cfg / name).write_text(body.replace(old, new, 1))
    scen = tmp_path / "case.yaml"
    scen.write_text(text)
    out = tmp_path / "out"
    out.mkdir()
    before = set(tmp_path.rglob("*"))
    _check(capsys, ["--config-dir", str(cfg), "run", str(scen), "--in-process", "--bag", str(out / "run.mcap"),
                    "--quiet", *extra], words, tmp_path, before)


RECORDING_CASES = [
    ("report truncated", ["report", "{truncated}"], "truncated.mcap: not a"),
    ("report not mcap", ["report", str(ROOT / "README.md")], "not a readable MCAP recording"),
    ("report garbled message", ["report", "{dir}/garbled.mcap"], "garbled.mcap: not a readable MCAP recording"),
    ("report missing", ["report", "{dir}/none.mcap"], "no such recording"),
    ("report tiny", ["report", "{dir}/tiny.mcap"], "tiny.mcap: not a readable MCAP recording"),
    ("report plots folder", ["report", "{good}", "--plots", "{dir}/no/such"], "no such folder"),
    ("report empty window", ["report", "{good}", "--from", "100"], "no messages"),
    ("report table of a calm run", ["report", "{good}", "--table", "5.2"], "the run's is 'none'"),
    ("report table 6.2 of a calm run", ["report", "{good}", "--table", "6.2"], "Table 6.2 is moderate turbulence"),
    ("replay truncated", ["replay", "{truncated}"], "truncated.mcap: not a"),
    ("replay missing", ["replay", "{dir}/none.mcap"], "no such recording"),
    ("replay rate zero", ["replay", "{good}", "--rate", "0"], "must be positive"),
    ("missing scenario", ["run", "no_such_scenario", "--in-process", "--bag", "{dir}/x.mcap"],
     "scenario 'no_such_scenario' not found"),
    ("launch missing scenario", ["launch", "no_such_scenario", "--bag", "{dir}/x.mcap"], "not found"),
    ("run unknown topic", ["run", "hold_light", "--in-process", "--bag", "{dir}/x.mcap", "--topics", "/leader/state",
                           "/leader/stat"], "unknown topic '/leader/stat'"),
]


@pytest.mark.parametrize("case, argv, words", RECORDING_CASES, ids=[c[0] for c in RECORDING_CASES])
def test_bad_recording_input(recording, capsys, case, argv, words):
    before = set(recording.rglob("*"))
    argv = [a.format(truncated=recording / "truncated.mcap", good=recording / "good.mcap", dir=recording)
            for a in argv]
    _check(capsys, argv, words, recording, before)


def test_at_least_25_cases():
    assert len(SCENARIO_CASES) + len(RECORDING_CASES) >= 25


def test_a_recording_of_any_name_is_reported(recording, capsys, tmp_path):
    """`fflight run --bag` takes any file name; the report reads MCAP by content, not by suffix."""
    copy = tmp_path / "run-without-suffix"
    copy.write_bytes((recording / "good.mcap").read_bytes())
    assert main(["report", str(copy), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["duration_s"] > 0.0


ENV_CASES = [
    ("config dir a file", {"FFLIGHT_CONFIG_DIR": str(ROOT / "README.md")}, ["run"], "FFLIGHT_CONFIG_DIR="),
    ("message dir a file", {"FFLIGHT_MSG_DIR": str(ROOT / "README.md")}, ["run"], "FFLIGHT_MSG_DIR="),
    ("message dir empty", {"FFLIGHT_MSG_DIR": "{dir}"}, ["run"], "no message definition"),
    ("message dir empty, launch", {"FFLIGHT_MSG_DIR": "{dir}"}, ["launch"], "no message definition"),
]


@pytest.mark.parametrize("case, env, command, words", ENV_CASES, ids=[c[0] for c in ENV_CASES])
def test_bad_environment(tmp_path, case, env, command, words):
    """The folders the environment names are checked before a run writes anything (a fresh process: the
    message definitions are cached once read)."""
    empty = tmp_path / "empty"
    empty.mkdir()
    exe = Path(sys.executable).parent / "fflight"
    bag = tmp_path / "run.mcap"
    environ = {**os.environ, **{k: v.format(dir=empty) for k, v in env.items()}}
    argv = [str(exe), *command, "hold_light", "--duration", "1", "--bag", str(bag), "--quiet"]
    if command == ["run"]:
        argv.append("--in-process")
    res = subprocess.run(argv, capture_output=True, text=True, env=environ, timeout=120)
    assert res.returncode == 2, res.stderr
    assert res.stderr.count("\n") == 1 and words in res.stderr and "Traceback" not in res.stderr, res.stderr
    assert not bag.exists()
