#!/usr/bin/env python3
"""rostest: a bad parameter stops the control-loop and follower nodes with a message that
names the parameter, its value and what is allowed."""
import subprocess
import unittest

import roslib.packages
import rospy
import rostest

NODE = roslib.packages.find_node('omni_control', 'control_loop_node')[0]
FOLLOWER = roslib.packages.find_node('omni_control', 'follower_node')[0]
FUSION = roslib.packages.find_node('omni_control', 'pose_fusion_node')[0]


def run_with(name, *args, node=NODE):
    # A fresh node name per case: private parameters stay on the server after a run.
    proc = subprocess.run([node, '__name:=' + name] + list(args),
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

    def test_stop_gentler_than_a_slow_down(self):
        code, out = run_with('soft_stop', '_linear/stop_deceleration:=0.5')
        self.assertNotEqual(code, 0)
        self.assertIn('linear/stop_deceleration is 0.5', out)
        self.assertIn('>= linear/max_deceleration (1.2)', out)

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

    def test_bad_kinematics(self):
        # A kinematics YAML as base.launch loads it (kinematics:=FILE) into ~kinematics.
        rospy.set_param('/bad_radius/kinematics', {'wheel_radius': [0.05, 0.05, 0.5, 0.05], 'wheel_distance': 0.15})
        code, out = run_with('bad_radius')
        self.assertNotEqual(code, 0)
        self.assertIn('/bad_radius/kinematics/wheel_radius[2] is 0.5', out)
        self.assertIn('wheel_2_joint', out)
        rospy.set_param('/no_distance/kinematics', {'wheel_radius': [0.05, 0.05, 0.05, 0.05]})
        code, out = run_with('no_distance')
        self.assertNotEqual(code, 0)
        self.assertIn('/no_distance/kinematics/wheel_distance', out)
        self.assertIn('is not set', out)
        rospy.set_param('/three_radii/kinematics', {'wheel_radius': [0.05, 0.05, 0.05], 'wheel_distance': 0.15})
        code, out = run_with('three_radii')
        self.assertNotEqual(code, 0)
        self.assertIn('wheel_radius has 3 values', out)

    def test_unknown_joint(self):
        # roscpp parses only scalars on the command line: set the list on the server.
        rospy.set_param('/bad_joint/joints', ['wheel_0_joint', 'wheel_9_joint', 'wheel_2_joint'])
        code, out = run_with('bad_joint')
        self.assertNotEqual(code, 0)
        self.assertIn('wheel_9_joint', out)

    def load_cunet(self, ns):
        import yaml
        path = roslib.packages.get_pkg_dir('omni_hw') + '/config/cunet.yaml'
        rospy.set_param(ns, yaml.safe_load(open(path)))

    def test_cunet_overlapping_blocks(self):
        self.load_cunet('/cunet_overlap')
        rospy.set_param('/cunet_overlap/cunet/drivers/wheel_1_joint/first_block', 9)
        code, out = run_with('cunet_overlap', '_hardware:=cunet')
        self.assertNotEqual(code, 0)
        self.assertIn('both own block 9', out)

    def test_cunet_board_transport_is_not_faked(self):
        self.load_cunet('/cunet_board')
        code, out = run_with('cunet_board', '_hardware:=cunet', '_cunet/transport:=board')
        self.assertNotEqual(code, 0)
        self.assertIn('no CUnet board driver', out)
        self.assertIn('allowed now: udp, shm', out)

    def test_cunet_bad_direction_and_missing_map(self):
        self.load_cunet('/cunet_dir')
        rospy.set_param('/cunet_dir/cunet/drivers/wheel_3_joint/direction', 0)
        code, out = run_with('cunet_dir', '_hardware:=cunet')
        self.assertNotEqual(code, 0)
        self.assertIn('wheel_3_joint/direction', out)
        code, out = run_with('cunet_none', '_hardware:=cunet')
        self.assertNotEqual(code, 0)
        self.assertIn('cunet/joints', out)

    def test_follower_negative_gain(self):
        code, out = run_with('f_gain', '_linear/kp:=-1.0', node=FOLLOWER)
        self.assertNotEqual(code, 0)
        self.assertIn('linear/kp', out)
        self.assertIn('-1', out)
        self.assertIn('[0, 50]', out)

    def test_follower_bad_workspace(self):
        rospy.set_param('/f_ws/workspace', [0.0, 0.0, 1.0, 1.0, 2.0])
        code, out = run_with('f_ws', node=FOLLOWER)
        self.assertNotEqual(code, 0)
        self.assertIn('workspace', out)
        self.assertIn('5 numbers', out)

    def test_follower_goal_outside_the_workspace(self):
        code, out = run_with('f_goal', '_goal_x:=3.0', '_goal_y:=2.0', node=FOLLOWER)
        self.assertNotEqual(code, 0)
        self.assertIn('goal_x', out)
        self.assertIn('outside the workspace', out)

    def test_follower_pose_timeout_above_one_second(self):
        code, out = run_with('f_pose_timeout', '_pose_timeout:=2.0', node=FOLLOWER)
        self.assertNotEqual(code, 0)
        self.assertIn('pose_timeout', out)
        self.assertIn('is 2', out)
        self.assertIn('(0, 1]', out)

    def test_fusion_camera_timeout_above_one_second(self):
        code, out = run_with('fu_camera_timeout', '_camera_timeout:=1.5', node=FUSION)
        self.assertNotEqual(code, 0)
        self.assertIn('camera_timeout', out)
        self.assertIn('is 1.5', out)
        self.assertIn('(0, 1]', out)


if __name__ == '__main__':
    rostest.rosrun('omni_control', 'bad_parameters', BadParameters)
