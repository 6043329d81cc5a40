#!/bin/bash
# make test-obstacles: the obstacle map against the simulator's truth over 24 seeded layouts
# (src/omni_system/test/obstacle_map.test; make test runs five). Prints each layout's figures,
# then `N passed, N failed`. Exits non-zero on any failure.
#   SEEDS=0-5 make test-obstacles    only these layouts (or SEEDS=3,7)
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="$PWD/$build/ros_home"
results="$PWD/$build/test_results_obstacles"
rm -rf "$results"
mkdir -p "$ROS_HOME" "$results"
export ROS_TEST_RESULTS_DIR="$results"
seeds=${SEEDS:-0-23}
rostest omni_system obstacle_map.test case:=layouts seeds:="$seeds" > "$results/layouts.log" 2>&1
/usr/bin/python3 tools/test_output.py "$results/omni_system/rosunit-test_obstacle_map_layouts.xml" '^seed|^  |total|no result|Error'
/usr/bin/python3 tools/test_summary.py "$results"
