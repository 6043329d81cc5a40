#!/usr/bin/env python3
"""rostest: intrinsics from real chessboard photos through Debian's camera_calibration.

The photos are OpenCV's samples left01.jpg ... left14.jpg (9x6 inner corners, 640x480; the set
has no left10), from the opencv-doc package. The test
1. packs them as left-NNNN.png into a tarball, as camera_calibration's SAVE does;
2. starts the capture nodelet (a video of the same photos, camera_info_url a file:// URL that
   does not exist yet) and runs `tarfile_calibration.py --mono --size 9x6 --square 0.025
   --upload` against it: the nodelet's camera_info_manager writes the YAML;
3. restarts the nodelet on that YAML: its camera_info carries the calibration (it loaded);
4. checks the calibration against cv2.calibrateCamera on corners found here (cornerSubPix,
   11x11), with the same model (k1, k2, p1, p2; k3 = 0): focal lengths within 5 % and the
   principal point within 10 px. The two fits find their corners differently and trade the focal
   length against k2 on 13 views that never reach the image's corners, so they differ by a few
   per cent (4 % on fx here). It reports the reprojection error of the YAML's K, D over every
   photo (solvePnP per photo, on the corners found here) and requires it below 1 px RMS;
5. runs the tracker on the nodelet's frames: the floor footprint it publishes (the image border
   inset 16 px, cast onto the marker plane) must be the border cast here through the YAML's
   distortion (within 0.1 mm), and far from the cast without it (more than 2 cm somewhere).
"""
import io
import math
import os
import shutil
import signal
import subprocess
import tarfile
import tempfile
import time
import unittest

import cv2
import numpy as np
import roslib.packages
import rospy
import rostest
import yaml
from geometry_msgs.msg import PolygonStamped
from sensor_msgs.msg import CameraInfo

PHOTOS = '/usr/share/doc/opencv-doc/examples/data'
NUMBERS = [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14]
BOARD = (9, 6)
SQUARE = 0.025  # m; any value: intrinsics do not depend on it
NODELET = roslib.packages.find_node('nodelet', 'nodelet')[0]
CALIBRATOR = roslib.packages.find_node('camera_calibration', 'tarfile_calibration.py')[0]
INSET = 16.0  # px, the tracker's footprint_inset_px default
CAMERA_H, TILT = 1.83, math.radians(45.47)  # extrinsics_seed.yaml
MARKER_Z = 0.20  # the centre ball's height (omni.urdf)


def photos():
    out = []
    for n in NUMBERS:
        path = os.path.join(PHOTOS, 'left%02d.jpg' % n)
        image = cv2.imread(path)
        assert image is not None, 'missing %s (the opencv-doc package)' % path
        out.append(image)
    return out


def board_points():
    grid = np.zeros((BOARD[0] * BOARD[1], 3), np.float32)
    grid[:, :2] = np.mgrid[0:BOARD[0], 0:BOARD[1]].T.reshape(-1, 2) * SQUARE
    return grid


def corners_of(image):
    grey = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    ok, corners = cv2.findChessboardCorners(grey, BOARD)
    assert ok
    return cv2.cornerSubPix(grey, corners, (11, 11), (-1, -1),
                            (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.01))


