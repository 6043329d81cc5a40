#!/bin/bash
# make demo: the paper's seed experiment on the whole simulated system (launch/seed_demo.launch):
# the simulated camera (1.83 m, 45.47 deg, 320x240), the tracker, the fusion and the PID
# follower drive the robot from (0, 1.2) to (0.40, 2.00). Prints progress and the final errors,
# writes a plot and a rosbag into $DEMO_OUTPUT (default output/demo/), and exits 0 when the goal
# is reached. Headless by default; with $DISPLAY set rviz opens, the run goes at real time and
# rviz stays open $DEMO_HOLD seconds (default 15) after the result.
#   SIM_SPEED=1 make demo      real time headless (default: 0, as fast as the CPU allows)
#   DEMO_BAG_IMAGES=true       also record /camera/image_raw
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="${ROS_HOME:-$PWD/$build/ros_home}"
out="${DEMO_OUTPUT:-$PWD/output/demo}"
rviz=false
[ -n "${DISPLAY:-}" ] && rviz=true
if $rviz; then speed=${SIM_SPEED:-1}; hold=${DEMO_HOLD:-15}; else speed=${SIM_SPEED:-0}; hold=${DEMO_HOLD:-0}; fi
mkdir -p "$out"
rm -f "$out/result.txt"
roslaunch launch/seed_demo.launch rviz:=$rviz sim_speed:="$speed" hold:="$hold" output_dir:="$out" \
  bag_images:="${DEMO_BAG_IMAGES:-false}" 2>&1 | tee "$out/demo.log"
if [ ! -f "$out/result.txt" ]; then
  echo "make demo: FAILED: the monitor wrote no result (see $out/demo.log)"
  exit 1
fi
status=$(sed -n 's/^status: //p' "$out/result.txt")
if [ "$status" = reached ]; then
  echo "make demo: goal reached; plot, rosbag and log in $out"
  exit 0
fi
echo "make demo: FAILED: $status (log: $out/demo.log)"
exit 1
