#!/usr/bin/env python3
"""rostest: the simulated camera (omni_sim/SimCamera) in lockstep with the simulator.

The test is a lockstep client of the simulator itself (omni_system.sim_client), and so is
the camera. It checks:
  - images: 320x240 bgr8, frame camera_optical_frame, stamped k / 30 s (within 1 us) plus the
    camera_clock_offset (a camera PC's clock ahead; everything below is on the capture times,
    stamp - offset), one frame period apart, none missing, none repeated;
  - camera_info: the seed camera's YAML, with the image's header;
  - content: the blue ball's pixel centroid (HSV threshold) within 1 px of the pinhole
    projection of the ground-truth marker position, computed here from the camera
    convention (h = 1.83 m, tilt 45.47 deg), at the start pose and while the robot drives;
  - lockstep: over N seconds of simulated time that only the camera holds back, N * 30 +- 1
    frames arrive; and after each frame the camera lets the simulator run only to the first
    cycle at or after the next frame time (its /sim/sync messages), never further;
  - diagnostics show the clock offset, and an offset out of range stops the nodelet with a
    message naming the parameter, the value and the range.
(Arrival times are not compared across topics: rospy delivers each topic on its own thread,
in bursts, so the /clock seen when an image arrives says little.)
"""
import bisect
import math
import os
import subprocess
import sys
import threading
import time
import unittest

import cv2
import numpy as np
import roslib.packages
import rospkg
import rospy
import rostest
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from omni_msgs.msg import SimSync
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image

from omni_system.sim_client import SimClient

FPS = 30.0
HEIGHT = 1.83
TILT = math.radians(45.47)
MARKER = np.array([0.0, 0.0, 0.20])  # blue ball in base_link
START = (0.2, 2.0, 0.5)


def report(text):
    """A result line, shown in the test's stdout log (unittest captures print)."""
    sys.__stdout__.write(text + '\n')
    sys.__stdout__.flush()


def rotation(q):
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def project(K, p_world):
    """Pinhole projection through the true camera: centre (0, 0, h), optical axes in world
    x_opt = (1, 0, 0), y_opt = (0, -cos t, -sin t), z_opt = (0, sin t, -cos t)."""
    s, c = math.sin(TILT), math.cos(TILT)
    R_ow = np.array([[1.0, 0.0, 0.0], [0.0, -c, -s], [0.0, s, -c]])
    p = R_ow @ (np.asarray(p_world) - np.array([0.0, 0.0, HEIGHT]))
    return K[0] * p[0] / p[2] + K[2], K[4] * p[1] / p[2] + K[5]


def blue_centroid(img, near):
    """Centroid of the blue component closest to `near` (hue 205..250 deg, S >= 100, V >= 40)."""
    hsv = cv2.cvtColor(img, cv2.COLOR_BGR2HSV)
    mask = cv2.inRange(hsv, (103, 100, 40), (125, 255, 255))
    n, _, stats, centroids = cv2.connectedComponentsWithStats(mask)
    best = None
    for i in range(1, n):
        d = math.hypot(centroids[i][0] - near[0], centroids[i][1] - near[1])
        if stats[i, cv2.CC_STAT_AREA] >= 5 and (best is None or d < best[0]):
            best = (d, centroids[i])
    return None if best is None else best[1]


class SimCameraTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.images = []      # (stamp, msg, clock seen when it arrived)
        self.infos = {}       # stamp -> CameraInfo
        self.truth = []       # (stamp, position, quaternion), in order
        self.truth_stamps = []
        self.clock = 0.0
        self.camera_syncs = []  # the camera's `until`, in the order sent
        # Read before subscribing: the callbacks use them.
        self.latency = rospy.get_param('/sim_camera/latency', 0.0)
        self.offset = rospy.get_param('/sim_camera/camera_clock_offset', 0.0)
        rospy.Subscriber('/sim/sync', SimSync, self.on_sync, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber('/clock', Clock, self.on_clock, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber('/sim/ground_truth', Odometry, self.on_truth, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber('/camera/image_raw', Image, self.on_image, queue_size=None, tcp_nodelay=True,
                         buff_size=2 ** 24)
        rospy.Subscriber('/camera/camera_info', CameraInfo, self.on_info, queue_size=None, tcp_nodelay=True)
        path = os.path.join(rospkg.RosPack().get_path('omni_vision'), 'config', 'seed_camera.yaml')
        with open(path) as f:
            self.yaml = yaml.safe_load(f)
        self.diagnostics = []  # the sim camera's key/value pairs, newest last
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=None)

    def on_diag(self, msg):
        for s in msg.status:
            if s.name.startswith('sim_camera') or s.name.startswith('/sim_camera'):
                with self.lock:
                    self.diagnostics.append({kv.key: kv.value for kv in s.values})

    def on_clock(self, msg):
        with self.lock:
            self.clock = max(self.clock, msg.clock.to_sec())

    def on_sync(self, msg):
        if msg.client.lstrip('/') == 'sim_camera':
            with self.lock:
                self.camera_syncs.append(msg.until.to_sec())

    def on_truth(self, msg):
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), np.array([p.x, p.y, p.z]), (q.x, q.y, q.z, q.w)))
            self.truth_stamps.append(msg.header.stamp.to_sec())

    def on_image(self, msg):
        with self.lock:
            # By capture time: the stamp less the camera clock's offset.
            self.images.append((msg.header.stamp.to_sec() - self.offset, msg, self.clock))

    def on_info(self, msg):
        with self.lock:
            self.infos[msg.header.stamp.to_sec() - self.offset] = msg

    def marker_at(self, t):
        """The blue marker in world at time t, interpolated between ground-truth samples."""
        with self.lock:
            i = bisect.bisect_left(self.truth_stamps, t - 1e-9)
            if i == 0 or i >= len(self.truth):
                if i < len(self.truth) and abs(self.truth[i][0] - t) < 1e-6:
                    a = b = self.truth[i]
                else:
                    return None
            else:
                a, b = self.truth[i - 1], self.truth[i]
        w = 0.0 if b[0] == a[0] else (t - a[0]) / (b[0] - a[0])
        pa = a[1] + rotation(a[2]) @ MARKER
        pb = b[1] + rotation(b[2]) @ MARKER
        return (1 - w) * pa + w * pb

    def wait_for_frames(self, t_end, timeout=10.0):
        """Waits until the last image due by t_end (stamp + latency <= t_end) has arrived."""
        last = math.floor((t_end - self.latency) * FPS + 1e-6) / FPS
        wall_end = time.monotonic() + timeout
        while time.monotonic() < wall_end and not rospy.is_shutdown():
            with self.lock:
                if any(abs(s - last) < 1e-6 for s, _, _ in self.images[-5:]):
                    break
            time.sleep(0.01)
        time.sleep(0.2)  # and anything still in flight
        with self.lock:
            return list(self.images)

    def frames_in(self, images, t0, t1):
        """The images published in (t0, t1]: stamped in (t0, t1] - latency."""
        L = self.latency
        return [(s, m, c) for s, m, c in images if t0 - L + 1e-6 < s <= t1 - L + 1e-6]

    def check_centroids(self, frames, label):
        errors = []
        K = None
        for stamp, msg, _ in frames:
            K = self.infos[stamp].K if stamp in self.infos else self.yaml['camera_matrix']['data']
            marker = self.marker_at(stamp)
            if marker is None:
                continue
            expected = project(K, marker)
            img = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, 3)
            found = blue_centroid(img, expected)
            self.assertIsNotNone(found, f'no blue ball in the image at {stamp:.3f} s')
            errors.append(math.hypot(found[0] - expected[0], found[1] - expected[1]))
        self.assertGreater(len(errors), 0.9 * len(frames), 'ground truth missing around the frames')
        report(f'{label}: blue centroid vs projected ground truth over {len(errors)} frames: '
               f'mean {np.mean(errors):.3f} px, max {np.max(errors):.3f} px')
        self.assertLess(max(errors), 1.0)

    def check_sequence(self, frames, t0, seconds, label):
        stamps = [s for s, _, _ in frames]
        ks = [round(s * FPS) for s in stamps]
        for s, k in zip(stamps, ks):
            self.assertLess(abs(s - k / FPS), 1e-6, f'stamp {s:.9f} is not a multiple of 1/30 s')
        for a, b in zip(ks, ks[1:]):
            self.assertEqual(b - a, 1, f'{label}: frames {a} then {b}')
        expected = seconds * FPS
        report(f'{label}: {len(frames)} frames over {seconds:.1f} s of simulated time '
               f'(expected {expected:.0f})')
        self.assertLessEqual(abs(len(frames) - expected), 1)

    def test_sim_camera(self):
        client = SimClient()
        t = client.register(until=0.5)
        t = client.idle(t, 0.5)  # 1.0 s
        images = self.wait_for_frames(t)

        # Format, stamps and camera_info.
        self.assertGreater(len(images), 0, 'no image on /camera/image_raw')
        first_k = round(images[0][0] * FPS)
        self.assertEqual(first_k, 1, 'the camera, a lockstep client from the start, begins at 1/30 s')
        for stamp, msg, _ in images:
            self.assertEqual((msg.width, msg.height, msg.encoding), (320, 240, 'bgr8'))
            self.assertEqual(msg.step, 3 * 320)
            self.assertEqual(len(msg.data), 3 * 320 * 240)
            self.assertEqual(msg.header.frame_id, 'camera_optical_frame')
        self.check_sequence(self.frames_in(images, 0.0, t), 0.0, t - self.latency, 'start')
        with self.lock:
            infos = dict(self.infos)
        stamp = images[-1][0]
        self.assertIn(stamp, infos, 'no camera_info with the stamp of the image')
        info = infos[stamp]
        y = self.yaml
        self.assertEqual(info.header.frame_id, 'camera_optical_frame')
        self.assertEqual((info.width, info.height), (y['image_width'], y['image_height']))
        self.assertEqual(info.distortion_model, y['distortion_model'])
        np.testing.assert_allclose(info.K, y['camera_matrix']['data'])
        np.testing.assert_allclose(info.D, y['distortion_coefficients']['data'])
        np.testing.assert_allclose(info.R, y['rectification_matrix']['data'])
        np.testing.assert_allclose(info.P, y['projection_matrix']['data'])

        # The robot at its start pose: the projection computed from the start pose itself.
        c, s = math.cos(START[2]), math.sin(START[2])
        start_marker = np.array([START[0], START[1], 0.0]) + np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ MARKER
        expected = project(info.K, start_marker)
        msg = images[-1][1]
        found = blue_centroid(np.frombuffer(msg.data, np.uint8).reshape(240, 320, 3), expected)
        self.assertIsNotNone(found)
        start_error = math.hypot(found[0] - expected[0], found[1] - expected[1])
        report(f'start pose: blue centroid {found[0]:.2f}, {found[1]:.2f} px, projection '
               f'{expected[0]:.2f}, {expected[1]:.2f} px: {start_error:.3f} px off')
        self.assertLess(start_error, 1.0)
        self.check_centroids(self.frames_in(images, 0.0, t), 'start')

        # Driving (both clients in lockstep): every frame shows the ground truth of its stamp.
        t0 = t
        t = client.drive(t, 0.2, 0.1, 0.6, 2.0)
        t = client.idle(t, 0.2)
        images = self.wait_for_frames(t)
        frames = self.frames_in(images, t0, t)
        self.check_sequence(frames, t0, t - t0, 'driving')
        self.check_centroids(frames, 'driving')

        # Only the camera holds the simulation back for N seconds of simulated time.
        N = 3.0
        t0 = t
        wall0 = time.monotonic()
        client.sync(t0 + N)
        client.wait_until(t0 + N, timeout=60.0)
        report(f'free run: {N:.1f} s of simulated time in {time.monotonic() - wall0:.2f} s of wall time')
        images = self.wait_for_frames(t0 + N)
        frames = self.frames_in(images, t0, t0 + N)
        self.check_sequence(frames, t0, N, 'free run')
        # The camera let the simulator run one frame at a time: to the first 2 ms cycle at or
        # after each next publication time, frame time + latency (rarely a cycle time).
        with self.lock:
            syncs = [u - self.latency for u in self.camera_syncs if t0 < u <= t0 + N + 0.1]
        distinct = sorted(set(round(u, 9) for u in syncs))
        self.assertEqual(syncs, sorted(syncs), 'the camera moved its sync time back')
        ks = [math.floor(u * FPS) for u in distinct]
        for u, k in zip(distinct, ks):
            self.assertLess(u - k / FPS, 0.002 + 1e-6, f'sync until {u:.6f} runs past the frame at {k / FPS:.6f}')
        for a, b in zip(ks, ks[1:]):
            self.assertEqual(b - a, 1, f'sync until frames {a} then {b}: the camera skipped ahead')
        report(f'free run: the camera sent {len(distinct)} sync times, one per frame, each less than a '
               f'2 ms cycle after its frame time (max {max(u - k / FPS for u, k in zip(distinct, ks)) * 1000:.3f} ms)')
        self.assertGreaterEqual(len(distinct), N * FPS - 1)

        # The diagnostics show the clock offset.
        with self.lock:
            diags = list(self.diagnostics)
        self.assertTrue(diags, 'no sim camera diagnostics')
        key = 'camera clock offset (s, stamps = capture time + this)'
        self.assertIn(key, diags[-1])
        self.assertAlmostEqual(float(diags[-1][key]), self.offset, places=9)
        report(f'clock offset {self.offset:+.3f} s: every stamp is k/30 s + offset; diagnostics say {diags[-1][key]}')
        client.release()

    def test_sim_camera_bad_clock_offset(self):
        # After test_sim_camera (alphabetical order): the simulator waits for that one's client.
        nodelet = roslib.packages.find_node('nodelet', 'nodelet')[0]
        for value, shown in (('20.0', '20'), ('-10.5', '-10.5')):
            proc = subprocess.run([nodelet, 'standalone', 'omni_sim/SimCamera', '__name:=bad_offset',
                                   '_camera_clock_offset:=' + value], capture_output=True, text=True, timeout=30)
            out = proc.stdout + proc.stderr
            self.assertNotEqual(proc.returncode, 0, out)
            self.assertIn("parameter '/bad_offset/camera_clock_offset' is " + shown + '; allowed: a number in [-10, 10]',
                          out)


if __name__ == '__main__':
    rospy.init_node('test_sim_camera')
    rostest.rosrun('omni_vision', 'test_sim_camera', SimCameraTest)
