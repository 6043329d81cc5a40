#!/bin/bash
# make soak: the whole simulated system (sim.launch, sim_speed 0, no rviz) for SOAK_SIM_SECONDS
# of simulated time (default 3600) with goals round a circuit; tools/soak.py checks that
# memory, the real-time factor and the loop's busy time do not drift. Exits non-zero if they do.
set -u
build=${1:-build}
cd "$(dirname "$0")/.."
# The ROS setup scripts read unset variables: source them with -u off.
set +u
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="${ROS_HOME:-$PWD/$build/ros_home}"
mkdir -p output/soak
roslaunch launch/sim.launch rviz:=false sim_speed:=0 > output/soak/launch.log 2>&1 &
launch=$!
trap 'kill -INT $launch 2>/dev/null; wait $launch 2>/dev/null' EXIT
sleep 5
/usr/bin/python3 tools/soak.py --sim-seconds "${SOAK_SIM_SECONDS:-3600}" | tee output/soak/soak.log
exit "${PIPESTATUS[0]}"
