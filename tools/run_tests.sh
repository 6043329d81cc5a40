#!/bin/bash
# Builds and runs every gtest and rostest of the workspace, then prints one summary
# line `N passed, N failed` counted from the JUnit results. Exits non-zero on any failure.
# setup.bash reads unset variables; enable -u only after sourcing it.
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
# Keep ROS logs and test artefacts inside the build folder.
export ROS_HOME="$PWD/$build/ros_home"
mkdir -p "$ROS_HOME"
rm -rf "$build/test_results"

cmake --build "$build" --target tests -- -j"$(nproc)" || { echo "0 passed, 1 failed"; exit 1; }
# Configure once more: catkin caches the test environment at configure time, and on a first
# build the generated Python messages (lib/python3/dist-packages) did not exist yet then.
cmake "$build" > /dev/null
# One test at a time: rostests each start a master, and timing tests need the cores.
cmake --build "$build" --target run_tests -- -j1 -k
/usr/bin/python3 tools/test_summary.py "$build/test_results"
