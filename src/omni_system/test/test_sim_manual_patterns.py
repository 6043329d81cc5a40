#!/usr/bin/env python3
"""rostest: the paper's manual experiments (figs. 5-9) on the Bullet fake hardware, carpet.

Each pattern is driven through /cmd_vel in lockstep with the simulator, and the ground
truth displacement is compared with the ideal motion: the base controller's limited twist
integrated with perfect wheels (omni_system.sim_client.ideal_motion).

Tolerances, from the carpet slip model (omni_hw floorByName: mu 0.9, creep 2 mm/s per N)
and the drivers:
- creep: speeding up at 0.8 m/s² takes 1.9 N per driving wheel, so 4 mm/s of creep for the
  0.25-0.5 s of a ramp: under 2 mm per pattern, and nothing at constant speed;
- the drivers' PI loops lag a ramp by about their 10 ms time constant, and their integral
  takes the lag back: under 1 mm left;
- so 3 mm + 1 % of the path, and 0.5 deg + 1 % of the angle turned (the turning traction is
  only 0.3 N per wheel).
"""
import math
import unittest

import rospy
import rostest

from omni_system.sim_client import SimClient, ideal_motion, relative

PATTERNS = [
    ('forward', 0.2, 0.0, 0.0, 2.0),
    ('sideways', 0.0, 0.2, 0.0, 2.0),
    ('diagonal', 0.2 / math.sqrt(2), 0.2 / math.sqrt(2), 0.0, 2.0),
    ('turn on the spot', 0.0, 0.0, 1.0, 3.0),
    ('circle r=0.3 m', 0.15, 0.0, 0.5, 4.0 * math.pi),
]


class ManualPatterns(unittest.TestCase):
    def test_patterns_follow_the_ideal_motion(self):
        client = SimClient()
        t = client.register(until=0.5)
        t = client.idle(t, 0.5)  # settle on the suspension
        for name, vx, vy, wz, seconds in PATTERNS:
            start = client.truth_pose()
            odom_start = client.odom_pose()
            t0 = t
            first = len(client.commands)
            t = client.drive(t, vx, vy, wz, seconds)
            t = client.idle(t, 1.0)  # timeout, deceleration, settle
            got = relative(start, client.truth_pose())
            want, path, turned = ideal_motion(client.commands[first:], t0, t)
            pos_err = math.hypot(got[0] - want[0], got[1] - want[1])
            yaw_err = math.degrees(abs(math.remainder(got[2] - want[2], 2 * math.pi)))
            pos_tol = 0.003 + 0.01 * path
            yaw_tol = 0.5 + 0.01 * math.degrees(turned)
            print(f'{name:<18} ground truth ({got[0]:+.4f}, {got[1]:+.4f}, {math.degrees(got[2]):+7.2f} deg)'
                  f'  ideal ({want[0]:+.4f}, {want[1]:+.4f}, {math.degrees(want[2]):+7.2f} deg)'
                  f'  error {pos_err * 1000:.2f} mm (tol {pos_tol * 1000:.1f}), {yaw_err:.3f} deg (tol {yaw_tol:.2f})',
                  flush=True)
            self.assertLess(pos_err, pos_tol, name)
            self.assertLess(yaw_err, yaw_tol, name)
            # Wheel odometry agrees with the ground truth on carpet: the same creep bound.
            odom = relative(odom_start, client.odom_pose())
            odom_err = math.hypot(odom[0] - got[0], odom[1] - got[1])
            self.assertLess(odom_err, pos_tol, name + ' (odometry)')
        client.release()


if __name__ == '__main__':
    rospy.init_node('test_manual_patterns')
    rostest.rosrun('omni_control', 'test_manual_patterns', ManualPatterns)
