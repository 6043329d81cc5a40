"""Goal helpers for omni_control's own rostests (the follower's action tests).

omni_control cannot use omni_system.sim_client (omni_system sits above it), so the few
helpers its tests need are here; the lockstep simulator client stays in omni_system.
The test scripts beside this file import it directly: Python puts a script's folder first
on sys.path.
"""
import math

from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseGoal

# actionlib GoalStatus values by name, for failure messages.
GOAL_STATUS_NAMES = {v: k for k, v in GoalStatus.__dict__.items() if isinstance(v, int) and k.isupper()}


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def make_goal(x, y, yaw=0.0, frame='world'):
    """A move_base goal at (x, y, yaw) in `frame`."""
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = frame
    g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
    g.target_pose.pose.orientation.z, g.target_pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return g
