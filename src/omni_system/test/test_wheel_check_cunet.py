#!/usr/bin/env python3
"""rostest: check_wheels --on-blocks on the real robot's stack (robot.launch vision:=false)
against the simulated driver stations with their wheels in the air (driver_sim.launch
on_blocks:=true), faults through /driver_sim/set_fault (cunet_harness).

A clean robot passes. A reversed encoder on one unit is a runaway: the control loop cuts
every drive within 20 ms, the wheel's true speed (/driver_sim/joint_states, and the peak the
driver reported) stays below 3 rad/s, and the fix is rewiring. A stalled wheel is not_moving.
"""
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from omni_msgs.srv import SetDriverFault, TestWheel
from sensor_msgs.msg import JointState

from omni_system.cunet_harness import CunetBench, wait_for
from omni_system.wheel_check_run import run_check

HW_STATUS = 'control_loop: hardware'
MAX_RUNAWAY_SPEED = 3.0  # rad/s


class WheelCheckCunet(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_wheel_check_cunet')
        cls.lock = threading.Lock()
        cls.peak = {}
        cls.hw = []
        rospy.Subscriber('/driver_sim/joint_states', JointState, cls.on_truth, queue_size=100)
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diag, queue_size=100)
        cls.bench = CunetBench(rospy.get_param('~robot_launch'), rospy.get_param('~driver_sim_launch'))
        cls.bench.start_drivers(on_blocks='true')
        cls.bench.start_robot()
        ok = wait_for(lambda: cls.hw and cls.hw[-1][0] == DiagnosticStatus.OK, 30.0)
        if ok is None:
            cls.bench.close()
            raise RuntimeError('the hardware never came up OK: %s' % (cls.hw[-1:] or 'no diagnostics'))
        rospy.wait_for_service('/driver_sim/set_fault', timeout=10)
        cls.fault = rospy.ServiceProxy('/driver_sim/set_fault', SetDriverFault)

    @classmethod
    def tearDownClass(cls):
        cls.bench.close()

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            for name, v in zip(msg.name, msg.velocity):
                cls.peak[name] = max(cls.peak.get(name, 0.0), abs(v))

    @classmethod
    def on_diag(cls, msg):
        for s in msg.status:
            if s.name == HW_STATUS:
                with cls.lock:
                    cls.hw.append((s.level, s.message))

    def set_fault(self, joint, **faults):
        res = self.fault(joint=joint, drop_fraction=-1.0, corrupt_fraction=-1.0, **faults)
        self.assertTrue(res.success, res.message)
        self.addCleanup(self.fault, joint=joint, drop_fraction=-1.0, corrupt_fraction=-1.0)

    def test_a_clean_robot_passes_and_faults_are_found(self):
        code, findings = run_check('--on-blocks')
        self.assertEqual((code, findings), (0, []))

        with self.lock:
            self.peak.clear()
            hw_before = len(self.hw)
        self.set_fault('wheel_1_joint', reverse_encoder=True)
        self.set_fault('wheel_3_joint', stalled=True)
        code, findings = run_check('--on-blocks')
        self.assertEqual(code, 1)
        self.assertEqual([(f['joint'], f['finding']) for f in findings],
                         [('wheel_1_joint', 'runaway'), ('wheel_3_joint', 'not_moving')])
        self.assertIn('swap its motor leads', findings[0]['fix'])
        self.assertIn('against a command', findings[0]['detail'])
        with self.lock:
            peak = self.peak.get('wheel_1_joint', 0.0)
            runaway_diag = [m for level, m in self.hw[hw_before:]
                            if level == DiagnosticStatus.ERROR and 'runaway stop' in m]
        self.assertLess(peak, MAX_RUNAWAY_SPEED)
        self.assertTrue(runaway_diag, 'no runaway stop on /diagnostics')
        # The stop's timing as the control loop measured it, every 2 ms cycle.
        res = rospy.ServiceProxy('/omni_control/test_wheel', TestWheel)(joint='wheel_1_joint', speed=1.0,
                                                                       angle=3.14, timeout=5.0)
        self.assertEqual(res.outcome, 'runaway', res.message)
        self.assertLess(res.duration, 0.020, res.message)
        self.assertLess(res.peak_speed, MAX_RUNAWAY_SPEED, res.message)
        print('CUnet on blocks: runaway found after %.1f ms, peak %.2f rad/s reported, %.2f rad/s true at 50 Hz'
              % (res.duration * 1e3, res.peak_speed, peak), flush=True)


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_wheel_check_cunet', WheelCheckCunet)
