#!/usr/bin/env python3
"""rostest: the paper's straight run under PID feedback, on ground truth, at sim_speed 1 and 0.

The follower gets the simulated ground truth as its pose, so this measures the follower and
the base, not the camera. Bars (issue 5): it ends within 2 mm and 0.3 deg of the goal and is
never more than 5 mm off the straight line. The goal is sent while this test holds the
simulator (a lockstep client), so both runs start it at the same simulated instant and
must agree to 1 µm (floating-point reassociation only).
"""
import math
import subprocess
import threading
import time
import unittest

import roslib.packages
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from nav_msgs.msg import Odometry, Path

from omni_system.sim_client import SimClient, make_goal, pose_of, wait_while_active, move_base_client

CONTROL_LOOP = roslib.packages.find_node('omni_control', 'control_loop_node')[0]
FOLLOWER = roslib.packages.find_node('omni_control', 'follower_node')[0]
START, GOAL = (0.0, 1.2), (0.40, 2.00)


def off_line(x, y):
    dx, dy = GOAL[0] - START[0], GOAL[1] - START[1]
    length = math.hypot(dx, dy)
    s = max(0.0, min(length, ((x - START[0]) * dx + (y - START[1]) * dy) / length))
    return math.hypot(x - START[0] - s * dx / length, y - START[1] - s * dy / length)


class StraightRun(unittest.TestCase):
    def run_once(self, client, speed):
        rospy.set_param('/control_loop/sim_speed', speed)
        client.reset()
        truth = []
        lock = threading.Lock()

        def on_truth(msg):
            with lock:
                truth.append((msg.header.stamp.to_sec(),) + pose_of(msg))
        sub = rospy.Subscriber('/sim/ground_truth', Odometry, on_truth, tcp_nodelay=True)
        planned = []
        path_sub = rospy.Subscriber('/omni_control/planned_path', Path, lambda m: planned.append(m))
        procs = [subprocess.Popen([CONTROL_LOOP, '__name:=control_loop']),
                 subprocess.Popen([FOLLOWER, '__name:=follower'])]
        try:
            t = client.register(until=0.5)
            action = move_base_client()
            action.send_goal(make_goal(*GOAL, frame='map'))
            while action.get_state() == GoalStatus.PENDING and not rospy.is_shutdown():
                time.sleep(0.01)  # simulated time is held: poll by wall time
            self.assertEqual(action.get_state(), GoalStatus.ACTIVE)
            t_goal = t
            client.release()
            wall_end = time.monotonic() + 60  # for the goal and the rest after it
            state, text = wait_while_active(action, 60)
            with lock:
                t_done = truth[-1][0]
            # Half a second of simulated time at rest after the result.
            while time.monotonic() < wall_end:
                with lock:
                    if truth[-1][0] >= t_done + 0.5:
                        break
                time.sleep(0.01)
            with lock:
                log = list(truth)
            return state, text, log, t_goal, t_done, planned
        finally:
            sub.unregister()
            path_sub.unregister()
            for p in procs:
                p.terminate()
            for p in procs:
                p.wait(timeout=10)

    def check_run(self, state, text, log, t_goal, t_done, planned, label):
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        final = log[-1]
        err = math.hypot(final[1] - GOAL[0], final[2] - GOAL[1])
        yaw_err = abs(math.remainder(final[3], 2 * math.pi))
        worst_line = max(off_line(s[1], s[2]) for s in log if s[0] >= t_goal)
        print(f'[{label}] {text}; at rest: {err * 1e3:.2f} mm, {math.degrees(yaw_err):.3f} deg off; '
              f'max {worst_line * 1e3:.2f} mm off the line; time to goal {t_done - t_goal:.2f} s', flush=True)
        self.assertLess(err, 0.002)
        self.assertLess(math.degrees(yaw_err), 0.3)
        self.assertLess(worst_line, 0.005)
        self.assertTrue(planned, 'no planned path published')
        p = planned[-1].poses
        self.assertEqual(planned[-1].header.frame_id, 'world')
        self.assertAlmostEqual(p[0].pose.position.y, START[1], delta=0.002)
        self.assertAlmostEqual(p[-1].pose.position.x, GOAL[0], delta=1e-6)
        self.assertAlmostEqual(p[-1].pose.position.y, GOAL[1], delta=1e-6)

    def test_straight_run_same_at_any_speed(self):
        client = SimClient()
        real_time = self.run_once(client, 1.0)
        self.check_run(*real_time, 'sim_speed 1')
        fast = self.run_once(client, 0.0)
        self.check_run(*fast, 'sim_speed 0')
        a = {round(s[0], 4): s for s in real_time[2]}
        b = {round(s[0], 4): s for s in fast[2]}
        common = sorted(set(a) & set(b))
        self.assertGreater(len(common), 1000)
        worst = max(math.hypot(a[t][1] - b[t][1], a[t][2] - b[t][2]) for t in common)
        print(f'sim_speed 1 vs 0: {len(common)} common samples, largest difference {worst:.2e} m', flush=True)
        self.assertLess(worst, 1e-6)


if __name__ == '__main__':
    rospy.init_node('test_straight_run')
    rostest.rosrun('omni_control', 'test_straight_run', StraightRun)
