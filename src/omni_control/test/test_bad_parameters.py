#!/usr/bin/env python3
"""rostest: a bad parameter stops the control-loop node with a message that names the
parameter, its value and what is allowed."""
import subprocess
import unittest

import roslib.packages
import rospy
import rostest

NODE = roslib.packages.find_node('omni_control', 'control_loop_node')[0]


def run_with(name, *args):
    # A fresh node name per case: private parameters stay on the server after a run.
    proc = subprocess.run([NODE, '__name:=' + name] + list(args),
                          capture_output=True, text=True, timeout=30)
    return proc.returncode, proc.stdout + proc.stderr


class BadParameters(unittest.TestCase):
    def test_negative_loop_rate(self):
        code, out = run_with('negative_rate', '_loop_rate:=-5.0')
        self.assertNotEqual(code, 0)
        self.assertIn('loop_rate', out)
        self.assertIn('-5', out)
        self.assertIn('(0, 5000]', out)

    def test_zero_deceleration(self):
        code, out = run_with('zero_decel', '_linear/max_deceleration:=0.0')
        self.assertNotEqual(code, 0)
        self.assertIn('linear/max_deceleration', out)

    def test_unknown_hardware(self):
        code, out = run_with('bad_hw', '_hardware:=warp_drive')
        self.assertNotEqual(code, 0)
        self.assertIn('warp_drive', out)
        self.assertIn('loopback', out)

    def test_wrong_type(self):
        code, out = run_with('wrong_type', '_odom_frame:=3')
        self.assertNotEqual(code, 0)
        self.assertIn('odom_frame', out)
        self.assertIn('string', out)

    def test_unknown_joint(self):
        # roscpp parses only scalars on the command line: set the list on the server.
        rospy.set_param('/bad_joint/joints', ['wheel_0_joint', 'wheel_9_joint', 'wheel_2_joint'])
        code, out = run_with('bad_joint')
        self.assertNotEqual(code, 0)
        self.assertIn('wheel_9_joint', out)


if __name__ == '__main__':
    rostest.rosrun('omni_control', 'bad_parameters', BadParameters)
