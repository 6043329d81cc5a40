#!/bin/bash
# make test-kinematics: calibrate_kinematics on simulated robots with wrong wheels (every
# radius and l within 0.5 % of the truth, odometry over the pattern at least five times
# better): `make test`'s robot, and one with the errors the other way. Prints the figures,
# then `N passed, N failed`. Exits non-zero on any failure.
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="$PWD/$build/ros_home"
results="$PWD/$build/test_results_kinematics"
rm -rf "$results"
mkdir -p "$ROS_HOME" "$results"
export ROS_TEST_RESULTS_DIR="$results"
run() {
  local case=$1
  shift
  echo "=== $case ==="
  rostest omni_system kinematic_calibration.test case:="$case" "$@" > "$results/$case.log" 2>&1
  # The figures, from the test's output kept in its JUnit file.
  /usr/bin/python3 tools/test_output.py "$results/omni_system/rosunit-test_kinematic_calibration_$case.xml" '(round|converged|NOT|wheel_|l:|odometry|/odom|calibrate_kinematics|no result)' --match
}
run full
run other_way true_wheel_radius_scale:="[0.97, 1.02, 0.96, 1.04]" true_wheel_distance:=0.1455
/usr/bin/python3 tools/test_summary.py "$results"
