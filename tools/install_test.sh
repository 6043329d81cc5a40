#!/bin/bash
# make install-test: the committed tree, cloned clean, installed to a fresh prefix; then, in a
# shell that sources only that prefix's setup.bash, `roslaunch omni_system sim.launch` must
# drive the robot to the seed goal (0.4, 2.0), judged on /sim/ground_truth by the installed
# check_goal.py within INSTALL_TEST_TIMEOUT wall seconds (default 180).
#   JOBS=1 make install-test      build with one job
#   KEEP=1 make install-test      keep the clone and the prefix (also kept on failure)
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d /tmp/omni_install_test.XXXXXX)
prefix=$(mktemp -d /tmp/omni_install_prefix.XXXXXX)
echo "install-test: clone in $work/repo, prefix $prefix"
git clone -q . "$work/repo"
make -C "$work/repo" install PREFIX="$prefix" JOBS="${JOBS:-$(nproc)}" > "$work/install.log" 2>&1 || {
  tail -30 "$work/install.log"; echo "install-test: FAILED: make install (log: $work/install.log)"; exit 1; }

# Nothing of the clone or of this shell's ROS environment: only the prefix (and the system).
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
set +e
env -i HOME="$HOME" PATH=/usr/bin:/bin LANG=C.UTF-8 TIMEOUT="${INSTALL_TEST_TIMEOUT:-180}" \
    ROS_HOME="$work/ros_home" ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 \
    /bin/bash --noprofile --norc -c '
  source "$1/setup.bash"
  cd "$2"   # not the repository: nothing may come from a source tree
  roslaunch -p "$3" omni_system sim.launch rviz:=false goal_x:=0.4 goal_y:=2.0 > launch.log 2>&1 &
  launch=$!
  rosrun omni_system check_goal.py --x 0.4 --y 2.0 --timeout "$TIMEOUT"
  rc=$?
  kill -INT "$launch"; wait "$launch"
  case "$(rospack find omni_system)" in "$1"/*) ;; *) echo "omni_system not from the prefix"; rc=1;; esac
  exit $rc' install-test "$prefix" "$work" "$port"
rc=$?
set -e
if [ "$rc" -ne 0 ]; then
  tail -20 "$work/launch.log" || true
  echo "install-test: FAILED (clone, logs and prefix kept: $work, $prefix)"
  exit 1
fi
if find "$prefix/share" -newer "$work/install.log" -type f | grep -q .; then
  echo "install-test: FAILED: the run wrote into $prefix/share:"; find "$prefix/share" -newer "$work/install.log" -type f
  exit 1
fi
[ "${KEEP:-0}" = 1 ] || rm -rf "$work" "$prefix"
echo "install-test: passed: sim.launch from the install space reached the goal"
