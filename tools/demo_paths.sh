#!/bin/bash
# make demo-paths: the paper's manual patterns (line, sideways, diagonal, spin, circle) and a
# square, a figure 8 and a circle while turning, as camera-guided paths on the whole simulated
# system (launch file demo_paths.launch of omni_system). Prints the errors of each against the ground truth and
# writes one plot per pattern into $DEMO_OUTPUT (default output/demo_paths/). Headless and as
# fast as possible by default; with $DISPLAY set rviz opens and the run goes at real time.
#   SIM_SPEED=1 make demo-paths    real time headless
#   PATTERNS="circle square" make demo-paths    only these, in this order
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="${ROS_HOME:-$PWD/$build/ros_home}"
out="${DEMO_OUTPUT:-$PWD/output/demo_paths}"
rviz=false
[ -n "${DISPLAY:-}" ] && rviz=true
if $rviz; then speed=${SIM_SPEED:-1}; else speed=${SIM_SPEED:-0}; fi
mkdir -p "$out"
rm -f "$out"/*.png "$out"/*.csv "$out/summary.txt"
roslaunch omni_system demo_paths.launch rviz:=$rviz sim_speed:="$speed" output_dir:="$out" \
  patterns:="${PATTERNS:-}" 2>&1 | tee "$out/demo.log"
if grep -q '^demo paths: done' "$out/demo.log"; then
  echo "make demo-paths: every pattern succeeded; plots and summary in $out"
  exit 0
fi
echo "make demo-paths: FAILED (log: $out/demo.log)"
exit 1
