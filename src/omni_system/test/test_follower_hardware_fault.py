#!/usr/bin/env python3
"""rostest: a hardware fault ends the running goal, and nothing moves until a new goal.

The follower runs a /move_base goal on the Bullet base (its pose: the ground truth, relayed by
the test). A DiagnosticStatus "test_hw: hardware" at ERROR (the control loop's status, as the
follower is told to watch in follower_hardware_fault.test) must:
- abort the goal with "hardware fault: <message>" and stop the robot;
- refuse new goals with the same reason while the hardware stays in ERROR;
- not resume the old goal when the hardware is OK again; a goal sent then is accepted.
A status with a level that is no diagnostic level is refused and changes nothing.
"""
import math
import threading
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Twist

from omni_system.sim_client import GOAL_STATUS_NAMES as NAMES, make_goal, move_base_client, TruthRelay

STATUS = 'test_hw: hardware'


class FollowerHardwareFault(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.commands = []
        cls.truth = TruthRelay('/test/pose')
        cls.diag_pub = rospy.Publisher('/diagnostics', DiagnosticArray, queue_size=10)
        rospy.Subscriber('/cmd_vel', Twist, cls.on_cmd, queue_size=100)
        cls.client = move_base_client()
        cls.truth.wait_first()

    @classmethod
    def on_cmd(cls, msg):
        with cls.lock:
            cls.commands.append((rospy.Time.now().to_sec(), msg.linear.x, msg.linear.y, msg.angular.z))

    def position(self):
        return self.truth.pose()[:2]

    def speed(self):
        return self.truth.speed()

    def hardware(self, level, message, repeat=3):
        msg = DiagnosticArray()
        msg.header.stamp = rospy.Time.now()
        msg.status = [DiagnosticStatus(level=level, name=STATUS, message=message, hardware_id='omni_base/test')]
        for _ in range(repeat):
            self.diag_pub.publish(msg)
            time.sleep(0.05)

    def wait_state(self, states, wall_timeout):
        end = time.monotonic() + wall_timeout
        while self.client.get_state() not in states and time.monotonic() < end:
            time.sleep(0.01)
        return self.client.get_state()

    def wait_for(self, predicate, wall_timeout):
        end = time.monotonic() + wall_timeout
        while not predicate() and time.monotonic() < end:
            time.sleep(0.01)
        return predicate()

    def test_fault_aborts_and_refuses_until_ok(self):
        self.assertTrue(self.wait_for(lambda: self.diag_pub.get_num_connections() > 0, 10.0))
        self.hardware(DiagnosticStatus.OK, 'ok')
        # A goal runs.
        self.client.send_goal(make_goal(0.3, 1.8))
        self.assertEqual(self.wait_state([GoalStatus.ACTIVE, GoalStatus.REJECTED], 10.0), GoalStatus.ACTIVE,
                         self.client.get_goal_status_text())
        self.assertTrue(self.wait_for(lambda: self.speed() > 0.05, 10.0), 'the goal did not move the robot')

        # A bad level changes nothing.
        self.hardware(7, 'garbage')
        time.sleep(0.2)
        self.assertEqual(self.client.get_state(), GoalStatus.ACTIVE)

        # ERROR: the goal ends with the reason, the robot stops.
        self.hardware(DiagnosticStatus.ERROR, 'wheel_1_joint stalled')
        state = self.wait_state([GoalStatus.ABORTED, GoalStatus.SUCCEEDED], 5.0)
        self.assertEqual(state, GoalStatus.ABORTED, NAMES.get(state))
        text = self.client.get_goal_status_text()
        print(f'ABORTED: {text}', flush=True)
        self.assertTrue(text.startswith('hardware fault: wheel_1_joint stalled'), text)
        self.assertTrue(self.wait_for(lambda: self.speed() < 1e-3, 5.0), 'the robot did not stop')
        with self.lock:
            last = self.commands[-1]
        self.assertEqual(last[1:], (0.0, 0.0, 0.0), f'last /cmd_vel is not a zero: {last}')

        # Still in ERROR: a new goal is refused with the reason.
        self.hardware(DiagnosticStatus.ERROR, 'wheel_1_joint stalled')
        self.client.send_goal(make_goal(0.0, 2.0))
        state = self.wait_state([GoalStatus.REJECTED, GoalStatus.ACTIVE], 5.0)
        self.assertEqual(state, GoalStatus.REJECTED, NAMES.get(state))
        self.assertIn('hardware fault: wheel_1_joint stalled', self.client.get_goal_status_text())
        print(f'REJECTED: {self.client.get_goal_status_text()}', flush=True)

        # OK again: the old goal does not resume by itself.
        self.hardware(DiagnosticStatus.OK, 'ok')
        stopped_at = self.position()
        rospy.sleep(1.0)  # simulated
        x, y = self.position()
        self.assertLess(math.hypot(x - stopped_at[0], y - stopped_at[1]), 5e-4, 'the robot moved on by itself')
        # A goal sent again is accepted.
        self.client.send_goal(make_goal(0.0, 2.0))
        state = self.wait_state([GoalStatus.ACTIVE, GoalStatus.REJECTED], 5.0)
        self.assertEqual(state, GoalStatus.ACTIVE, self.client.get_goal_status_text())
        self.client.cancel_goal()
        self.wait_state([GoalStatus.PREEMPTED, GoalStatus.ABORTED], 5.0)


if __name__ == '__main__':
    rospy.init_node('test_follower_hardware_fault')
    rostest.rosrun('omni_system', 'test_follower_hardware_fault', FollowerHardwareFault)
