#!/usr/bin/env python3
"""rostest: on floor:=hard, slip shows in wheel odometry against the ground truth.

The hard floor gives 0.15 × 9.8 = 1.5 N of traction per wheel, less than the 1.9 N and
2.8 N that speeding up (0.8 m/s²) and braking (1.2 m/s²) at the default limits need from
the two wheels that drive an axis; so at every change of direction the base slides.

The wheel-consistency residual (projection of the rim speeds on (1, 1, -1, -1)/2, computed
here from /joint_states) cannot see that slip: every driver holds its wheel at its target
speed, and the targets come from the inverse kinematics, so the wheels agree with a rigid
motion while the whole base slides. It stays at the few mm/s of the drivers' tracking
transients. It rises when one wheel disagrees: here a wheel blocked mechanically (fault
injection, /sim/set_wheel_fault) while the base drives sideways on it.
"""
import math
import threading
import unittest

import rospy
import rostest
from omni_msgs.srv import SetWheelFault
from sensor_msgs.msg import JointState

from omni_system.sim_client import SimClient, relative

R = 0.05


class HardFloor(unittest.TestCase):
    def test_odometry_drifts_and_residual_flags_disagreeing_wheels(self):
        lock = threading.Lock()
        residual = {'now': 0.0}

        def on_joints(msg):
            q = msg.velocity
            with lock:
                residual['now'] = abs(R * (q[0] + q[1] - q[2] - q[3])) / 2.0

        rospy.Subscriber('/joint_states', JointState, on_joints)
        client = SimClient()
        t = client.register(until=0.5)
        t = client.idle(t, 0.5)
        start, odom_start = client.truth_pose(), client.odom_pose()

        peaks = {}

        def track(phase):
            def on_step(_t):
                with lock:
                    peaks[phase] = max(peaks.get(phase, 0.0), residual['now'])
            return on_step

        # A square at the limits: shared slip on each braking/speeding-up axis.
        for vx, vy in [(0.4, 0.0), (0.0, 0.4), (-0.4, 0.0), (0.0, -0.4)]:
            t = client.drive(t, vx, vy, 0.0, 1.0, on_step=track('square'))
        t = client.idle(t, 1.0)
        square_odom = relative(odom_start, client.odom_pose())
        square_truth = relative(start, client.truth_pose())
        square_drift = math.hypot(square_odom[0] - square_truth[0], square_odom[1] - square_truth[1])

        # A fast turn while driving.
        t = client.drive(t, 0.4, 0.0, 1.5, 1.5, on_step=track('fast turn'))
        t = client.idle(t, 1.0)
        odom = relative(odom_start, client.odom_pose())
        truth = relative(start, client.truth_pose())
        drift = math.hypot(odom[0] - truth[0], odom[1] - truth[1])
        yaw_drift = math.degrees(abs(math.remainder(odom[2] - truth[2], 2 * math.pi)))

        # Wheel 2 blocked while the base drives sideways (wheels 2 and 3 drive y).
        rospy.wait_for_service('/sim/set_wheel_fault', timeout=10)
        fault = rospy.ServiceProxy('/sim/set_wheel_fault', SetWheelFault)
        self.assertTrue(fault(joint='wheel_2_joint', stalled=True, encoder_glitch=0).success)
        self.assertFalse(fault(joint='wheel_9_joint', stalled=True, encoder_glitch=0).success)
        t = client.drive(t, 0.0, 0.2, 0.0, 1.0, on_step=track('stalled wheel'))
        fault(joint='wheel_2_joint', stalled=False, encoder_glitch=0)
        t = client.idle(t, 1.0)
        client.release()

        print(f'hard floor: after the square, odometry is {square_drift * 1000:.1f} mm off the ground truth; '
              f'after the fast turn {drift * 1000:.1f} mm and {yaw_drift:.2f} deg', flush=True)
        print(f'peak wheel-consistency residual: square {peaks["square"] * 1000:.2f} mm/s, '
              f'fast turn {peaks["fast turn"] * 1000:.2f} mm/s, '
              f'stalled wheel {peaks["stalled wheel"] * 1000:.1f} mm/s', flush=True)
        self.assertGreater(square_drift, 0.01)
        self.assertGreater(drift, square_drift)
        # Shared slip stays below a centimetre per second; a blocked wheel shows at once:
        # half its missing rim speed, 0.1 m/s here, less what the others give up to it.
        self.assertLess(peaks['square'], 0.01)
        self.assertLess(peaks['fast turn'], 0.01)
        self.assertGreater(peaks['stalled wheel'], 0.05)


if __name__ == '__main__':
    rospy.init_node('test_hard_floor')
    rostest.rosrun('omni_control', 'test_hard_floor', HardFloor)
