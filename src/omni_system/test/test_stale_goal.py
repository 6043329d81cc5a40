#!/usr/bin/env python3
"""rostest: private parameters left on a long-running master start nothing.

/follower/goal_x, goal_y and goal_yaw (a goal well inside the workspace and the camera's view)
are set before sim.launch starts, with no goal arguments. Every node of sim.launch clears its
private namespace (clear_params), so the follower must not run that goal: over SIM_SECONDS of
simulated time the ground truth stays within NO_MOTION and no non-zero /cmd_vel goes out, and
the stale parameters are gone.
"""
import math
import os
import threading
import time
import unittest

import roslaunch
import rospkg
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

SIM_LAUNCH = os.path.join(rospkg.RosPack().get_path('omni_system'), 'launch', 'sim.launch')
STALE = {'/follower/goal_x': 0.3, '/follower/goal_y': 1.8, '/follower/goal_yaw': 0.5}
SIM_SECONDS = 4.0
NO_MOTION = 0.001  # m; the simulated base at rest drifts < 1 um


class StaleGoalTest(unittest.TestCase):
    def test_stale_goal_parameters_do_not_move_the_robot(self):
        rospy.init_node('test_stale_goal')
        for name, value in STALE.items():
            rospy.set_param(name, value)
        lock = threading.Lock()
        truth, commands = [], []

        def on_truth(msg):
            with lock:
                truth.append((msg.header.stamp.to_sec(), msg.pose.pose.position.x, msg.pose.pose.position.y))

        def on_cmd(msg):
            with lock:
                commands.append((msg.linear.x, msg.linear.y, msg.angular.z))

        rospy.Subscriber('/sim/ground_truth', Odometry, on_truth, queue_size=1000)
        rospy.Subscriber('/cmd_vel', Twist, on_cmd, queue_size=1000)

        uuid = roslaunch.rlutil.get_or_generate_uuid(None, False)
        launch = roslaunch.parent.ROSLaunchParent(
            uuid, [(os.path.normpath(SIM_LAUNCH), ['rviz:=false', 'sim_speed:=0.0'])])
        launch.start()
        try:
            end = time.monotonic() + 60.0
            while time.monotonic() < end:
                with lock:
                    span = truth[-1][0] - truth[0][0] if truth else 0.0
                if span >= SIM_SECONDS:
                    break
                time.sleep(0.1)
            with lock:
                samples, sent = list(truth), list(commands)
            self.assertTrue(samples, 'no /sim/ground_truth')
            self.assertGreaterEqual(samples[-1][0] - samples[0][0], SIM_SECONDS,
                                    'the simulation did not run %.1f s' % SIM_SECONDS)
            x0, y0 = samples[0][1], samples[0][2]
            moved = max(math.hypot(x - x0, y - y0) for _, x, y in samples)
            print('ground truth: %d samples over %.2f s, moved %.6f m; %d /cmd_vel messages'
                  % (len(samples), samples[-1][0] - samples[0][0], moved, len(sent)), flush=True)
            self.assertLess(moved, NO_MOTION, 'the robot moved: a stale goal ran')
            nonzero = [c for c in sent if any(v != 0.0 for v in c)]
            self.assertEqual(nonzero, [], 'non-zero /cmd_vel sent')
            for name in STALE:
                self.assertFalse(rospy.has_param(name), '%s is still on the master' % name)
        finally:
            launch.shutdown()


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_stale_goal', StaleGoalTest)
