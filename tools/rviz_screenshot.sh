#!/bin/bash
# A screenshot of rviz on the simulated system: the obstacle map over the floor, the costmap,
# the simulator's truth obstacles and the segmentation image, with the robot driving round the
# obstacles of a YAML file. On a virtual display of its own (Xvfb picks a free one).
#   tools/rviz_screenshot.sh [BUILD] [OUT.png] [OBSTACLES.yaml]
build=${1:-build}
cd "$(dirname "$0")/.."
out=${2:-output/rviz_obstacles.png}
obstacles=${3:-$PWD/src/omni_sim/config/obstacles_example.yaml}
# shellcheck disable=SC1091
source "$build/devel/setup.bash"
set -u
export ROS_HOME="$PWD/$build/ros_home"
mkdir -p "$ROS_HOME" "$(dirname "$out")"
fifo=$(mktemp -u)
mkfifo "$fifo"
Xvfb -displayfd 5 -screen 0 1600x1000x24 -nolisten tcp 5> "$fifo" &
xvfb=$!
read -r display < "$fifo"
rm -f "$fifo"
export DISPLAY=":$display" LIBGL_ALWAYS_SOFTWARE=1
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$port"
roslaunch -p "$port" launch/sim.launch rviz:=true obstacles:="$obstacles" goal_x:=0.0 goal_y:=2.9 \
  > "$ROS_HOME/rviz_screenshot.log" 2>&1 &
launch=$!
# The floor learned (2 s), the obstacles placed, the robot on its way round them.
sleep "${WAIT_S:-25}"
import -window root "$out"
kill -INT "$launch"
wait "$launch" 2> /dev/null
kill "$xvfb"
echo "rviz screenshot: $out"
