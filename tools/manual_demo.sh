#!/bin/bash
# make demo-manual: the simulated base drives the paper's manual patterns and prints the odometry.
# Headless by default; rviz opens when a display is present.
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="${ROS_HOME:-$PWD/$build/ros_home}"
rviz=false
[ -n "${DISPLAY:-}" ] && rviz=true
log=$(mktemp)
roslaunch launch/manual_demo.launch rviz:=$rviz 2>&1 | tee "$log"
grep -q 'manual demo: done' "$log"
status=$?
rm -f "$log"
exit $status
