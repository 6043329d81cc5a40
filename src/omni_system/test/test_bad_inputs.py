#!/usr/bin/env python3
"""rostest: bad commands and goals into the whole simulated system change nothing.

Into the full sim.launch (camera, tracker, fusion, follower with its mux, teleop, base):
- /cmd_vel and /teleop/cmd_vel with NaN, inf and huge (1e6) values, each at 20 Hz for 0.5 s;
- goals (the /move_base action and /move_base_simple/goal) outside the workspace, with NaN
  positions, NaN or zero quaternions, tilted, with no frame_id, in a frame tf does not know, and
  in a known frame that is not the floor's (camera_link: the pose tilts in world).
Each action goal must be REJECTED with its reason; through all of it the robot must not move:
the ground truth stays within NO_MOTION (the simulated base at rest drifts < 1 um, and the
smallest command the base would pass, 1 mm/s for one 0.25 s timeout, moves it 0.25 mm); every
node must stay alive; then the seed goal must still be reached (within the follower's 2 mm
tolerance plus the tracker's 2.5 mm error).
"""
import math
import time
import unittest

import rosnode
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped, Twist

from omni_system.run_record import RunRecord

from omni_system.sim_client import make_goal, move_base_client

START = (0.0, 1.2, 0.0)
GOAL = (0.4, 2.0, 0.0)
NO_MOTION = 0.0005   # m
NODES = ('/control_loop', '/control_manager', '/pose_fusion', '/follower', '/teleop', '/camera_manager', '/marker_tracker',
         '/sim_camera', '/camera_tf', '/robot_state_publisher', '/world_to_map')
NAN, INF = float('nan'), float('inf')


def twist(vx, vy, wz):
    t = Twist()
    t.linear.x, t.linear.y, t.angular.z = vx, vy, wz
    return t


class BadInputsTest(unittest.TestCase):
    def test_bad_commands_and_goals(self):
        rospy.init_node('test_bad_inputs')
        rec = self.rec = RunRecord(START, GOAL)
        cmd = rospy.Publisher('/cmd_vel', Twist, queue_size=10)
        teleop = rospy.Publisher('/teleop/cmd_vel', Twist, queue_size=10)
        simple = rospy.Publisher('/move_base_simple/goal', PoseStamped, queue_size=10)
        action = move_base_client(60.0)
        self.wait_for(lambda: len(rec.fused) > 10, 60.0, 'no fused pose (/omni_control/pose)')
        self.wait_for(lambda: cmd.get_num_connections() > 0 and teleop.get_num_connections() > 0
                      and simple.get_num_connections() > 0, 30.0, 'no subscribers for the inputs')
        rest = rec.latest_truth()

        # 1. Commands.
        values = [(NAN, 0.0, 0.0), (0.0, NAN, 0.0), (0.0, 0.0, NAN), (INF, 0.0, 0.0), (0.0, -INF, 0.0),
                  (0.0, 0.0, INF), (1e6, 0.0, 0.0), (0.0, -1e6, 0.0), (0.0, 0.0, 1e6), (1e300, 1e300, 1e300)]
        for pub in (cmd, teleop):
            for v in values:
                for _ in range(10):
                    pub.publish(twist(*v))
                    time.sleep(0.05)
                self.assert_still(rest, 'after %s %s' % (pub.resolved_name, v))

        # 2. Goals.
        def goal_with(x=0.2, y=2.0, q=(0.0, 0.0, 0.0, 1.0), frame='world'):
            g = make_goal(x, y, 0.0, frame)
            o = g.target_pose.pose.orientation
            o.x, o.y, o.z, o.w = q
            return g
        s = math.sin(0.3)
        bad_goals = [
            ('outside the workspace (y 5 m)', goal_with(y=5.0)),
            ('outside the workspace (x -2 m)', goal_with(x=-2.0)),
            ('outside the workspace, in map', goal_with(y=0.2, frame='map')),
            ('NaN position', goal_with(x=NAN)),
            ('inf position', goal_with(y=INF)),
            ('NaN quaternion', goal_with(q=(NAN, NAN, NAN, NAN))),
            ('zero quaternion', goal_with(q=(0.0, 0.0, 0.0, 0.0))),
            ('tilted quaternion', goal_with(q=(s, 0.0, 0.0, math.cos(0.3)))),
            ('no frame_id', goal_with(frame='')),
            ('unknown frame', goal_with(frame='nowhere')),
            ('a frame that is not the floor (camera_link)', goal_with(frame='camera_link')),
        ]
        for what, g in bad_goals:
            action.send_goal(g)
            self.assertTrue(action.wait_for_result(rospy.Duration(10.0)), what + ': no answer')
            self.assertEqual(action.get_state(), GoalStatus.REJECTED,
                             '%s: %s (%s)' % (what, action.get_state(), action.get_goal_status_text()))
            self.assertTrue(action.get_goal_status_text(), what + ': REJECTED without a reason')
            print('%s: REJECTED, "%s"' % (what, action.get_goal_status_text()), flush=True)
            simple.publish(g.target_pose)
            rospy.sleep(0.3)
            self.assert_still(rest, 'after the goal ' + what)
        rospy.sleep(1.0)
        self.assert_still(rest, 'a second after the bad goals')
        with rec.lock:
            self.assertEqual(rec.plans, 0, 'a bad goal was planned')

        # 3. All alive.
        alive = rosnode.rosnode_ping_all()[0]
        for node in NODES:
            self.assertIn(node, alive, node + ' died')

        # 4. A good goal still works.
        action.send_goal(make_goal(*GOAL))
        self.assertTrue(action.wait_for_result(rospy.Duration(30.0)), 'the seed goal did not end')
        self.assertEqual(action.get_state(), GoalStatus.SUCCEEDED, action.get_goal_status_text())
        rospy.sleep(0.5)
        err, yaw, _ = rec.final_error()
        print('then the seed goal: SUCCEEDED, %.2f mm, %.3f deg from it (ground truth)' % (err * 1e3, abs(yaw) * 57.3),
              flush=True)
        self.assertLess(err, 0.005)
        self.assertLess(abs(yaw), math.radians(1.0))

    def assert_still(self, rest, when):
        now = rospy.get_time()
        last = self.rec.latest_truth()
        self.assertGreaterEqual(last[0], now - 0.1, 'ground truth stale %s' % when)
        moved = math.hypot(last[1] - rest[1], last[2] - rest[2])
        turned = abs(math.remainder(last[3] - rest[3], 2 * math.pi))
        self.assertLess(moved, NO_MOTION, 'moved %.2f mm %s' % (moved * 1e3, when))
        self.assertLess(turned, 0.001, 'turned %.3f deg %s' % (math.degrees(turned), when))

    def wait_for(self, condition, timeout, what):
        wall_end = time.monotonic() + timeout
        while not rospy.is_shutdown():
            if condition():
                return
            if time.monotonic() > wall_end:
                break
            time.sleep(0.02)
        self.fail(what)


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_bad_inputs', BadInputsTest)
