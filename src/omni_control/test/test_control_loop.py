#!/usr/bin/env python3
"""rostest: /cmd_vel through the control loop on the loop-back fake.

The expected wheel speeds come from the paper's eq. 1 written out here, independently of
the C++ kinematics: v0 = vx + l w, v1 = -vx + l w, v2 = -vy + l w, v3 = vy + l w.
"""
import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

L = 0.15   # centre-to-wheel distance in the URDF
R = 0.05   # wheel radius in the URDF
JOINTS = ['wheel_0_joint', 'wheel_1_joint', 'wheel_2_joint', 'wheel_3_joint']


def paper_joint_speeds(vx, vy, wz):
    return [(vx + L * wz) / R, (-vx + L * wz) / R, (-vy + L * wz) / R, (vy + L * wz) / R]


def yaw_of(q):
    return 2.0 * math.atan2(q.z, q.w)


class ControlLoopTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_control_loop')
        cls.lock = threading.Lock()
        cls.joint_state = None
        cls.joint_state_times = []
        cls.odom = None
        cls.statuses = {}
        rospy.Subscriber('/joint_states', JointState, cls.on_joints)
        rospy.Subscriber('/odom', Odometry, cls.on_odom)
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diag)
        cls.cmd = rospy.Publisher('/cmd_vel', Twist, queue_size=10)
        deadline = rospy.Time.now() + rospy.Duration(30)
        while not rospy.is_shutdown() and (cls.joint_state is None or cls.odom is None):
            rospy.sleep(0.05)
            assert rospy.Time.now() < deadline, 'no /joint_states or /odom'

    @classmethod
    def on_joints(cls, msg):
        with cls.lock:
            cls.joint_state = msg
            cls.joint_state_times.append(msg.header.stamp.to_sec())

    @classmethod
    def on_odom(cls, msg):
        with cls.lock:
            cls.odom = msg

    @classmethod
    def on_diag(cls, msg):
        with cls.lock:
            for s in msg.status:
                cls.statuses[s.name.split(': ')[-1]] = s

    def drive(self, vx, vy, wz, seconds, rate=20.0):
        t = Twist()
        t.linear.x, t.linear.y, t.angular.z = vx, vy, wz
        r = rospy.Rate(rate)
        end = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < end:
            self.cmd.publish(t)
            r.sleep()

    def wait_still(self, timeout=3.0):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < end:
            with self.lock:
                if max(abs(v) for v in self.joint_state.velocity) == 0.0:
                    return True
            rospy.sleep(0.02)
        return False

    def snapshot(self):
        with self.lock:
            return self.joint_state, self.odom

    def test_1_joint_states_layout_and_rate(self):
        js, _ = self.snapshot()
        self.assertEqual(list(js.name), JOINTS)
        self.assertEqual(len(js.position), 4)
        self.assertEqual(len(js.velocity), 4)
        self.assertEqual(len(js.effort), 4)
        with self.lock:
            self.joint_state_times.clear()
        rospy.sleep(2.0)
        with self.lock:
            times = list(self.joint_state_times)
        rate = (len(times) - 1) / (times[-1] - times[0])
        self.assertGreaterEqual(rate, 45.0)
        self.assertLessEqual(rate, 105.0)

    def test_2_cmd_vel_gives_ik_wheel_speeds(self):
        vx, vy, wz = 0.2, 0.1, 0.3
        # Limits: 0.2 m/s at 0.8 m/s^2 takes 0.25 s; 0.3 rad/s at 3 rad/s^2, 0.1 s.
        self.drive(vx, vy, wz, 1.0)
        js, odom = self.snapshot()
        for joint, got, want in zip(js.name, js.velocity, paper_joint_speeds(vx, vy, wz)):
            self.assertAlmostEqual(got, want, delta=1e-6, msg=joint)
        self.assertAlmostEqual(odom.twist.twist.linear.x, vx, delta=1e-6)
        self.assertAlmostEqual(odom.twist.twist.linear.y, vy, delta=1e-6)
        self.assertAlmostEqual(odom.twist.twist.angular.z, wz, delta=1e-6)
        self.assertTrue(self.wait_still(), 'wheels still turning after the command timeout')

    def test_3_odom_integrates_wheel_travel(self):
        self.assertTrue(self.wait_still())
        js0, odom0 = self.snapshot()
        self.drive(0.2, 0.0, 0.0, 1.5)
        self.assertTrue(self.wait_still())
        rospy.sleep(0.1)
        js1, odom1 = self.snapshot()
        # Heading is unchanged, so world displacement is body displacement, and for
        # pure vx it is the rim travel of wheel 0 (= minus that of wheel 1).
        yaw = yaw_of(odom0.pose.pose.orientation)
        dq0 = js1.position[0] - js0.position[0]
        dq1 = js1.position[1] - js0.position[1]
        dx = odom1.pose.pose.position.x - odom0.pose.pose.position.x
        dy = odom1.pose.pose.position.y - odom0.pose.pose.position.y
        forward = math.cos(yaw) * dx + math.sin(yaw) * dy
        self.assertAlmostEqual(forward, R * dq0, delta=1e-4)
        self.assertAlmostEqual(forward, -R * dq1, delta=1e-4)
        # 1.5 s of commands plus the 0.25 s timeout, less the ramps: between 0.25 and 0.40 m.
        self.assertGreater(forward, 0.25)
        self.assertLess(forward, 0.40)
        self.assertEqual(odom1.header.frame_id, 'odom')
        self.assertEqual(odom1.child_frame_id, 'base_link')

    def test_4_turn_on_the_spot(self):
        self.assertTrue(self.wait_still())
        js0, odom0 = self.snapshot()
        self.drive(0.0, 0.0, 1.0, 1.0)
        self.assertTrue(self.wait_still())
        rospy.sleep(0.1)
        js1, odom1 = self.snapshot()
        dyaw = math.remainder(yaw_of(odom1.pose.pose.orientation) - yaw_of(odom0.pose.pose.orientation),
                              2 * math.pi)
        for i in range(4):
            self.assertAlmostEqual(dyaw, R * (js1.position[i] - js0.position[i]) / L, delta=1e-4)
        self.assertAlmostEqual(odom1.pose.pose.position.x, odom0.pose.pose.position.x, delta=1e-6)
        self.assertGreater(dyaw, 0.9)

    def test_5_bad_commands_never_move_the_wheels(self):
        self.assertTrue(self.wait_still())
        for vx, vy, wz in [(float('nan'), 0, 0), (0, float('inf'), 0), (100.0, 0, 0), (0, 0, -1e9)]:
            self.drive(vx, vy, wz, 0.3)
            js, _ = self.snapshot()
            self.assertEqual(max(abs(v) for v in js.velocity), 0.0, msg=f'{vx} {vy} {wz}')
        rospy.sleep(0.3)
        with self.lock:
            status = self.statuses.get('base_controller')
        self.assertIsNotNone(status)
        self.assertEqual(status.level, DiagnosticStatus.WARN, status.message)
        self.assertIn('refused', status.message)
        # A good command still works afterwards.
        self.drive(0.1, 0.0, 0.0, 0.5)
        js, _ = self.snapshot()
        self.assertAlmostEqual(js.velocity[0], 0.1 / R, delta=1e-6)

    def test_6_loop_diagnostics(self):
        rospy.sleep(1.5)
        with self.lock:
            loop = self.statuses.get('control_loop')
            hw = self.statuses.get('hardware')
        self.assertIsNotNone(loop)
        values = {kv.key: kv.value for kv in loop.values}
        self.assertAlmostEqual(float(values['rate (Hz)']), 500.0)
        self.assertAlmostEqual(float(values['period p50 (ms)']), 2.0, delta=0.2)
        self.assertEqual(hw.level, DiagnosticStatus.OK)

    def test_7_reloaded_kinematics_drive_the_wheels(self):
        reload = rospy.ServiceProxy('/control_loop/reload_kinematics', Trigger)
        radii, l = [0.052, 0.048, 0.051, 0.049], 0.155
        rospy.set_param('/control_loop/kinematics', {'wheel_radius': radii, 'wheel_distance': l})
        try:
            # Refused while a command is fresh: the geometry never changes under a moving wheel.
            self.drive(0.1, 0.0, 0.0, 0.2)
            refused = reload()
            self.assertFalse(refused.success)
            self.assertIn('driving', refused.message)
            self.assertTrue(self.wait_still())
            rospy.sleep(0.3)  # past the command timeout
            taken = reload()
            self.assertTrue(taken.success, taken.message)
            self.assertIn('0.052', taken.message)
            vx, wz = 0.1, 0.4
            self.drive(vx, 0.0, wz, 1.0)
            js, odom = self.snapshot()
            rims = [vx + l * wz, -vx + l * wz]
            for got, rim, r in zip(js.velocity[:2], rims, radii[:2]):
                self.assertAlmostEqual(got, rim / r, delta=1e-6)
            self.assertAlmostEqual(odom.twist.twist.angular.z, wz, delta=1e-6)
            self.assertTrue(self.wait_still())
            # A bad value is refused by name, and the last good geometry stays.
            rospy.set_param('/control_loop/kinematics/wheel_distance', 0.5)
            bad = reload()
            self.assertFalse(bad.success)
            self.assertIn('/control_loop/kinematics/wheel_distance is 0.5', bad.message)
        finally:
            rospy.delete_param('/control_loop/kinematics')
            rospy.sleep(0.3)
            back = reload()
        self.assertTrue(back.success, back.message)
        self.assertIn("the URDF's", back.message)
        self.drive(0.1, 0.0, 0.0, 0.5)
        js, _ = self.snapshot()
        self.assertAlmostEqual(js.velocity[0], 0.1 / R, delta=1e-6)
        self.assertTrue(self.wait_still())


if __name__ == '__main__':
    rostest.rosrun('omni_control', 'control_loop', ControlLoopTest)
