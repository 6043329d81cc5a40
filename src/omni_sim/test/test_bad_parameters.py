#!/usr/bin/env python3
"""rostest: a bad parameter of the simulated base, the simulated camera or the CUnet driver
simulator stops the node with a message that names the parameter, its value and what is allowed."""
import subprocess
import unittest

import roslib.packages
import rospy
import rostest
import yaml

CONTROL_LOOP = roslib.packages.find_node('omni_control', 'control_loop_node')[0]
DRIVER_SIM = roslib.packages.find_node('omni_sim', 'cunet_driver_sim')[0]
NODELET = roslib.packages.find_node('nodelet', 'nodelet')[0]


def run_with(node, name, *args):
    # A fresh node name per case: private parameters stay on the server after a run.
    proc = subprocess.run([node, '__name:=' + name] + list(args), capture_output=True, text=True, timeout=30)
    return proc.returncode, proc.stdout + proc.stderr


def load_bus(ns):
    """The bus of omni_hw's cunet.yaml under `ns`, as driver_sim.launch loads it."""
    path = roslib.packages.get_pkg_dir('omni_hw') + '/config/cunet.yaml'
    rospy.set_param(ns, yaml.safe_load(open(path)))


class SimBadParameters(unittest.TestCase):

    def test_unknown_floor(self):
        code, out = run_with(CONTROL_LOOP, 'bullet_floor', '_hardware:=bullet', '_floor:=ice')
        self.assertNotEqual(code, 0)
        self.assertIn('ice', out)
        self.assertIn('carpet', out)

    def test_physics_step_out_of_range(self):
        code, out = run_with(CONTROL_LOOP, 'bullet_step', '_hardware:=bullet', '_physics/step:=0.5')
        self.assertNotEqual(code, 0)
        self.assertIn('physics/step', out)
        self.assertIn('0.5', out)

    def test_true_wheels_out_of_range(self):
        rospy.set_param('/bullet_wheels/true_wheel_radius_scale', [1.0, 1.5, 1.0, 1.0])
        code, out = run_with(CONTROL_LOOP, 'bullet_wheels', '_hardware:=bullet')
        self.assertNotEqual(code, 0)
        self.assertIn('/bullet_wheels/true_wheel_radius_scale is 1.5', out)
        self.assertIn('[0.8, 1.2]', out)
        code, out = run_with(CONTROL_LOOP, 'bullet_distance', '_hardware:=bullet', '_true_wheel_distance:=0.3')
        self.assertNotEqual(code, 0)
        self.assertIn('/bullet_distance/true_wheel_distance is 0.3', out)

    def test_clock_rate_above_the_loop_rate(self):
        code, out = run_with(CONTROL_LOOP, 'bullet_clock', '_hardware:=bullet', '_clock_rate:=2000.0')
        self.assertNotEqual(code, 0)
        self.assertIn('clock_rate', out)

    def test_sim_camera_bad_colours_light_and_decoy(self):
        for i, (name, value, shown, allowed) in enumerate((
                ('marker_center_rgb', '[2.0, 0.0, 0.5]', '[2, 0, 0.5]', 'three numbers in [0, 1]'),
                ('marker_heading_rgb', 'green', "'green'", 'three numbers in [0, 1]'),
                ('marker_heading_rgb', '[0.1, 0.2]', '[0.1, 0.2]', 'three numbers in [0, 1]'),
                ('decoy_markers', '[0.5, .inf, 0.0]', '[0.5, inf, 0]', '[x, y, yaw]'),
                ('light', '-0.5', '-0.5', '[0, 10]'))):
            node = 'bad_camera_%d' % i
            rospy.set_param('/%s/%s' % (node, name), yaml.safe_load(value))  # as sim.launch's rosparam
            code, out = run_with(NODELET, node, 'standalone', 'omni_sim/SimCamera')
            self.assertNotEqual(code, 0, out)
            self.assertIn("parameter '/%s/%s' is %s" % (node, name, shown), out)
            self.assertIn(allowed, out)

    def test_driver_sim_bad_fraction(self):
        load_bus('/ds_bad')
        code, out = run_with(DRIVER_SIM, 'ds_bad', '_driver_sim/drop_fraction:=2.0')
        self.assertNotEqual(code, 0)
        self.assertIn('driver_sim/drop_fraction', out)
        self.assertIn('[0, 1]', out)

    def test_driver_bad_gain(self):
        load_bus('/ds_gain')
        code, out = run_with(DRIVER_SIM, 'ds_gain', '_driver/kp:=-2.0')
        self.assertNotEqual(code, 0)
        self.assertIn('driver/kp', out)
        self.assertIn('-2', out)


if __name__ == '__main__':
    rospy.init_node('sim_bad_parameters')
    rostest.rosrun('omni_sim', 'test_bad_parameters', SimBadParameters)
