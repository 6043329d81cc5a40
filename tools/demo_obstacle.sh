#!/bin/bash
# make demo-obstacle: the seed run with a box midway on the seed line (launch/demo_obstacle.launch).
# Prints the figures, writes the plot into $DEMO_OUTPUT (default output/demo_obstacle/), exits 0
# when the robot got round the box to the goal it was given with no contact.
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="${ROS_HOME:-$PWD/$build/ros_home}"
out="${DEMO_OUTPUT:-$PWD/output/demo_obstacle}"
mkdir -p "$out"
rm -f "$out/result.txt"
roslaunch launch/demo_obstacle.launch sim_speed:="${SIM_SPEED:-1}" output_dir:="$out" 2>&1 | tee "$out/demo.log" |
  grep --line-buffered -E "obstacle demo:|ERROR|FATAL"
status=$(sed -n 's/^status: //p' "$out/result.txt" 2>/dev/null)
if [ "$status" = reached ]; then
  echo "make demo-obstacle: round the box; plot in $out/demo_obstacle.png"
  exit 0
fi
echo "make demo-obstacle: FAILED: ${status:-no result} (log: $out/demo.log)"
exit 1
