#!/bin/bash
# make latency: the camera -> /cmd_vel latency of the whole simulated system at sim_speed 1,
# measured by latency_probe (omni_control) while a 0.4 m circle runs through the path action.
# On a master of its own, on a free port, so that it runs beside a live simulation. Prints the
# probe's report, first for the baseline (the follower stepping at its 50 Hz only), then for the
# system as launched; every frame's hops go to $LATENCY_CSV (default $build/latency.csv).
#   PATTERN=figure8 make latency    another pattern (any of rosrun omni_control pattern's)
build=${1:-build}
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="${ROS_HOME:-$PWD/$build/ros_home}"
mkdir -p "$ROS_HOME"
csv="${LATENCY_CSV:-$PWD/$build/latency.csv}"
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$port"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT -- "-$pid" 2>/dev/null; done
  sleep 3
  for pid in "${pids[@]}"; do kill -KILL -- "-$pid" 2>/dev/null; done
  pids=()
}
trap cleanup EXIT
# One run: the simulation with the follower's camera steps on or off, the pattern, the probe.
measure() {  # camera_steps csv
  local log="$ROS_HOME/latency_sim.log"
  setsid roslaunch -p "$port" omni_system sim.launch rviz:=false sim_speed:=1 camera_steps:="$1" > "$log" 2>&1 &
  pids+=($!)
  # The follower's action server is up once the whole system is.
  /usr/bin/python3 - > /dev/null 2>&1 <<'PY' || { echo "make latency: the simulation did not come up (log: $log)"; exit 1; }
import sys, rospy, actionlib
from omni_msgs.msg import FollowPathAction
rospy.init_node('latency_wait', anonymous=True)
client = actionlib.SimpleActionClient('/omni_control/follow_path', FollowPathAction)
sys.exit(0 if client.wait_for_server(rospy.Duration(60)) else 1)
PY
  setsid rosrun omni_control latency_probe _report_every:=0 _csv:="$2" > "$ROS_HOME/latency_probe.log" 2>&1 &
  local probe=$!
  sleep 2
  rosrun omni_control pattern "${PATTERN:-circle}" | tail -1
  kill -INT -- "-$probe"
  wait "$probe"
  cat "$ROS_HOME/latency_probe.log"
  cleanup
}
echo "baseline: the follower steps at 50 Hz only, each fix acted on at the next step (camera_steps:=false)"
measure false "${csv%.csv}_baseline.csv"
echo "the system as launched: each frame's fix acted on at a step of its own"
measure true "$csv"
/usr/bin/python3 - "${csv%.csv}_baseline.csv" "$csv" <<'PY'
import csv, sys
def pct(path, p):
    v = sorted(float(r['total_ms']) for r in csv.DictReader(open(path)))
    return v[max(0, -(-len(v) * p // 100) - 1)] if v else float('nan')
for name, p in (('median', 50), ('p99', 99)):
    b, n = pct(sys.argv[1], p), pct(sys.argv[2], p)
    print('camera image -> cmd_vel %s: baseline %.2f ms, now %.2f ms (%.1fx faster)' % (name, b, n, b / n))
PY
echo "every frame's hops: $csv (baseline: ${csv%.csv}_baseline.csv)"
