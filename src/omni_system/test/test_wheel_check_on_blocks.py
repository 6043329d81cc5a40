#!/usr/bin/env python3
"""rostest: check_wheels --on-blocks on the Bullet base held in the air, each wiring fault
injected through /sim/set_wheel_fault in turn.

A reversed encoder, or a motor reversed on its own (mirrored with the encoder reversed
back), makes the driver's speed loop positive feedback: the control loop must cut the
drives before the wheel passes 3 rad/s (the bench current gives it under 200 rad/s² in the
air), and the fix printed is rewiring. A stalled wheel is not_moving. A mirrored unit is
healthy to its own driver: on blocks it passes.
"""
import time
import unittest

import rospy
import rostest
from omni_msgs.srv import SetWheelFault, TestWheel
from sensor_msgs.msg import JointState

from omni_system.wheel_check_run import run_check

MAX_RUNAWAY_SPEED = 3.0  # rad/s, the bound of the runaway stop
# rad/s: a freed wheel with no stored push only settles from its encoder's last count.
FREED_SPEED = 0.05


def check():
    return run_check('--on-blocks')


class WheelCheckOnBlocks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_wheel_check_on_blocks')
        rospy.wait_for_service('/sim/set_wheel_fault', timeout=30)
        rospy.wait_for_service('/omni_control/test_wheel', timeout=30)
        cls.fault = rospy.ServiceProxy('/sim/set_wheel_fault', SetWheelFault)
        cls.test_wheel = rospy.ServiceProxy('/omni_control/test_wheel', TestWheel)

    def set_fault(self, joint, **faults):
        res = self.fault(joint=joint, **faults)
        self.assertTrue(res.success, res.message)
        self.addCleanup(self.fault, joint=joint)  # every field false/empty: healthy again

    def test_a_clean_robot_passes(self):
        code, findings = check()
        self.assertEqual(findings, [])
        self.assertEqual(code, 0)

    def test_runaways_are_found_stopped_in_time_and_fixed_by_rewiring(self):
        self.set_fault('wheel_1_joint', reverse_encoder=True)
        self.set_fault('wheel_2_joint', mirrored=True, reverse_encoder=True)  # the motor alone
        code, findings = check()
        self.assertEqual(code, 1)
        self.assertEqual([(f['joint'], f['finding']) for f in findings],
                         [('wheel_1_joint', 'runaway'), ('wheel_2_joint', 'runaway')])
        for f in findings:
            self.assertIn('swap its motor leads', f['fix'])
            self.assertIn('encoder channels', f['fix'])
            self.assertEqual(set(f), {'joint', 'finding', 'detail', 'fix'})
        # The peak the encoder saw (every 2 ms cycle; its size is the true speed's, the sign
        # reversed) stays below the bound.
        for joint in ('wheel_1_joint', 'wheel_2_joint'):
            res = self.test_wheel(joint=joint, speed=1.0, angle=3.14, timeout=5.0)
            self.assertEqual(res.outcome, 'runaway', res.message)
            self.assertLess(res.duration, 0.020, res.message)
            self.assertLess(res.peak_speed, MAX_RUNAWAY_SPEED, res.message)
            print('%s runaway: found after %.1f ms, peak %.2f rad/s' % (joint, res.duration * 1e3, res.peak_speed),
                  flush=True)

    def test_a_stalled_wheel_does_not_move_and_a_mirrored_one_passes_on_blocks(self):
        self.set_fault('wheel_3_joint', stalled=True)
        self.set_fault('wheel_0_joint', mirrored=True)
        code, findings = check()
        self.assertEqual(code, 1)
        self.assertEqual([(f['joint'], f['finding']) for f in findings], [('wheel_3_joint', 'not_moving')])
        # Freed, the blocked wheel keeps still: its drive was cut after its test, which cleared
        # the push its speed loop had stored against the block (it leapt to 6.7 rad/s before).
        states = []
        sub = rospy.Subscriber('/joint_states', JointState, states.append)
        rospy.wait_for_message('/joint_states', JointState, timeout=10.0)
        self.set_fault('wheel_3_joint')
        freed = rospy.Time.now()

        def after():
            return [m.velocity[m.name.index('wheel_3_joint')] for m in states if m.header.stamp >= freed]

        # Half a second of sim time and 25 states (published at 50 Hz on the safety clock: at
        # sim_speed 0 they come further apart in sim time).
        deadline = time.monotonic() + 30.0
        while (len(after()) < 25 or states[-1].header.stamp < freed + rospy.Duration(0.5)) and \
                time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.01)
        sub.unregister()
        speeds = after()
        self.assertGreaterEqual(len(speeds), 25)
        self.assertLess(max(abs(v) for v in speeds), FREED_SPEED)
        res = self.test_wheel(joint='wheel_3_joint', speed=1.0, angle=1.0, timeout=5.0)
        self.assertEqual(res.outcome, 'ok', res.message)

    def test_refused_out_of_bounds(self):
        res = self.test_wheel(joint='wheel_0_joint', speed=2.0, angle=1.0, timeout=5.0)
        self.assertFalse(res.success)
        self.assertIn('speed', res.message)
        res = self.test_wheel(joint='wheel_0_joint', speed=1.0, angle=4.0, timeout=5.0)
        self.assertFalse(res.success)
        self.assertIn('angle', res.message)


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_wheel_check_on_blocks', WheelCheckOnBlocks)
