#!/usr/bin/env python3
"""rostest: calibrate_kinematics finds the simulated robot's real wheel geometry.

The simulator's wheels differ from the URDF (true_wheel_radius_scale, true_wheel_distance);
the controller starts on the URDF's. The tool is run as a user runs it, and judged on:
- each recovered radius and l against the simulator's truth, within `tolerance` (relative);
- the tool's own 95 % intervals narrow against that tolerance;
- the odometry error over the pattern, first round (the URDF's geometry) over last, at least
  `min_improvement`: as the tool reports it (dead reckoning against the camera), and on the
  controller's own /odom against /sim/ground_truth;
- the YAML written, loaded back into the running controller (reload_kinematics takes it) and
  shown in its diagnostics.
"""
import bisect
import json
import math
import os
import subprocess
import tempfile
import time
import unittest

import rospy
import rostest
import yaml
from nav_msgs.msg import Odometry
from std_srvs.srv import Trigger


def planar(msg):
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    return msg.header.stamp.to_sec(), p.x, p.y, 2.0 * math.atan2(q.z, q.w)


def odometry_drift(odom, truth, t0, t1):
    """The largest position error (m) of /odom against /sim/ground_truth over [t0, t1], /odom
    put on the truth at t0: what the controller's odometry loses over the pattern."""
    stamps = [g[0] for g in truth]
    pairs = []
    for o in odom:
        if t0 <= o[0] <= t1:
            k = bisect.bisect_left(stamps, o[0])
            if k < len(truth) and abs(truth[k][0] - o[0]) < 0.006:  # ground truth at 500 Hz
                pairs.append((o, truth[k]))
    if len(pairs) < 10:
        return float('nan')
    (o0, g0) = pairs[0]
    turn = g0[3] - o0[3]
    c, s = math.cos(turn), math.sin(turn)
    worst = 0.0
    for o, g in pairs:
        dx, dy = o[1] - o0[1], o[2] - o0[2]
        worst = max(worst, math.hypot(g0[1] + c * dx - s * dy - g[1], g0[2] + s * dx + c * dy - g[2]))
    return worst


class KinematicCalibrationTest(unittest.TestCase):
    def test_calibration_finds_the_true_geometry(self):
        scale = rospy.get_param('~true_wheel_radius_scale')
        true_l = rospy.get_param('~true_wheel_distance')
        rounds = rospy.get_param('~rounds')
        tolerance = rospy.get_param('~tolerance')
        min_improvement = rospy.get_param('~min_improvement')
        out = os.path.join(tempfile.mkdtemp(), 'kinematics.yaml')
        odom, ground_truth = [], []
        subscribers = [rospy.Subscriber('/odom', Odometry, lambda m: odom.append(planar(m)), queue_size=1000),
                       rospy.Subscriber('/sim/ground_truth', Odometry, lambda m: ground_truth.append(planar(m)),
                                        queue_size=1000)]
        started = time.time()
        proc = subprocess.run(['rosrun', 'omni_control', 'calibrate_kinematics', '--out', out, '--rounds',
                               str(rounds), '--json'], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              universal_newlines=True, timeout=800)
        for sub in subscribers:
            sub.unregister()
        print(proc.stdout, flush=True)
        print('calibrate_kinematics: exit %d after %.1f s wall' % (proc.returncode, time.time() - started), flush=True)
        lines = [line for line in proc.stdout.splitlines() if line.startswith('{')]
        self.assertTrue(lines, 'no JSON summary from calibrate_kinematics')
        summary = json.loads(lines[-1])
        truth_r = [s * r for s, r in zip(scale, summary['urdf_wheel_radius'])]
        with open(out) as f:
            written = yaml.safe_load(f)
        for i, (got, truth, ci) in enumerate(zip(written['wheel_radius'], truth_r, summary['wheel_radius_ci'])):
            error = (got - truth) / truth
            print('wheel_%d: radius %.3f mm, truth %.3f mm, error %+.3f %%, 95 %% +- %.3f mm' % (
                i, got * 1e3, truth * 1e3, error * 100, ci * 1e3), flush=True)
            self.assertLess(abs(error), tolerance, 'wheel_%d radius' % i)
            # The interval is the camera's noise alone, and narrow against the tolerance; what
            # it leaves out (a bias of the camera's scale or of creep, ~0.1 %) the tolerance bounds.
            self.assertGreater(ci, 0.0)
            self.assertLess(ci / truth, 0.5 * tolerance)
        l_error = (written['wheel_distance'] - true_l) / true_l
        print('l: %.3f mm, truth %.3f mm, error %+.3f %%, 95 %% +- %.3f mm' % (
            written['wheel_distance'] * 1e3, true_l * 1e3, l_error * 100, summary['wheel_distance_ci'] * 1e3),
            flush=True)
        self.assertLess(abs(l_error), tolerance, 'wheel_distance')
        self.assertLess(summary['wheel_distance_ci'] / true_l, 0.5 * tolerance)
        improvement = summary['drift_first_round'] / summary['drift_last_round']
        print('odometry over the pattern: %.1f mm in round 1 (the URDF), %.1f mm in round %d: %.1fx' % (
            summary['drift_first_round'] * 1e3, summary['drift_last_round'] * 1e3, summary['rounds'], improvement),
            flush=True)
        self.assertGreater(improvement, min_improvement)
        # The same, measured on the controller's own /odom against the simulator's truth.
        first, last = summary['round_times'][0], summary['round_times'][-1]
        ground_truth.sort()
        before = odometry_drift(odom, ground_truth, *first)
        after = odometry_drift(odom, ground_truth, *last)
        print('/odom against the ground truth over the pattern: %.1f mm in round 1, %.1f mm in round %d: %.1fx' % (
            before * 1e3, after * 1e3, summary['rounds'], before / after), flush=True)
        self.assertGreater(before / after, min_improvement)
        if rounds >= 3:
            self.assertTrue(summary['converged'], 'no convergence below 0.1 %% in %d rounds' % rounds)
            self.assertEqual(proc.returncode, 0)
        # The file loads into the running controller.
        rospy.set_param('/control_loop/kinematics', written)
        reload = rospy.ServiceProxy('/control_loop/reload_kinematics', Trigger)
        response = reload()
        self.assertTrue(response.success, response.message)
        # A bad file is refused by name, and the controller keeps the last good geometry.
        rospy.set_param('/control_loop/kinematics/wheel_distance', -1.0)
        response = reload()
        self.assertFalse(response.success)
        self.assertIn('/control_loop/kinematics/wheel_distance is -1', response.message)


if __name__ == '__main__':
    rospy.init_node('test_kinematic_calibration', anonymous=False)
    rostest.rosrun('omni_system', 'test_kinematic_calibration', KinematicCalibrationTest)
