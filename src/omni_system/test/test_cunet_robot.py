#!/usr/bin/env python3
"""robot.launch vision:=false against driver_sim.launch: the real robot's stack on the CUnet
hardware interface, with the four simulated driver stations behind UDP loopback, each a
roslaunch of its own on free ports with a key made for the run (cunet_harness).

- /cmd_vel gives the IK wheel speeds (from the URDF), read back from the drivers on
  /joint_states, within 5 %;
- killing the driver process (SIGKILL) raises ERROR on /diagnostics within 0.5 s;
- restarting it clears the ERROR within 3 s, and the wheels stay still until a fresh command;
- a fresh command then drives again.
In `lossy` mode the drivers drop 10 % of all frames each way: the IK check must still hold
and the hardware must never report ERROR.
"""
import math
import os
import signal
import threading
import time
import unittest
import xml.etree.ElementTree as ET

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from omni_msgs.srv import SetDriverFault
from sensor_msgs.msg import JointState

from omni_system.cunet_harness import CunetBench, TwistRepeater, node_pid, wait_for
HW_STATUS = 'control_loop: hardware'
COMMAND = (0.2, 0.1, 0.5)  # m/s, m/s, rad/s: every wheel turns, none near zero


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def ik_from_urdf(urdf, joints, vx, vy, wz):
    """Joint speeds (rad/s) for a body twist: a wheel with its axle along a (base frame)
    drives its centre along a x z at r * omega (INTERFACES: positive is eq. 1's v_i)."""
    root = ET.fromstring(urdf)
    speeds = []
    for name in joints:
        j = root.find("joint[@name='%s']" % name)
        xyz = [float(v) for v in j.find('origin').get('xyz').split()]
        rpy = [float(v) for v in j.find('origin').get('rpy', '0 0 0').split()]
        axis = [float(v) for v in j.find('axis').get('xyz').split()]
        R = rpy_matrix(*rpy)
        a = [sum(R[i][k] * axis[k] for k in range(3)) for i in range(3)]
        drive = (a[1], -a[0])  # a x z
        link = root.find("link[@name='%s']" % j.find('child').get('link'))
        radius = float(link.find('collision/geometry/cylinder').get('radius'))
        v = (vx - wz * xyz[1], vy + wz * xyz[0])
        speeds.append((v[0] * drive[0] + v[1] * drive[1]) / radius)
    return speeds


class CunetRobotTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node('test_cunet_robot')
        self.mode = rospy.get_param('~mode', 'full')
        self.lock = threading.Lock()
        self.joint_states = []  # (wall time, msg)
        self.hw = []            # (wall time, level, message)
        self.hw_values = []
        self.twist = TwistRepeater()
        rospy.Subscriber('/joint_states', JointState, self.on_joints, queue_size=100)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=100)
        self.bench = CunetBench(rospy.get_param('~robot_launch'), rospy.get_param('~driver_sim_launch'))
        self.bench.start_drivers(drop_fraction=rospy.get_param('~drop_fraction', 0.0))
        self.bench.start_robot()

    def tearDown(self):
        self.twist.stop = True
        self.bench.close()

    def on_joints(self, msg):
        with self.lock:
            self.joint_states.append((time.monotonic(), msg))

    def on_diag(self, msg):
        for s in msg.status:
            if s.name == HW_STATUS:
                with self.lock:
                    self.hw.append((time.monotonic(), s.level, s.message))
                    self.hw_values = [(kv.key, kv.value) for kv in s.values]

    def wait_for(self, predicate, timeout, what):
        t = wait_for(predicate, timeout)
        if t is not None:
            return t
        self.fail('timed out after %.1f s waiting for %s; last hardware status: %s' %
                  (timeout, what, self.hw[-1] if self.hw else None))

    def hw_level_since(self, t0, level):
        with self.lock:
            return [h for h in self.hw if h[0] >= t0 and h[1] == level]

    def mean_speeds_since(self, t0):
        with self.lock:
            msgs = [m for (t, m) in self.joint_states if t >= t0]
        self.assertGreater(len(msgs), 10, 'joint_states arrive at 50 Hz')
        n = len(msgs[0].velocity)
        return [sum(m.velocity[i] for m in msgs) / len(msgs) for i in range(n)], msgs

    def check_ik(self, label):
        urdf = rospy.get_param('/robot_description')
        with self.lock:
            joints = list(self.joint_states[-1][1].name)
        expected = ik_from_urdf(urdf, joints, *COMMAND)
        self.twist.command = COMMAND
        # The limiter ramps at 0.8 m/s^2 and 3 rad/s^2 (0.25 s here); the drivers settle in
        # ~50 ms. Average over a second after 1 s.
        time.sleep(1.0)
        t0 = time.monotonic()
        time.sleep(1.0)
        speeds, _ = self.mean_speeds_since(t0)
        self.twist.command = None
        for name, got, want in zip(joints, speeds, expected):
            rospy.loginfo('%s %s: %.3f rad/s, IK %.3f (%.2f %%)', label, name, got, want,
                          100.0 * (got - want) / want)
            self.assertLess(abs(got - want), 0.05 * abs(want),
                            '%s: %s turns at %.3f rad/s, IK says %.3f' % (label, name, got, want))

    def driver_pid(self):
        pid = node_pid('/test_cunet_robot', '/driver_sim')
        self.assertIsNotNone(pid, 'the driver simulator is registered')
        return pid

    def test_cunet_robot(self):
        self.wait_for(lambda: self.hw and self.hw[-1][1] == DiagnosticStatus.OK, 20.0,
                      'the hardware to report OK (drivers on the bus)')
        self.wait_for(lambda: self.joint_states, 10.0, '/joint_states')
        t_start = time.monotonic()
        self.check_ik('driving')
        if self.mode == 'lossy':
            errors = self.hw_level_since(t_start, DiagnosticStatus.ERROR)
            self.assertEqual(errors, [], 'ERROR with 10 %% of frames dropped: %s' % errors[:3])
            return

        # Fault injection through the driver simulator's service: a fifth of all frames
        # corrupted each way is refused by the checks (counted) and changes nothing.
        set_fault = rospy.ServiceProxy('/driver_sim/set_fault', SetDriverFault)
        set_fault.wait_for_service(5.0)
        self.assertTrue(set_fault(joint='', drop_fraction=-1.0, corrupt_fraction=0.2).success)
        t_corrupt = time.monotonic()
        self.check_ik('20 % corrupt')
        self.assertEqual(self.hw_level_since(t_corrupt, DiagnosticStatus.ERROR), [])
        with self.lock:
            values = dict((k, v) for (k, v) in self.hw_values)
        self.assertGreater(int(values.get('frames rejected: bad checksum', '0')), 100, values)
        self.assertTrue(set_fault(joint='', drop_fraction=-1.0, corrupt_fraction=0.0).success)
        # A stalled motor: ERROR naming it once the driver has held it still for 0.3 s.
        self.twist.command = COMMAND
        time.sleep(0.5)
        t_stall = time.monotonic()
        self.assertTrue(set_fault(joint='wheel_0_joint', stalled=True, drop_fraction=-1.0,
                                  corrupt_fraction=-1.0).success)
        self.wait_for(lambda: any('wheel_0_joint) motor stalled' in h[2]
                                  for h in self.hw_level_since(t_stall, DiagnosticStatus.ERROR)),
                      2.0, 'ERROR for the stalled motor')
        self.assertTrue(set_fault(joint='wheel_0_joint', stalled=False, drop_fraction=-1.0,
                                  corrupt_fraction=-1.0).success)
        self.twist.command = None
        t_free = time.monotonic()
        self.wait_for(lambda: self.hw_level_since(t_free, DiagnosticStatus.OK), 3.0,
                      'OK after freeing the motor (the stall is held as ERROR for 1 s)')

        # Kill the drivers while driving.
        self.twist.command = COMMAND
        time.sleep(0.5)
        pid = self.driver_pid()
        t_kill = time.monotonic()
        os.kill(pid, signal.SIGKILL)
        t_err = self.wait_for(lambda: self.hw_level_since(t_kill, DiagnosticStatus.ERROR), 2.0,
                              'ERROR on /diagnostics after killing the drivers')
        message = self.hw_level_since(t_kill, DiagnosticStatus.ERROR)[0][2]
        rospy.loginfo('ERROR %.3f s after the kill: %s', t_err - t_kill, message)
        self.assertLess(t_err - t_kill, 0.5)
        self.assertIn('station', message)
        self.assertIn('wheel_0_joint', message)

        # Restart them; the command stops at the same moment, so any motion after the
        # restart would come from a stale command.
        time.sleep(1.0)
        self.twist.command = None
        t_restart = time.monotonic()
        self.bench.drivers.stop()
        self.bench.start_drivers()
        t_ok = self.wait_for(
            lambda: self.hw_level_since(t_restart, DiagnosticStatus.OK), 5.0,
            'the ERROR to clear after restarting the drivers')
        rospy.loginfo('OK again %.3f s after the restart', t_ok - t_restart)
        self.assertLess(t_ok - t_restart, 3.0)

        # Still: no wheel moves for 2 s (the drivers' quantisation is 0.3 mrad).
        with self.lock:
            p0 = list(self.joint_states[-1][1].position)
        time.sleep(2.0)
        speeds, msgs = self.mean_speeds_since(t_ok)
        for m in msgs:
            for i, v in enumerate(m.velocity):
                self.assertLess(abs(v), 0.02, 'wheel %d moved after the restart: %.3f rad/s' % (i, v))
        for i, p in enumerate(msgs[-1].position):
            self.assertLess(abs(p - p0[i]), 0.01, 'wheel %d turned %.4f rad after the restart' % (i, p - p0[i]))

        # A fresh command drives again.
        self.check_ik('after the restart')


if __name__ == '__main__':
    rostest.rosrun('omni_control', 'test_cunet_robot', CunetRobotTest)
