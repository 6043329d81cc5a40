#!/bin/bash
# make test-paths: every row of issue 17's table (src/omni_system/test/path_table.test, one
# pattern a run) through the whole simulated system; `make test` runs two of them. Prints each
# row's figures, then `N passed, N failed`. Exits non-zero on any failure.
#   PATTERNS="circle figure8" make test-paths    only these rows
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="$PWD/$build/ros_home"
results="$PWD/$build/test_results_paths"
rm -rf "$results"
mkdir -p "$ROS_HOME" "$results"
export ROS_TEST_RESULTS_DIR="$results"
for pattern in ${PATTERNS:-circle circle_spin square figure8 sideways diagonal}; do
  echo "=== $pattern ==="
  rostest omni_system path_table.test pattern:="$pattern" > "$results/$pattern.log" 2>&1
  # The row's figures and verdicts, from the test's output kept in its JUnit file.
  /usr/bin/python3 tools/test_output.py "$results/omni_system/rosunit-test_path_$pattern.xml" 'distance RMS|<=|result:|no result|Error'
done
/usr/bin/python3 tools/test_summary.py "$results"
