"""A ROS user's workspace: this repository cloned into src/, built with the README's colcon command,
the installed tree run on its own, over the pip-installed ROS of this checkout's venv as the underlay
(scripts/pip-ros.sh, what the README says to source where /opt/ros/kilted/setup.bash is not there).

What `ros2 run fflight_ros NODE` runs is the executable install/fflight_ros/lib/fflight_ros/NODE with
install/setup.bash sourced (ros2cli itself is not installable here, docs/distributed.md); the test
runs those executables from / so nothing of the checkout is on the path.
"""
import os
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

from fflight_ros.nodes.graph import NODES, RECORDED_TOPICS

from runs import count

ROOT = Path(__file__).resolve().parents[1]
UNDERLAY = f"source {ROOT}/scripts/pip-ros.sh"


def _readme_workspace() -> list[str]:
    """The command lines of the README's "In a ROS 2 workspace" block, comments cut."""
    text = (ROOT / "README.md").read_text()
    block = re.search(r"## In a ROS 2 workspace\n.*?```\n(.*?)```", text, re.S)
    assert block, "README.md has no 'In a ROS 2 workspace' block"
    return [line.split("  #")[0].strip() for line in block.group(1).splitlines() if line.strip()]


def _command(prefix: str) -> str:
    lines = [line for line in _readme_workspace() if line.startswith(prefix)]
    assert len(lines) == 1, f"README: one '{prefix}...' line expected, found {lines}"
    return lines[0]


def _bash(script: str, **kw) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("FFLIGHT_CONFIG_DIR", "FFLIGHT_MSG_DIR", "VIRTUAL_ENV")}
    return subprocess.run(["bash", "-c", script], env=env, capture_output=True, text=True, **kw)


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    """A workspace with this repository cloned at src/fflight_ros, built as the README says."""
    ws = tmp_path_factory.mktemp("ws")
    (ws / "src").mkdir()
    clone = subprocess.run(["git", "clone", "--quiet", str(ROOT), str(ws / "src" / "fflight_ros")],
                           capture_output=True, text=True, timeout=120)
    assert clone.returncode == 0, clone.stderr
    build = _command("colcon build")
    p = _bash(f"{UNDERLAY} && cd {ws} && {build}", timeout=900)
    assert p.returncode == 0, (p.stdout + p.stderr)[-3000:]
    return ws / "install"


def _sourced(install: Path, command: str, **kw) -> subprocess.CompletedProcess:
    """``command`` in bash from /, the underlay and the workspace's install/setup.bash sourced."""
    source = _command("source install/").replace("install/", f"{install}/", 1)
    return _bash(f"{UNDERLAY} && {source} && cd / && {command}", **kw)


def test_the_readme_builds_both_packages_of_the_clone(workspace):
    assert _command("colcon build") == "colcon build --base-paths src src/fflight_ros/msg_defs"
    assert (workspace / "fflight_msgs" / "share" / "fflight_msgs" / "package.xml").is_file()
    assert (workspace / "setup.bash").is_file()


def test_every_node_is_an_executable_where_ros2_run_looks(workspace):
    lib = workspace / "fflight_ros" / "lib" / "fflight_ros"
    for name in (*NODES, "composed", "player", "fflight"):
        assert os.access(lib / name, os.X_OK), f"{name} missing in {lib}"
    share = workspace / "fflight_ros" / "share"
    assert (share / "ament_index" / "resource_index" / "packages" / "fflight_ros").is_file()
    assert (share / "fflight_ros" / "package.xml").is_file()
    installed = sorted(p.name for p in (workspace / "fflight_msgs" / "share" / "fflight_msgs" / "msg").glob("*.msg"))
    assert installed == sorted(p.name for p in (ROOT / "msg_defs" / "msg").glob("*.msg"))


def test_installed_tree_finds_its_own_code_config_and_messages(workspace):
    p = _sourced(workspace, f"{sys.executable} -c 'import rclpy, fflight_ros, fflight_msgs.msg; "
                            "from fflight_ros.config import config_dir; from fflight_ros.sim.messages import msg_dir; "
                            "print(fflight_ros.__file__, fflight_msgs.msg.__file__, config_dir(), msg_dir())'",
                 timeout=60)
    assert p.returncode == 0, p.stderr
    paths = p.stdout.split()
    assert len(paths) == 4 and all(path.startswith(str(workspace)) for path in paths), p.stdout


@pytest.mark.parametrize("node", [*NODES, "composed", "player"])
def test_every_installed_node_starts(workspace, node):
    """Each executable gets as far as its own check of the run's parameters: rclpy, the messages and the
    package's config all found from the install, then the one-line complaint, exit 2."""
    p = _sourced(workspace, f"{workspace}/fflight_ros/lib/fflight_ros/{node} --ros-args -p scenario:=no_such",
                 timeout=120)
    assert p.returncode == 2, p.stderr
    want = "parameter 'bag'" if node == "player" else "scenario 'no_such' not found"
    assert p.stderr.count("\n") == 1 and want in p.stderr and "Traceback" not in p.stderr, p.stderr


def _hidden_messages(tmp_path) -> str:
    """A PYTHONPATH on which fflight_msgs cannot be imported (as in a workspace built without it)."""
    shadow = tmp_path / "shadow" / "fflight_msgs"
    shadow.mkdir(parents=True)
    (shadow / "__init__.py").write_text("raise ImportError('fflight_msgs hidden by the test')\n")
    return f"PYTHONPATH={shadow.parent}:$PYTHONPATH"


def test_a_node_without_fflight_msgs_says_how_to_build_it(workspace, tmp_path):
    p = _sourced(workspace, f"{_hidden_messages(tmp_path)} {workspace}/fflight_ros/lib/fflight_ros/leader "
                            "--ros-args -p scenario:=es_nominal", timeout=120)
    assert p.returncode == 2, p.stderr
    assert p.stderr.count("\n") == 1 and "Traceback" not in p.stderr
    assert "fflight_msgs is not built" in p.stderr and _command("colcon build") in p.stderr


def test_launch_without_fflight_msgs_says_how_to_build_it(workspace, tmp_path):
    bag = tmp_path / "run.mcap"
    p = _sourced(workspace, f"{_hidden_messages(tmp_path)} {workspace}/fflight_ros/lib/fflight_ros/fflight launch "
                            f"es_nominal --duration 2 --bag {bag}", timeout=120)
    assert p.returncode == 2, p.stderr
    assert p.stderr.count("\n") == 1 and "fflight_msgs is not built" in p.stderr
    assert not bag.exists()


def test_installed_tree_launches_a_run(workspace, tmp_path):
    """The installed `fflight launch` starts every node from the install and records every tick."""
    bag = tmp_path / "run.mcap"
    p = _sourced(workspace, f"{workspace}/fflight_ros/lib/fflight_ros/fflight launch es_nominal --duration 2 "
                            f"--bag {bag} > /dev/null", timeout=240)
    assert p.returncode == 0, p.stderr[-2000:]
    from fflight_ros.sim.report import open_recording
    _, messages = open_recording(bag)
    counts = Counter(topic for topic, _, _ in messages())
    assert {t: counts[t] for t in RECORDED_TOPICS} == {t: count(t, 100) for t in RECORDED_TOPICS}
