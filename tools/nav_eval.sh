#!/bin/bash
# make nav-eval: goals planned round 50 seeded random layouts, judged against the truth
# (src/omni_system/test/nav_eval.test; make test runs three). Prints each layout's figures,
# then `N passed, N failed`. Exits non-zero on any failure.
#   SEEDS=0-9 make nav-eval    only these layouts (or SEEDS=3,7)
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="$PWD/$build/ros_home"
results="$PWD/$build/test_results_nav"
rm -rf "$results"
mkdir -p "$ROS_HOME" "$results"
export ROS_TEST_RESULTS_DIR="$results"
seeds=${SEEDS:-0-49}
rostest omni_system nav_eval.test seeds:="$seeds" > "$results/nav_eval.log" 2>&1
/usr/bin/python3 tools/test_output.py "$results/omni_system/rosunit-test_nav_eval.xml" '^layout|total|no result|Error'
# What blocking the floor the camera cannot see costs, on the same layouts (truth only).
rosrun omni_system unknown_floor_cost.py
/usr/bin/python3 tools/test_summary.py "$results"
