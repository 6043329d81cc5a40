#!/usr/bin/env python3
"""rostest: `rosrun omni_vision calibrate_colours` on the simulation (calibrate_colours.test).

case shifted: the tracker on the default markers.yaml detects the robot in under half the
frames; the tool fits new ranges and writes a markers YAML; its colour keys, loaded into the
running tracker through dynamic_reconfigure, bring the detection to >= 99 % of the frames,
every pose at the robot's true place. case ambiguous: a second pair of balls in view; the tool
refuses, says why, and writes nothing.
"""
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import dynamic_reconfigure.client
import roslib.packages
import rospy
import rostest
import yaml
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo

from omni_system.sim_client import pose_of

TOOL = roslib.packages.find_node('omni_vision', 'calibrate_colours')[0]
COLOUR_KEYS = ['%s_%s_%s' % (c, ch, end) for c in ('blue', 'green') for ch in ('hue', 'sat', 'val')
               for end in ('min', 'max')]
# A pose of the robot standing still, from a whole-frame search, is within a few mm of the
# truth (vision_accuracy: about 1 mm RMS); a pose from other balls is 0.1 m or more off.
MAX_ERROR = 0.01


def report(text):
    sys.__stdout__.write(text + '\n')
    sys.__stdout__.flush()


class Detections:
    """Frames (camera_info stamps) and the tracker's poses by stamp."""

    def __init__(self):
        self.lock = threading.Lock()
        self.frames, self.poses = [], {}
        self.truth = None
        rospy.Subscriber('/camera/camera_info', CameraInfo, self._on_info, queue_size=200, tcp_nodelay=True)
        rospy.Subscriber('/omni_vision/pose', PoseWithCovarianceStamped, self._on_pose, queue_size=200,
                         tcp_nodelay=True)
        rospy.Subscriber('/sim/ground_truth', Odometry, self._on_truth, queue_size=10)

    def _on_info(self, msg):
        with self.lock:
            self.frames.append(msg.header.stamp.to_nsec())

    def _on_pose(self, msg):
        with self.lock:
            self.poses[msg.header.stamp.to_nsec()] = msg.pose.pose

    def _on_truth(self, msg):
        with self.lock:
            self.truth = pose_of(msg)

    def count(self):
        with self.lock:
            return len(self.frames)

    def measure(self, n, timeout=30.0):
        """Of the next n frames: the share with a pose, and the largest pose error (m)."""
        start = self.count()
        deadline = time.monotonic() + timeout
        while self.count() < start + n + 3 and time.monotonic() < deadline:  # 3 more: their poses are out
            time.sleep(0.05)
        with self.lock:
            frames = self.frames[start:start + n]
            poses = [self.poses[s] for s in frames if s in self.poses]
            truth = self.truth
        self.assertEnough(frames, n)
        errors = [((p.position.x - truth[0]) ** 2 + (p.position.y - truth[1]) ** 2) ** 0.5 for p in poses]
        return len(poses) / len(frames), max(errors, default=0.0), len(frames)

    @staticmethod
    def assertEnough(frames, n):
        if len(frames) < n:
            raise AssertionError('only %d of %d frames came' % (len(frames), n))


def run_tool(*args):
    t0 = time.monotonic()
    proc = subprocess.run([TOOL] + list(args), capture_output=True, text=True, timeout=90)
    out = proc.stdout + proc.stderr
    report('calibrate_colours %s -> exit %d in %.1f s:\n%s' % (' '.join(args), proc.returncode,
                                                               time.monotonic() - t0, out))
    return proc.returncode, out


class CalibrateColours(unittest.TestCase):
    def setUp(self):
        self.det = Detections()
        deadline = time.monotonic() + 60.0
        while self.det.count() < 10 and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertGreaterEqual(self.det.count(), 10, 'no camera frames')
        while self.det.truth is None and time.monotonic() < deadline:
            time.sleep(0.1)

    def test_calibrate_colours(self):
        case = rospy.get_param('~case')
        out_file = os.path.join(tempfile.mkdtemp(), 'markers_calibrated.yaml')
        if case == 'ambiguous':
            code, out = run_tool('--frames', '30', '--out', out_file)
            self.assertEqual(code, 1)
            self.assertIn('refused: two candidate pairs at the balls\' spacing', out)
            self.assertFalse(os.path.exists(out_file))
            return

        before, _, n_before = self.det.measure(90)
        report('[shifted] the default ranges: detection %.1f %% of %d frames' % (100 * before, n_before))
        self.assertLess(before, 0.5)

        t0 = time.monotonic()
        code, out = run_tool('--frames', '100', '--out', out_file)
        took = time.monotonic() - t0
        self.assertEqual(code, 0)
        m = re.search(r'detected in (\d+) \(([\d.]+) %', out)
        self.assertIsNotNone(m, out)
        self.assertGreaterEqual(float(m.group(2)), 99.0)
        self.assertIn('a pose from anything else in 0', out)
        written = yaml.safe_load(open(out_file))
        for key in ('min_area', 'size_tolerance', 'pair_tolerance', 'footprint_inset_px', 'use_roi'):
            self.assertIn(key, written)  # the other keys kept

        client = dynamic_reconfigure.client.Client('/marker_tracker', timeout=10)
        client.update_configuration({k: written[k] for k in COLOUR_KEYS})
        time.sleep(0.5)
        after, worst, n_after = self.det.measure(150)
        ranges = ', '.join('%s %s' % (k, written[k]) for k in COLOUR_KEYS)
        report('[shifted] detection before %.1f %% (%d frames), after %.1f %% (%d frames), worst pose error %.1f mm; '
               'the tool took %.1f s; fitted: %s' % (100 * before, n_before, 100 * after, n_after, 1000 * worst,
                                                    took, ranges))
        self.assertGreaterEqual(after, 0.99)
        self.assertLess(worst, MAX_ERROR)


if __name__ == '__main__':
    rospy.init_node('test_calibrate_colours')
    rostest.rosrun('omni_system', 'test_calibrate_colours', CalibrateColours)
