#!/bin/bash
# make latency: the camera -> /cmd_vel latency of the whole simulated system at sim_speed 1,
# measured by latency_probe (omni_control) while a 0.4 m circle runs through the path action.
# On a master of its own, on a free port, so that it runs beside a live simulation. Prints the
# probe's report; every frame's hops go to $LATENCY_CSV (default $build/latency.csv).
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
log="$ROS_HOME/latency_sim.log"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT -- "-$pid" 2>/dev/null; done
  sleep 3
  for pid in "${pids[@]}"; do kill -KILL -- "-$pid" 2>/dev/null; done
}
trap cleanup EXIT
setsid roslaunch -p "$port" omni_system sim.launch rviz:=false sim_speed:=1 > "$log" 2>&1 &
pids+=($!)
# The follower's action server is up once the whole system is.
/usr/bin/python3 - 2>/dev/null <<'PY' || { echo "make latency: the simulation did not come up (log: $log)"; exit 1; }
import sys, time, rospy, actionlib
from omni_msgs.msg import FollowPathAction
rospy.init_node('latency_wait', anonymous=True)
client = actionlib.SimpleActionClient('/omni_control/follow_path', FollowPathAction)
sys.exit(0 if client.wait_for_server(rospy.Duration(60)) else 1)
PY
setsid rosrun omni_control latency_probe _report_every:=0 _csv:="$csv" > "$ROS_HOME/latency_probe.log" 2>&1 &
probe=$!
sleep 2
rosrun omni_control pattern "${PATTERN:-circle}" | tail -1
kill -INT -- "-$probe"
wait "$probe"
cat "$ROS_HOME/latency_probe.log"
echo "every frame's hops: $csv"
