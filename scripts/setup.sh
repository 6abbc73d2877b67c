#!/usr/bin/env bash
# Idempotent set-up: a venv inside the checkout with the pinned dependencies and the
# package installed editable. A second run with nothing changed only checks a stamp.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/.venv"
stamp="$venv/.fflight-stamp"
want="$(cat "$root/requirements.txt" "$root/setup.py" | sha256sum | cut -d' ' -f1)"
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
pip_install -r "$root/requirements.txt"
pip_install --no-deps --no-build-isolation -e "$root"
# setup.cfg puts the executables in lib/fflight_ros, where `ros2 run` looks on a ROS install;
# in the venv they are also linked into bin/ so they are on the venv's PATH.
for exe in "$venv"/lib/fflight_ros/*; do
  [ -x "$exe" ] && ln -sf "$exe" "$venv/bin/$(basename "$exe")"
done
test -x "$venv/bin/fflight"
"$venv/bin/python" -c "import numpy, scipy, control, yaml, matplotlib, tqdm, mcap, fflight_ros" 
echo "$want" > "$stamp"