class Intrinsics(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_intrinsics')
        cls.dir = tempfile.mkdtemp(prefix='omni_intrinsics_')
        cls.images = photos()
        cls.tarball = os.path.join(cls.dir, 'calibrationdata.tar.gz')
        with tarfile.open(cls.tarball, 'w:gz') as tar:
            for i, image in enumerate(cls.images):
                ok, png = cv2.imencode('.png', image)
                info = tarfile.TarInfo('left-%04d.png' % i)
                info.size = len(png)
                tar.addfile(info, io.BytesIO(png.tobytes()))
        cls.video = os.path.join(cls.dir, 'board.avi')
        writer = cv2.VideoWriter(cls.video, cv2.VideoWriter_fourcc(*'MJPG'), 10.0, (640, 480))
        for image in cls.images:
            writer.write(image)
        writer.release()
        cls.yaml_path = os.path.join(cls.dir, 'camera.yaml')

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def start(self, args, log_name):
        out = open(os.path.join(self.dir, log_name), 'w')
        proc = subprocess.Popen(args, stdout=out, stderr=subprocess.STDOUT)
        out.close()
        self.addCleanup(self.stop, proc)
        return proc

    @staticmethod
    def stop(proc):
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()

    def capture(self, name):
        return self.start([NODELET, 'standalone', 'omni_vision/Capture', '__name:=capture', '__ns:=/calib',
                           '_video_device:=' + self.video, '_loop:=true', '_fps:=10',
                           '_camera_info_url:=file://' + self.yaml_path], name)

    def log(self, name):
        with open(os.path.join(self.dir, name)) as f:
            return f.read()

    def test_calibration_round_trip(self):
        # 2. Upload to the capture nodelet.
        proc = self.capture('capture1.log')
        rospy.wait_for_service('/calib/camera/set_camera_info', 30)
        result = subprocess.run(['/usr/bin/python3', CALIBRATOR, '--mono', '--size', '%dx%d' % BOARD,
                                 '--square', str(SQUARE), '--upload', self.tarball, 'camera:=/calib/camera'],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
        self.assertEqual(result.returncode, 0, result.stdout[-3000:])
        self.assertTrue(os.path.exists(self.yaml_path), self.log('capture1.log')[-3000:])
        self.stop(proc)
        with open(self.yaml_path) as f:
            calib = yaml.safe_load(f)
        K = np.array(calib['camera_matrix']['data'], float).reshape(3, 3)
        D = np.array(calib['distortion_coefficients']['data'], float)
        self.assertEqual((calib['image_width'], calib['image_height']), (640, 480))
        self.assertEqual(calib['distortion_model'], 'plumb_bob')

        # 3. It loads through camera_info_manager.
        self.capture('capture2.log')
        info = rospy.wait_for_message('/calib/camera/camera_info', CameraInfo, timeout=30)
        np.testing.assert_allclose(np.array(info.K).reshape(3, 3), K, rtol=1e-6)
        np.testing.assert_allclose(np.array(info.D), D, rtol=1e-6, atol=1e-9)

        # 4. Against OpenCV's own calibration of the same corners; the reprojection error.
        corners = [corners_of(image) for image in self.images]
        objects = [board_points()] * len(corners)
        rms, K_cv, D_cv, _, _ = cv2.calibrateCamera(objects, corners, (640, 480), None, None,
                                                    flags=cv2.CALIB_FIX_K3)
        np.testing.assert_allclose(K[[0, 1], [0, 1]], K_cv[[0, 1], [0, 1]], rtol=0.05)
        np.testing.assert_allclose(K[[0, 1], [2, 2]], K_cv[[0, 1], [2, 2]], atol=10.0)
        errors = []
        for obj, img in zip(objects, corners):
            ok, rvec, tvec = cv2.solvePnP(obj, img, K, D)
            self.assertTrue(ok)
            projected, _ = cv2.projectPoints(obj, rvec, tvec, K, D)
            errors.append(np.linalg.norm((projected - img).reshape(-1, 2), axis=1))
        errors = np.concatenate(errors)
        reprojection = float(np.sqrt(np.mean(errors ** 2)))
        print('[intrinsics] camera_calibration: fx %.2f fy %.2f cx %.2f cy %.2f, D %s; cv2.calibrateCamera here: '
              'fx %.2f fy %.2f cx %.2f cy %.2f (its own RMS %.3f px); reprojection error of the YAML over %d photos: '
              '%.3f px RMS, %.3f px max'
              % (K[0, 0], K[1, 1], K[0, 2], K[1, 2], np.array2string(D, precision=4), K_cv[0, 0], K_cv[1, 1],
                 K_cv[0, 2], K_cv[1, 2], rms, len(self.images), reprojection, errors.max()), flush=True)
        self.assertLess(reprojection, 1.0)

        # 5. The tracker's camera model uses the distortion.
        self.start([NODELET, 'standalone', 'omni_vision/MarkerTracker', '__name:=marker_tracker', '__ns:=/calib'],
                   'tracker.log')
        try:
            footprint = rospy.wait_for_message('/calib/omni_vision/footprint', PolygonStamped, timeout=30)
        except rospy.ROSException:
            self.fail('no footprint from the tracker: ' + self.log('tracker.log')[-3000:])
        points = np.array([[p.x, p.y, MARKER_Z] for p in footprint.polygon.points], float)
        self.assertGreater(len(points), 8, 'a distorted border is curved: more than its four corners')

        # The expected outline, cast here: the inset border every 8 px or less, undistorted to convergence,
        # onto the marker plane. The fit (k1, k2 < 0, no k3) folds back before the image's
        # corners: past the radius where r (1 + k1 r^2 + k2 r^4) stops growing no pixel has one
        # ray. Only border pixels inside 95 % of that image radius are judged.
        k1, k2 = D[0], D[1]
        x = (-3 * k1 - math.sqrt(9 * k1 * k1 - 20 * k2)) / (10 * k2) if k2 < 0 else math.inf
        r_max = math.sqrt(x) * (1 + k1 * x + k2 * x * x) if math.isfinite(x) and x > 0 else math.inf
        # The tracker's sampling (camera_model.cpp floorFootprint): n = ceil(length / 8) steps an edge.
        corners = [(INSET, INSET), (640 - 1 - INSET, INSET), (640 - 1 - INSET, 480 - 1 - INSET), (INSET, 480 - 1 - INSET)]
        border = []
        for k in range(4):
            a, b = np.array(corners[k], float), np.array(corners[(k + 1) % 4], float)
            n = max(1, int(math.ceil(np.linalg.norm(b - a) / 8.0)))
            border += [a + (b - a) * i / n for i in range(n)]
        border = np.array(border, float)
        r_image = np.hypot((border[:, 0] - K[0, 2]) / K[0, 0], (border[:, 1] - K[1, 2]) / K[1, 1])
        judged = border[r_image < 0.95 * r_max]
        self.assertGreater(len(judged) / len(border), 0.8, 'too few border pixels inside the fold')
        s, c = math.sin(TILT), math.cos(TILT)
        R_wo = np.array([[1.0, 0.0, 0.0], [0.0, -c, -s], [0.0, s, -c]]).T  # world from optical

        def cast(distortion):
            norm = cv2.undistortPointsIter(judged.reshape(-1, 1, 2), K, distortion, None, None,
                                           (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-12))
            rays = (R_wo @ np.hstack([norm.reshape(-1, 2), np.ones((len(judged), 1))]).T).T
            scale = (MARKER_Z - CAMERA_H) / rays[:, 2]
            return rays[:, :2] * scale[:, None]

        outline = np.vstack([points[:, :2], points[:1, :2]])

        def off_outline(expected):
            a, b = outline[:-1], outline[1:]
            d = []
            for p in expected:
                ab = b - a
                t = np.clip(((p - a) * ab).sum(axis=1) / np.maximum((ab * ab).sum(axis=1), 1e-18), 0.0, 1.0)
                d.append(np.min(np.linalg.norm(a + t[:, None] * ab - p, axis=1)))
            return np.array(d)

        with_d, without_d = off_outline(cast(D)), off_outline(cast(np.zeros(5)))
        print('[intrinsics] footprint: %d vertices; %d of %d border pixels judged (the rest past the fold); the '
              'outline is off the cast through the distortion by %.2f mm at most, off the cast without it by %.0f mm'
              % (len(points), len(judged), len(border), 1e3 * with_d.max(), 1e3 * without_d.max()), flush=True)
        self.assertLess(with_d.max(), 1e-4)
        self.assertGreater(without_d.max(), 0.02)


if __name__ == '__main__':
    rostest.rosrun('omni_vision', 'test_intrinsics', Intrinsics)
