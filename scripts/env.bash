# Source this file to use the built suite from a shell: the venv's Python and
# packages, and the ros2_ws overlay (heli_msgs and the Python packages).
#   source scripts/env.bash
_heli_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export VIRTUAL_ENV="$_heli_root/.venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"
# the ROS wheels are Jazzy's; a sourced ROS install sets its own (rosbag2 writes it in bags)
export ROS_DISTRO="${ROS_DISTRO:-jazzy}"
export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
# shellcheck disable=SC1091
source "$_heli_root/ros2_ws/install/setup.bash"
unset _heli_root
