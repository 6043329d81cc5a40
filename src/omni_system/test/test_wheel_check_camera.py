#!/usr/bin/env python3
"""rostest: `rosrun omni_control check_wheels --camera --json` on sim.launch, on the floor under
the simulated camera. 1. A clean robot: exit 0, no findings. 2. wheel_0's and wheel_3's cables
swapped (swap_with), nothing else: to body motions alone this is the same as wheel_1's and
wheel_2's swapped, so the pushes must tell them; exit 1 with exactly `swapped` for wheel_0_joint
and wheel_3_joint (fix: exchange their entries). 3. wheel_2's motor and encoder mirrored together
as well (/sim/set_wheel_fault mirrored): `mirrored` for wheel_2_joint (fix: direction -1)
besides."""
import json
import subprocess
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from omni_msgs.srv import SetWheelFault


def check():
    proc = subprocess.run(['rosrun', 'omni_control', 'check_wheels', '--camera', '--json'], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=120)
    print(proc.stderr, flush=True)
    print(proc.stdout, flush=True)
    return proc.returncode, json.loads(proc.stdout) if proc.stdout.strip().startswith('[') else None


class WheelCheckCamera(unittest.TestCase):
    def test_wiring_faults_are_found_and_a_clean_robot_passes(self):
        rospy.init_node('test_wheel_check_camera')
        rospy.wait_for_message('/omni_vision/pose', PoseWithCovarianceStamped, timeout=60.0)
        code, findings = check()
        self.assertEqual((code, findings), (0, []))
        rospy.wait_for_service('/sim/set_wheel_fault', 10.0)
        fault = rospy.ServiceProxy('/sim/set_wheel_fault', SetWheelFault)
        self.assertTrue(fault(joint='wheel_0_joint', swap_with='wheel_3_joint').success)
        code, findings = check()
        self.assertEqual(code, 1)
        self.assertEqual(sorted((f['joint'], f['finding']) for f in findings),
                         [('wheel_0_joint', 'swapped'), ('wheel_3_joint', 'swapped')])
        for f in findings:
            self.assertIn('exchange the entries of wheel_0_joint and wheel_3_joint', f['fix'])
        self.assertTrue(fault(joint='wheel_2_joint', mirrored=True).success)
        code, findings = check()
        self.assertEqual(code, 1)
        got = sorted((f['joint'], f['finding']) for f in findings)
        self.assertEqual(got, [('wheel_0_joint', 'swapped'), ('wheel_2_joint', 'mirrored'),
                               ('wheel_3_joint', 'swapped')])
        for f in findings:
            if f['finding'] == 'mirrored':
                self.assertIn('direction: -1 for wheel_2_joint', f['fix'])
            else:
                self.assertIn('exchange the entries of wheel_0_joint and wheel_3_joint', f['fix'])


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_wheel_check_camera', WheelCheckCamera)
