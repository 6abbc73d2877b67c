"""The fflight command line: JSON contracts and one-line errors with exit status 2."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fflight_ros.cli import main

ROOT = Path(__file__).resolve().parents[1]
TRIM_KEYS = {"alpha_deg", "theta_deg", "elevator_deg", "aileron_deg", "rudder_deg", "beta_deg",
             "phi_deg", "thrust_kN", "diff_thrust_kN", "fuel_flow_kg_s"}


def _run(capsys, *argv):
    rc = main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_trim_json(capsys):
    rc, out, _ = _run(capsys, "trim", "--json")
    assert rc == 0 and TRIM_KEYS <= set(json.loads(out))
    rc, out, _ = _run(capsys, "trim", "--eta", "1.5", "--zeta", "0", "--json")
    data = json.loads(out)
    assert rc == 0 and TRIM_KEYS <= set(data) and data["thrust_kN"] < 175.0


def test_wake_and_linearize_json(capsys):
    rc, out, _ = _run(capsys, "wake", "--eta", "1", "--zeta", "0", "--json")
    assert rc == 0 and set(json.loads(out)) == {"dCL", "dCD", "dCY", "dCl", "dCm", "dCn"}
    rc, out, _ = _run(capsys, "linearize", "--json")
    modes = json.loads(out)
    assert rc == 0 and {"short_period", "phugoid", "dutch_roll", "roll", "spiral"} <= set(modes)
    assert all(len(p) == 2 for v in modes.values() for p in v)


@pytest.mark.parametrize("argv, needle", [
    (["trim", "--condition", "7"], "trim condition '7' unknown"),
    (["trim", "--eta", "nan"], "must be finite"),
    (["trim", "--eta", "abc"], "not a number"),
    (["trim", "--zeta", "0.1"], "--zeta needs --eta"),
    (["wake", "--eta", "0.3927", "--zeta", "0"], "inside the leader's vortex core"),
    (["wake", "--eta", "50", "--zeta", "0"], "eta = 50 out of range"),
    (["trim", "--eta", "1", "--mode", "flaps"], "formation trim mode 'flaps' unknown"),
    (["trim", "--fix", "beta_deg"], "NAME=VALUE"),
    (["trim", "--fix", "gamma_deg=1", "--fix", "beta_deg=0"], "unknown trim variable 'gamma_deg'"),
    (["wake-map", "--points", "2"], "--points must be between"),
    (["wake-map", "--out", "/nonexistent/dir/x.png"], "no such folder"),
    (["frobnicate"], "invalid choice"),
    (["launch", "no_such_scenario"], "scenario 'no_such_scenario' not found"),
    (["launch", "es_nominal", "--mode", "fastest"], "invalid choice"),
    (["launch", "es_nominal", "--seed", "-3"], "--seed must be >= 0"),
    (["launch", "es_nominal", "--bag", "/nonexistent/dir/run.mcap"], "no such folder"),
    (["launch", "es_nominal", "--nodes", "leader,pilot"], "--nodes: unknown node 'pilot'"),
    (["launch", "es_nominal", "--nodes", "leader", "--composed"], "exclude each other"),
    (["replay", "/nonexistent/run.mcap"], "no such recording"),
    (["replay", str(ROOT / "README.md"), "--rate", "0"], "must be positive"),
    (["replay", str(ROOT / "README.md")], "not a readable MCAP recording"),
    (["topic", "echo"], "name the topic"),
    (["bench", "--kills", "0"], "--kills must be at least 1"),
    (["bench", "--kills", "2", "--soak"], "--kills excludes --soak"),
])
def test_bad_input_one_line_exit_2(capsys, argv, needle):
    rc, out, err = _run(capsys, *argv)
    assert rc == 2
    assert err.count("\n") == 1 and needle in err and "Traceback" not in err


def test_bad_config_file(tmp_path, capsys):
    import shutil
    cfg = tmp_path / "config"
    shutil.copytree(ROOT / "config", cfg)
    text = (cfg / "airframe.yaml").read_text().replace("mass_kg: 288770.0", "mass_kg: -5.0")
    (cfg / "airframe.yaml").write_text(text)
    rc, _, err = _run(capsys, "--config-dir", str(cfg), "trim")
    assert rc == 2 and "'mass_kg' = -5 out of range" in err and err.count("\n") == 1


def test_console_script_runs():
    exe = Path(sys.executable).parent / "fflight"
    res = subprocess.run([str(exe), "wake", "--eta", "0.39", "--zeta", "0"], capture_output=True, text=True)
    assert res.returncode == 2 and res.stderr.startswith("fflight: error:") and res.stdout == ""


def test_wake_map_png(tmp_path, capsys):
    out = tmp_path / "w.png"
    rc, _, _ = _run(capsys, "wake-map", "--out", str(out), "--points", "21")
    assert rc == 0 and out.read_bytes()[:4] == b"\x89PNG"
    assert list(tmp_path.iterdir()) == [out]  # nothing half-written left beside it


def test_trim_map_png(tmp_path, capsys):
    out = tmp_path / "t.png"
    rc, _, _ = _run(capsys, "trim-map", "--out", str(out), "--points", "7", "--quiet")
    assert rc == 0 and out.read_bytes()[:4] == b"\x89PNG"


def test_run_records_only_the_topics_named(tmp_path, capsys):
    """`fflight run --topics`: those topics and /clock, message for message the full recording's, with
    the report; the rosbag2 metadata lists what is in the file."""
    import yaml

    from fflight_ros.sim.report import SUMMARY_TOPICS, read_topics, recording_metadata
    full, some = tmp_path / "full.mcap", tmp_path / "some.mcap"
    args = ["run", "maneuver_rudder_cf", "--in-process", "--duration", "4", "--quiet", "--json"]
    assert main([*args, "--bag", str(full)]) == 0
    capsys.readouterr()
    assert main([*args, "--bag", str(some), "--topics", *reversed(SUMMARY_TOPICS)]) == 0
    assert json.loads(capsys.readouterr().out)["duration_s"] > 3.9
    a, b = read_topics(full), read_topics(some)
    assert set(b) - {"__metadata__"} == set(SUMMARY_TOPICS)
    for topic in SUMMARY_TOPICS:
        for key, values in a[topic][1].items():
            assert (values == b[topic][1][key]).all(), (topic, key)
    info = yaml.safe_load(recording_metadata(some)["rosbag2"]["serialized_metadata"])
    listed = [t["topic_metadata"]["name"] for t in info["topics_with_message_count"]]
    assert listed == ["/clock", *SUMMARY_TOPICS]


def test_a_reader_that_leaves_gets_no_traceback():
    """`fflight trim | head -1`: the pipe closes under the print; no traceback, the shell's status for
    SIGPIPE."""
    r, w = os.pipe()
    os.close(r)         # the reader has already gone: the first write fails
    done = subprocess.run([sys.executable, "-m", "fflight_ros.cli", "trim"], stdout=w, stderr=subprocess.PIPE,
                          text=True, cwd=ROOT)
    os.close(w)
    assert done.returncode == 141 and done.stderr == ""
