# Source this file (bash): the ROS 2 Kilted of this checkout's venv (pip wheels, `make setup`) as the
# underlay of a colcon workspace, where a ROS install would have `source /opt/ros/kilted/setup.bash`.
_fflight_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -x "$_fflight_root/.venv/bin/python" ]; then
  echo "pip-ros.sh: no venv in $_fflight_root (run \`make setup\` there first)" >&2
  unset _fflight_root
  return 2
fi
. "$_fflight_root/.venv/bin/activate"
export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
unset _fflight_root
