#!/usr/bin/env python3
"""rostest: what path clients get from the follower.

The robot is the Bullet fake base with the ground truth as its pose, so the errors here are the
follower's and the base's alone (the camera's are the table tests'). Bars:
- "reached": within the follower's own tolerances (xy_tolerance 2 mm, yaw_tolerance 0.23°,
  config/follower.yaml) plus 0.5 mm for the base's creep after the goal ends;
- a waypoint "passed": corners are stopped at (corner_tolerance 0), so the robot comes to rest on
  each; the bar is the base's tracking error on this fake, 3 mm;
- "no motion": the ground truth moved less than 0.5 mm (the base at rest drifts < 1 µm).
"""
import math
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PointStamped, PoseStamped, Twist
from nav_msgs.msg import Path
from std_srvs.srv import Trigger
from visualization_msgs.msg import Marker, MarkerArray

from omni_msgs.msg import FollowPathAction, FollowPathGoal
from omni_system.sim_client import GOAL_STATUS_NAMES as NAMES, TruthRelay, yaw_of

REACHED = 0.0025  # m


def pose_stamped(x, y, yaw=0.0, frame='world', stamp=0.0):
    p = PoseStamped()
    p.header.frame_id = frame
    p.header.stamp = rospy.Time(stamp)
    p.pose.position.x, p.pose.position.y = x, y
    p.pose.orientation.z, p.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return p


def make_path(points, frame='world', header_stamp=0.0, stamps=None):
    path = Path()
    path.header.frame_id = frame
    path.header.stamp = rospy.Time(header_stamp)
    for i, pt in enumerate(points):
        x, y, yaw = (pt + (0.0,))[:3]
        path.poses.append(pose_stamped(x, y, yaw, frame, stamps[i] if stamps else 0.0))
    return path


