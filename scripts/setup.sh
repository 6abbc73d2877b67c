#!/usr/bin/env bash
# Idempotent set-up: a venv inside the checkout with the pinned dependencies and the
# package installed editable. A second run with nothing changed only checks a stamp.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/.venv"
stamp="$venv/.fflight-stamp"
want="$(cat "$root/requirements.txt" "$root/requirements-ros.txt" "$root/setup.py" "$0" \
        "$root"/msg_defs/CMakeLists.txt "$root"/msg_defs/pip_ros_targets.cmake "$root"/msg_defs/package.xml "$root"/msg_defs/msg/*.msg \
        "$root"/msg_defs/tf2_msgs/CMakeLists.txt "$root"/msg_defs/tf2_msgs/package.xml "$root"/msg_defs/tf2_msgs/msg/*.msg \
        | sha256sum | cut -d' ' -f1)"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] && [ -x "$venv/bin/fflight" ]; then
  exit 0
fi
echo "setting up $venv ..." >&2
python3 -m venv "$venv"
pip_install() {
  # the machine's pip config names extra local indexes that may be absent: drop those warnings only
  local log status=0
  log="$("$venv/bin/python" -m pip install --quiet --disable-pip-version-check "$@" 2>&1)" || status=$?
  printf '%s\n' "$log" | grep -v "^WARNING: Location" >&2 || true
  return $status
}
pip_install -r "$root/requirements.txt" -r "$root/requirements-ros.txt"
pip_install --no-deps --no-build-isolation -e "$root"
# setup.cfg puts the executables in lib/fflight_ros, where `ros2 run` looks on a ROS install;
# in the venv they are also linked into bin/ so they are on the venv's PATH.
for exe in "$venv"/lib/fflight_ros/*; do
  [ -x "$exe" ] && ln -sf "$exe" "$venv/bin/$(basename "$exe")"
done
test -x "$venv/bin/fflight"
# the message packages: fflight_msgs (msg_defs/) and, as the pip wheels ship none, tf2_msgs
# (msg_defs/tf2_msgs/, its TFMessage alone): rosidl builds against the pip-installed ROS, installed
# into the venv prefix (their libraries land in .venv/lib, which the ROS wheels' bootstrapper puts
# on LD_LIBRARY_PATH; their Python packages in the venv's site-packages)
build_messages() {
  local name="$1" src="$2" build="$venv/build/$1" log="$venv/build/$1.log"
  rm -rf "$build"
  mkdir -p "$build"
  if ! (export AMENT_PREFIX_PATH="$venv" CMAKE_PREFIX_PATH="$venv" PATH="$venv/bin:$PATH"
        cmake -S "$src" -B "$build" -DCMAKE_INSTALL_PREFIX="$venv" -DBUILD_TESTING=OFF \
              -DPython3_EXECUTABLE="$venv/bin/python" \
        && cmake --build "$build" -j "$(nproc)" && cmake --install "$build") > "$log" 2>&1; then
    tail -n 30 "$log" >&2
    echo "setup: building $name ($src) failed (full log: $log)" >&2
    exit 1
  fi
}
echo "building fflight_msgs and tf2_msgs (about two minutes) ..." >&2
build_messages fflight_msgs "$root/msg_defs"
build_messages tf2_msgs "$root/msg_defs/tf2_msgs"
"$venv/bin/python" -c "import numpy, scipy, control, yaml, matplotlib, tqdm, mcap, rosbags, rclpy, fflight_msgs.msg, tf2_msgs.msg, foxglove, fflight_ros" 
echo "$want" > "$stamp"
