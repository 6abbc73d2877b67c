"""The checkout is a colcon workspace: `colcon build --base-paths . msg_defs` against the pip-installed
ROS builds fflight_ros (ament_python) and fflight_msgs (rosidl), and the installed tree runs on its own.

What `ros2 run fflight_ros NODE` runs is the executable install/fflight_ros/lib/fflight_ros/NODE with
install/setup.sh sourced (ros2cli itself is not installable here, docs/distributed.md); the test
runs those executables from / so nothing of the checkout is on the path.
"""
import os
import shutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

from fflight_ros.nodes.graph import NODES, RECORDED_TOPICS

from runs import count

ROOT = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent
SOURCES = ("package.xml", "setup.py", "setup.cfg", "resource", "fflight_ros", "config", "msg_defs")


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    """A copy of the package sources, built with colcon into install/ beside them."""
    colcon = VENV_BIN / "colcon"
    if not colcon.exists():
        pytest.fail("colcon is not in the venv (requirements.txt pins it; run scripts/setup.sh)")
    ws = tmp_path_factory.mktemp("ws")
    src = ws / "src"
    src.mkdir()
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", "build", "install", "log")
    for name in SOURCES:
        if (ROOT / name).is_dir():
            shutil.copytree(ROOT / name, src / name, ignore=ignore)
        else:
            shutil.copy2(ROOT / name, src / name)
    env = dict(os.environ, AMENT_PREFIX_PATH=sys.prefix, CMAKE_PREFIX_PATH=sys.prefix,
               PATH=f"{VENV_BIN}{os.pathsep}{os.environ.get('PATH', '')}")
    p = subprocess.run([str(colcon), "--log-base", str(ws / "log"), "build", "--base-paths", ".", "msg_defs",
                        "--build-base", str(ws / "build"), "--install-base", str(ws / "install"),
                        "--cmake-args", "-DBUILD_TESTING=OFF", f"-DPython3_EXECUTABLE={sys.executable}"],
                       cwd=src, env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, (p.stdout + p.stderr)[-3000:]
    return ws / "install"


def _sourced(install: Path, command: str, **kw) -> subprocess.CompletedProcess:
    """``command`` in bash from /, with install/setup.sh sourced over the venv's ROS."""
    env = dict(os.environ, AMENT_PREFIX_PATH=sys.prefix)
    env.pop("FFLIGHT_CONFIG_DIR", None)
    env.pop("FFLIGHT_MSG_DIR", None)
    return subprocess.run(["bash", "-c", f". {install}/setup.sh && cd / && {command}"], env=env,
                          capture_output=True, text=True, **kw)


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


def test_installed_node_refuses_bad_input_in_one_line(workspace):
    p = _sourced(workspace, f"{workspace}/fflight_ros/lib/fflight_ros/leader --ros-args -p scenario:=no_such",
                 timeout=60)
    assert p.returncode == 2
    assert p.stderr.count("\n") == 1 and "scenario 'no_such' not found" in p.stderr and "Traceback" not in p.stderr


def test_installed_tree_launches_a_run(workspace, tmp_path):
    """The installed `fflight launch` starts every node from the install and records every tick."""
    bag = tmp_path / "run.mcap"
    p = _sourced(workspace, f"{workspace}/fflight_ros/lib/fflight_ros/fflight launch es_nominal --duration 1 "
                            f"--bag {bag} > /dev/null", timeout=240)
    assert p.returncode == 0, p.stderr[-2000:]
    from fflight_ros.sim.report import open_recording
    _, messages = open_recording(bag)
    counts = Counter(topic for topic, _, _ in messages())
    assert {t: counts[t] for t in RECORDED_TOPICS} == {t: count(t, 50) for t in RECORDED_TOPICS}