class FollowPath(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.truth = TruthRelay('/test/pose')
        cls.lock = threading.Lock()
        cls.track = []  # (x, y) of the ground truth while recording
        cls.recording = False
        cls.teleop_pub = rospy.Publisher('/teleop/cmd_vel', Twist, queue_size=10)
        cls.simple_pub = rospy.Publisher('/move_base_simple/goal', PoseStamped, queue_size=1)
        cls.path_pub = rospy.Publisher('/omni_control/path', Path, queue_size=1)
        cls.click_pub = rospy.Publisher('/clicked_point', PointStamped, queue_size=10)
        cls.markers = {}
        rospy.Subscriber('/omni_control/path_markers', MarkerArray, cls.on_markers)
        cls.client = actionlib.SimpleActionClient('/omni_control/follow_path', FollowPathAction)
        assert cls.client.wait_for_server(rospy.Duration(30)), 'no /omni_control/follow_path action server'
        rospy.wait_for_service('/omni_control/clear_waypoints', 30)
        cls.clear = rospy.ServiceProxy('/omni_control/clear_waypoints', Trigger)
        cls.truth.wait_first()
        cls.sampler = threading.Thread(target=cls.sample, daemon=True)
        cls.sampler.start()

    @classmethod
    def sample(cls):
        while not rospy.is_shutdown():
            msg = cls.truth.latest()
            with cls.lock:
                if cls.recording:
                    p = msg.pose.pose.position
                    cls.track.append((p.x, p.y))
            time.sleep(0.002)

    @classmethod
    def on_markers(cls, msg):
        with cls.lock:
            for m in msg.markers:
                if m.action == Marker.DELETEALL:
                    cls.markers = {k: v for k, v in cls.markers.items() if k[0] != m.ns}
                elif m.action == Marker.DELETE:
                    cls.markers.pop((m.ns, m.id), None)
                else:
                    cls.markers[(m.ns, m.id)] = m

    def labels(self):
        with self.lock:
            return sorted(m.text for (ns, _), m in self.markers.items() if ns == 'waypoints' and m.text)

    def record(self, on):
        with self.lock:
            if on:
                self.track.clear()
            FollowPath.recording = on  # the sampler reads the class's
            return list(self.track)

    def pose(self):
        return self.truth.pose()

    def wait_state(self, states, timeout):
        end = time.monotonic() + timeout
        while self.client.get_state() not in states and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.01)
        return self.client.get_state()

    def wait_at(self, x, y, timeout=20.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            px, py, _ = self.pose()
            if math.hypot(px - x, py - y) < REACHED and self.truth.speed() < 1e-3:
                return True
            time.sleep(0.02)
        return False

    def closest(self, track, x, y):
        return min(math.hypot(px - x, py - y) for px, py in track)

    def test_0_refusals_cause_no_motion(self):
        before = self.pose()
        nan = make_path([(0.1, 1.7), (float('nan'), 1.8)])
        tilted = make_path([(0.1, 1.7)])
        tilted.poses[0].pose.orientation.x, tilted.poses[0].pose.orientation.w = math.sin(0.3), math.cos(0.3)
        # 0.3 m in 0.2 s: beyond the 0.38 m/s of an axis (follower.yaml).
        too_fast = make_path([(0.3, 1.6)], stamps=[0.2])
        cases = [(make_path([]), False, 'the path is empty'),
                 (nan, False, 'waypoint 1: '),
                 (make_path([(0.1, 1.7)], frame='nowhere'), False, "frame 'nowhere' is not known"),
                 (make_path([(0.1, 1.7), (1.5, 1.8)]), False, 'waypoint 1: '),
                 (make_path([(0.1, 1.7), (1.5, 1.8)]), False, 'outside the workspace'),
                 (tilted, False, 'tilted'),
                 (too_fast, False, 'too fast'),
                 (make_path([(0.1, 1.7), (0.2, 1.8)], stamps=[2.0, 1.0]), False, 'waypoint 1 is stamped'),
                 (make_path([(0.1, 1.7)]), True, 'plan is true')]
        for path, plan, reason in cases:
            self.client.send_goal(FollowPathGoal(path=path, max_speed=0.0, plan=plan))
            state = self.wait_state([GoalStatus.REJECTED, GoalStatus.ACTIVE, GoalStatus.SUCCEEDED], 5.0)
            self.assertEqual(state, GoalStatus.REJECTED, f'{reason}: got {NAMES.get(state)}')
            self.assertIn(reason, self.client.get_goal_status_text())
            # The result comes on its own topic, maybe after the status.
            self.assertTrue(self.client.wait_for_result(rospy.Duration(5)), f'{reason}: no result')
            self.assertIn(reason, self.client.get_result().message)
            print(f'REJECTED: {self.client.get_goal_status_text()}', flush=True)
        # The topic refuses the same with a warning.
        self.path_pub.publish(make_path([(0.1, 1.7), (1.5, 1.8)]))
        time.sleep(0.5)
        after = self.pose()
        self.assertLess(math.hypot(after[0] - before[0], after[1] - before[1]), 5e-4)

    def test_1_a_path_in_map_with_feedback_and_result(self):
        # Three waypoints in map (world -> map is the identity here): two corners, a turn to 30°.
        points = [(0.2, 1.6), (0.2, 1.8), (0.0, 1.8, math.radians(30))]
        feedback = []
        self.record(True)
        self.client.send_goal(FollowPathGoal(path=make_path(points, frame='map')),
                              feedback_cb=lambda fb: feedback.append(fb))
        state = self.wait_state([GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.REJECTED], 30.0)
        track = self.record(False)
        self.assertEqual(state, GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        result = self.client.get_result()
        print(f'result: rms {result.rms_error * 1e3:.2f} mm, max {result.max_error * 1e3:.2f} mm, final '
              f'{result.final_position_error * 1e3:.2f} mm / {math.degrees(result.final_yaw_error):.2f} deg, '
              f'{result.duration:.2f} s; {len(feedback)} feedback messages', flush=True)
        x, y, yaw = self.pose()
        self.assertLess(math.hypot(x - 0.0, y - 1.8), REACHED)
        self.assertLess(abs(math.remainder(yaw - math.radians(30), 2 * math.pi)), 0.006)
        self.assertLess(result.final_position_error, 0.002 + 1e-9)
        self.assertLess(abs(result.final_yaw_error), 0.004 + 1e-9)
        self.assertLessEqual(result.rms_error, result.max_error)
        self.assertLess(result.max_error, 0.01)
        self.assertEqual(result.final_pose.header.frame_id, 'world')
        # 0.6 m with two stops at 0.38 m/s: about 3.3 s with the ramps; settling adds little.
        self.assertGreater(result.duration, 0.6 / 0.38)
        self.assertLess(result.duration, 6.0)
        for wx, wy, *_ in points[:2]:
            self.assertLess(self.closest(track, wx, wy), 0.003, f'waypoint ({wx}, {wy}) not passed')
        # Feedback: progress rises to the end, the reference is in world, errors are small.
        self.assertGreater(len(feedback), 10)
        progress = [fb.progress for fb in feedback]
        self.assertEqual(progress, sorted(progress))
        self.assertGreater(progress[-1], 0.99)
        self.assertTrue(all(fb.reference.header.frame_id == 'world' for fb in feedback))
        self.assertLess(max(fb.tracking_error for fb in feedback), 0.01)

    def test_2_the_path_topic(self):
        self.record(True)
        self.path_pub.publish(make_path([(-0.2, 1.8), (-0.2, 1.6)]))
        self.assertTrue(self.wait_at(-0.2, 1.6), f'not at the last waypoint: {self.pose()}')
        track = self.record(False)
        self.assertLess(self.closest(track, -0.2, 1.8), 0.003)

    def test_3_rviz_waypoints(self):
        def click(x, y):
            p = PointStamped()
            p.header.frame_id = 'map'
            p.point.x, p.point.y = x, y
            self.click_pub.publish(p)
        time.sleep(0.5)
        click(0.1, 1.9)
        click(0.3, 1.9)
        time.sleep(0.5)
        self.assertEqual(self.labels(), ['1', '2'])
        res = self.clear()
        self.assertTrue(res.success)
        self.assertIn('cleared 2', res.message)
        time.sleep(0.3)
        self.assertEqual(self.labels(), [])
        click(0.1, 1.9)
        click(0.3, 1.9)
        click(1.5, 1.9)  # outside the workspace: refused, not kept
        time.sleep(0.5)
        self.assertEqual(self.labels(), ['1', '2'])
        self.record(True)
        self.simple_pub.publish(pose_stamped(0.3, 1.6, 0.0, 'map'))
        self.assertTrue(self.wait_at(0.3, 1.6), f'not at the goal: {self.pose()}')
        track = self.record(False)
        self.assertLess(self.closest(track, 0.1, 1.9), 0.003)
        self.assertLess(self.closest(track, 0.3, 1.9), 0.003)
        # The clicked points went into that path: the next goal is a plain one.
        time.sleep(0.5)
        self.assertEqual(self.labels(), [])

    def test_4_preempted_by_a_newer_path_and_by_teleop(self):
        self.client.send_goal(FollowPathGoal(path=make_path([(0.3, 1.6), (0.3, 2.2)])))
        self.assertEqual(self.wait_state([GoalStatus.ACTIVE], 5.0), GoalStatus.ACTIVE)
        time.sleep(0.5)
        first = self.client
        newer = actionlib.SimpleActionClient('/omni_control/follow_path', FollowPathAction)
        self.assertTrue(newer.wait_for_server(rospy.Duration(5)))
        newer.send_goal(FollowPathGoal(path=make_path([(0.0, 1.6)])))
        self.assertEqual(self.wait_state([GoalStatus.PREEMPTED], 5.0), GoalStatus.PREEMPTED)
        self.assertIn('newer goal', first.get_goal_status_text())
        end = time.monotonic() + 20
        while newer.get_state() != GoalStatus.SUCCEEDED and time.monotonic() < end:
            time.sleep(0.02)
        self.assertEqual(newer.get_state(), GoalStatus.SUCCEEDED, newer.get_goal_status_text())
        # Teleop takes over: the path ends, the robot stops where teleop (zero) says.
        self.client.send_goal(FollowPathGoal(path=make_path([(0.0, 2.2)])))
        self.assertEqual(self.wait_state([GoalStatus.ACTIVE], 5.0), GoalStatus.ACTIVE)
        time.sleep(0.4)
        for _ in range(10):
            self.teleop_pub.publish(Twist())
            time.sleep(0.05)
        self.assertEqual(self.wait_state([GoalStatus.ABORTED], 5.0), GoalStatus.ABORTED)
        self.assertIn('teleop', self.client.get_goal_status_text())
        self.assertLess(self.client.get_result().max_error, 0.01)
        time.sleep(1.0)
        self.assertLess(self.truth.speed(), 1e-3)


if __name__ == '__main__':
    rospy.init_node('test_follow_path')
    rostest.rosrun('omni_system', 'test_follow_path', FollowPath)
