#!/usr/bin/env python3
"""rostest: what move_base clients get from the follower, and what bad input does.

Timing bars come from the defaults (config/follower.yaml, base_controller.yaml): a stale
pose stops the robot after pose_timeout (POSE_TIMEOUT) plus the base's braking for a stop from
0.4 m/s (stop_deceleration 2.5 m/s², 0.16 s; the bar allows 1.2 m/s², 0.33 s); the goal is
aborted after lost_timeout 2 s more. "No motion" means the ground truth moved less than 0.5 mm:
the simulated base at rest drifts < 1 µm.
"""
import math
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point32, PolygonStamped, PoseStamped, Twist
from std_srvs.srv import Trigger

from omni_system.sim_client import GOAL_STATUS_NAMES as NAMES, make_goal, move_base_client, TruthRelay

POSE_TIMEOUT = 0.05  # s, config/follower.yaml


class FollowerActions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.truth = TruthRelay('/test/pose')
        cls.teleop_pub = rospy.Publisher('/teleop/cmd_vel', Twist, queue_size=10)
        cls.cmd_pub = rospy.Publisher('/cmd_vel', Twist, queue_size=10)
        cls.simple_pub = rospy.Publisher('/move_base_simple/goal', PoseStamped, queue_size=1)
        cls.client = move_base_client()
        rospy.wait_for_service('/omni_control/stop', 30)
        cls.stop = rospy.ServiceProxy('/omni_control/stop', Trigger)
        cls.truth.wait_first()

    def pose(self):
        return self.truth.pose()

    def speed(self):
        return self.truth.speed()

    def wait_state(self, client, states, timeout):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while client.get_state() not in states and rospy.Time.now() < end and not rospy.is_shutdown():
            rospy.sleep(0.01)
        return client.get_state()

    def wait_stopped(self, timeout):
        start = rospy.Time.now()
        while rospy.Time.now() - start < rospy.Duration(timeout):
            if self.speed() < 1e-3:
                return (rospy.Time.now() - start).to_sec()
            rospy.sleep(0.005)
        return None

    def test_0_gains_are_live_tunable(self):
        from dynamic_reconfigure.client import Client
        client = Client('/follower', timeout=10)
        before = client.get_configuration(timeout=5)
        self.assertAlmostEqual(before['linear_kp'], rospy.get_param('/follower/linear/kp'))
        after = client.update_configuration({'linear_kp': 2.5, 'xy_tolerance': 0.003})
        self.assertAlmostEqual(after['linear_kp'], 2.5)
        self.assertAlmostEqual(after['xy_tolerance'], 0.003)
        client.update_configuration({'linear_kp': before['linear_kp'], 'xy_tolerance': before['xy_tolerance']})

    def test_1_rejected_goals_cause_no_motion(self):
        before = self.pose()
        nan_goal = make_goal(float('nan'), 2.0)
        tilted = make_goal(0.2, 2.0)
        tilted.target_pose.pose.orientation.x, tilted.target_pose.pose.orientation.w = math.sin(0.3), math.cos(0.3)
        cases = [(make_goal(1.5, 2.0), 'outside the workspace'),
                 (make_goal(0.0, 0.2, frame='map'), 'outside the workspace'),
                 (nan_goal, 'non-finite'),
                 (make_goal(0.2, 2.0, frame='nowhere'), "frame 'nowhere' is not known"),
                 (make_goal(0.2, 2.0, frame=''), 'no frame_id'),
                 (tilted, 'tilted')]
        for goal, reason in cases:
            self.client.send_goal(goal)
            state = self.wait_state(self.client, [GoalStatus.REJECTED, GoalStatus.ACTIVE, GoalStatus.SUCCEEDED], 5.0)
            self.assertEqual(state, GoalStatus.REJECTED, f'{reason}: got {NAMES.get(state)}')
            self.assertIn(reason, self.client.get_goal_status_text())
            print(f'REJECTED: {self.client.get_goal_status_text()}', flush=True)
        # Bad rviz goals too: refused with a warning, nothing moves.
        bad = PoseStamped()
        bad.header.frame_id = 'world'
        bad.pose.position.x, bad.pose.position.y = 0.2, 5.0
        bad.pose.orientation.w = 1.0
        self.simple_pub.publish(bad)
        rospy.sleep(0.5)
        # A camera floor footprint (latched, as the tracker publishes it) narrower than the
        # workspace: a goal inside the workspace but outside the camera's view is refused.
        footprint_pub = rospy.Publisher('/omni_vision/footprint', PolygonStamped, queue_size=1, latch=True)

        def footprint(x0, x1, y0, y1):
            msg = PolygonStamped()
            msg.header.frame_id = 'world'
            msg.polygon.points = [Point32(x0, y0, 0), Point32(x1, y0, 0), Point32(x1, y1, 0), Point32(x0, y1, 0)]
            return msg
        footprint_pub.publish(footprint(-0.5, 0.5, 0.8, 4.0))
        time.sleep(1.0)
        self.client.send_goal(make_goal(0.6, 2.0))
        state = self.wait_state(self.client, [GoalStatus.REJECTED, GoalStatus.ACTIVE, GoalStatus.SUCCEEDED], 5.0)
        self.assertEqual(state, GoalStatus.REJECTED, f'outside the footprint: got {NAMES.get(state)}')
        self.assertIn("outside the camera's view, 0.100 m beyond the edge of its floor footprint",
                      self.client.get_goal_status_text())
        print(f'REJECTED: {self.client.get_goal_status_text()}', flush=True)
        # A footprint around the whole workspace: the workspace alone decides again.
        footprint_pub.publish(footprint(-2.0, 2.0, 0.0, 5.0))
        time.sleep(1.0)
        footprint_pub.unregister()
        after = self.pose()
        self.assertLess(math.hypot(after[0] - before[0], after[1] - before[1]), 5e-4)

    def test_2_bad_commands_cause_no_motion(self):
        before = self.pose()
        nan = Twist()
        nan.linear.x = float('nan')
        huge = Twist()
        huge.linear.y = 1e6
        inf = Twist()
        inf.angular.z = float('inf')
        for _ in range(20):
            for msg in (nan, huge, inf):
                self.teleop_pub.publish(msg)
                self.cmd_pub.publish(msg)
            rospy.sleep(0.02)
        rospy.sleep(0.5)
        after = self.pose()
        self.assertLess(math.hypot(after[0] - before[0], after[1] - before[1]), 5e-4)
        self.assertLess(abs(math.remainder(after[2] - before[2], 2 * math.pi)), 1e-3)
        # Both nodes are still there and still take goals.
        self.assertTrue(self.client.wait_for_server(rospy.Duration(1)))

    def test_3_succeeded(self):
        self.client.send_goal(make_goal(0.1, 1.35, 0.3))
        state = self.wait_state(self.client, [GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.REJECTED], 15.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        rospy.sleep(0.5)
        x, y, yaw = self.pose()
        self.assertLess(math.hypot(x - 0.1, y - 1.35), 0.002)
        self.assertLess(abs(math.remainder(yaw - 0.3, 2 * math.pi)), 0.006)

    def test_4_preempted_by_cancel_and_by_a_newer_goal(self):
        self.client.send_goal(make_goal(0.3, 1.9))
        self.assertEqual(self.wait_state(self.client, [GoalStatus.ACTIVE], 5.0), GoalStatus.ACTIVE,
                         self.client.get_goal_status_text())
        rospy.sleep(0.6)
        self.assertGreater(self.speed(), 0.1)
        self.client.cancel_goal()
        self.assertEqual(self.wait_state(self.client, [GoalStatus.PREEMPTED], 5.0), GoalStatus.PREEMPTED)
        stop = self.wait_stopped(1.0)
        self.assertIsNotNone(stop, 'still moving 1 s after the cancel')
        print(f'cancel -> stopped in {stop:.2f} s', flush=True)
        # A newer goal (from rviz) preempts a running action goal.
        self.client.send_goal(make_goal(0.0, 1.5))
        self.assertEqual(self.wait_state(self.client, [GoalStatus.ACTIVE], 5.0), GoalStatus.ACTIVE,
                         self.client.get_goal_status_text())
        rospy.sleep(0.3)
        newer = PoseStamped()
        newer.header.frame_id = 'map'
        newer.pose.position.x, newer.pose.position.y = 0.1, 1.6
        newer.pose.orientation.w = 1.0
        self.simple_pub.publish(newer)
        self.assertEqual(self.wait_state(self.client, [GoalStatus.PREEMPTED], 5.0), GoalStatus.PREEMPTED)
        self.assertIn('newer goal', self.client.get_goal_status_text())
        deadline = rospy.Time.now() + rospy.Duration(10)
        while rospy.Time.now() < deadline:
            x, y, _ = self.pose()
            if math.hypot(x - 0.1, y - 1.6) < 0.002 and self.speed() < 1e-3:
                break
            rospy.sleep(0.05)
        x, y, _ = self.pose()
        self.assertLess(math.hypot(x - 0.1, y - 1.6), 0.002, 'the rviz goal was not reached')

    def test_5_aborted_when_the_pose_is_lost(self):
        self.client.send_goal(make_goal(-0.2, 2.0))
        self.assertEqual(self.wait_state(self.client, [GoalStatus.ACTIVE], 5.0), GoalStatus.ACTIVE,
                         self.client.get_goal_status_text())
        rospy.sleep(0.8)
        self.assertGreater(self.speed(), 0.1)
        self.truth.set_relaying(False)
        # The relay comes back whatever this test finds, so that the next one has a pose.
        self.addCleanup(self.restore_relay)
        lost = rospy.Time.now()
        stop = self.wait_stopped(1.5)
        self.assertIsNotNone(stop)
        print(f'pose lost -> stopped in {stop:.2f} s', flush=True)
        self.assertLess(stop, POSE_TIMEOUT + 0.34 + 0.15)  # + motor lag, the 20 ms pose spacing
        state = self.wait_state(self.client, [GoalStatus.ABORTED, GoalStatus.SUCCEEDED], 5.0)
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn('pose lost', self.client.get_goal_status_text())
        waited = (rospy.Time.now() - lost).to_sec()
        self.assertGreater(waited, 2.0)
        self.assertLess(waited, 2.0 + POSE_TIMEOUT + 0.2)
        # Without a pose new goals are refused.
        self.client.send_goal(make_goal(0.0, 1.5))
        self.assertEqual(self.wait_state(self.client, [GoalStatus.REJECTED, GoalStatus.ACTIVE], 5.0), GoalStatus.REJECTED)
        self.assertIn('no fresh pose', self.client.get_goal_status_text())

    def restore_relay(self):
        self.truth.set_relaying(True)
        rospy.sleep(0.3)

    def test_6_stop_service_and_teleop_override(self):
        self.client.send_goal(make_goal(0.2, 1.5))
        self.assertEqual(self.wait_state(self.client, [GoalStatus.ACTIVE], 5.0), GoalStatus.ACTIVE,
                         self.client.get_goal_status_text())
        rospy.sleep(0.5)
        res = self.stop()
        self.assertTrue(res.success)
        self.assertEqual(self.wait_state(self.client, [GoalStatus.ABORTED], 5.0), GoalStatus.ABORTED)
        self.assertIn('stop service', self.client.get_goal_status_text())
        self.assertIsNotNone(self.wait_stopped(1.0))
        # Teleop takes over a running goal: the goal ends, the robot goes where teleop says.
        self.client.send_goal(make_goal(0.0, 2.2))
        self.assertEqual(self.wait_state(self.client, [GoalStatus.ACTIVE], 5.0), GoalStatus.ACTIVE,
                         self.client.get_goal_status_text())
        rospy.sleep(0.3)
        zero = Twist()
        for _ in range(10):
            self.teleop_pub.publish(zero)
            rospy.sleep(0.05)
        self.assertEqual(self.wait_state(self.client, [GoalStatus.ABORTED], 5.0), GoalStatus.ABORTED)
        self.assertIn('teleop', self.client.get_goal_status_text())
        self.assertIsNotNone(self.wait_stopped(1.0))


if __name__ == '__main__':
    rospy.init_node('test_follower_actions')
    rostest.rosrun('omni_system', 'test_follower_actions', FollowerActions)
