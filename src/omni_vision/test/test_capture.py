#!/usr/bin/env python3
"""rostest: the omni_vision/Capture nodelet on a video file written by the test.

The test writes a short MJPG video whose frame i is a flat grey level (16 + 2 i, with i also
drawn as text in a top band) and a camera_info YAML, then starts the nodelet itself
(nodelet standalone) in its own namespace per case and checks what it publishes."""
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import cv2
import numpy as np
import roslib.packages
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import CameraInfo, Image

NODELET = roslib.packages.find_node('nodelet', 'nodelet')[0]
FRAMES = 90
WIDTH, HEIGHT = 320, 240
FX = 331.5  # not the seed's 343, so that camera_info provably comes from the YAML


def grey_of(index):
    return 16 + 2 * index


def index_of(image):
    # The lower part of the frame is flat; the drawn number sits in the top band.
    patch = image[HEIGHT // 2:, :, :].astype(np.float64)
    return int(round((patch.mean() - 16.0) / 2.0))


def write_video(path, frames=FRAMES, fps=30.0):
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*'MJPG'), fps, (WIDTH, HEIGHT))
    assert writer.isOpened(), 'cv2.VideoWriter cannot write ' + path
    for i in range(frames):
        frame = np.full((HEIGHT, WIDTH, 3), grey_of(i), np.uint8)
        cv2.rectangle(frame, (0, 0), (WIDTH, 40), (255, 255, 255), -1)
        cv2.putText(frame, 'frame %d' % i, (8, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.9, (0, 0, 0), 2)
        writer.write(frame)
    writer.release()


CAMERA_YAML = """image_width: 320
image_height: 240
camera_name: camera
camera_matrix:
  rows: 3
  cols: 3
  data: [%(fx)s, 0, 160, 0, %(fx)s, 120, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.05, 0.01, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [%(fx)s, 0, 160, 0, 0, %(fx)s, 120, 0, 0, 0, 1, 0]
""" % {'fx': FX}


class Recorder(object):
    """Images, camera_infos and the nodelet's diagnostics of one case's namespace."""

    def __init__(self, ns, node_name):
        self.lock = threading.Lock()
        self.images = []   # (index, stamp, receipt, encoding, width, height, frame_id, bgr-ness)
        self.infos = []
        self.statuses = []  # (receipt, level, message) of this node's capture status
        self.node_name = node_name
        self.subs = [
            rospy.Subscriber(ns + '/camera/image_raw', Image, self.on_image, queue_size=500,
                             buff_size=2 ** 24),
            rospy.Subscriber(ns + '/camera/camera_info', CameraInfo, self.on_info, queue_size=500),
            rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=100),
        ]

    def close(self):
        for s in self.subs:
            s.unregister()

    def on_image(self, msg):
        receipt = rospy.get_rostime()
        img = np.frombuffer(msg.data, np.uint8)
        grey = False
        index = -1
        if msg.encoding == 'bgr8' and img.size == msg.height * msg.width * 3:
            img = img.reshape(msg.height, msg.width, 3)
            index = index_of(img)
            means = img[msg.height // 2:, :, :].reshape(-1, 3).mean(axis=0)
            grey = bool(np.ptp(means) < 3.0)
        with self.lock:
            self.images.append((index, msg.header.stamp, receipt, msg.encoding, msg.width, msg.height,
                                msg.header.frame_id, grey))

    def on_info(self, msg):
        with self.lock:
            self.infos.append(msg)

    def on_diag(self, msg):
        for s in msg.status:
            if s.name.startswith(self.node_name + ':'):
                with self.lock:
                    self.statuses.append((time.time(), s.level, s.message))

    def count(self):
        with self.lock:
            return len(self.images)

    def snapshot(self):
        with self.lock:
            return list(self.images), list(self.infos), list(self.statuses)


class CaptureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_capture', anonymous=True)
        cls.dir = tempfile.mkdtemp(prefix='omni_capture_')
        cls.video = os.path.join(cls.dir, 'counting.avi')
        write_video(cls.video)
        cap = cv2.VideoCapture(cls.video)
        n = 0
        while cap.read()[0]:
            n += 1
        assert n == FRAMES, 'the test video has %d frames, not %d' % (n, FRAMES)
        cls.camera_yaml = os.path.join(cls.dir, 'camera.yaml')
        with open(cls.camera_yaml, 'w') as f:
            f.write(CAMERA_YAML)
        cls.logs = []

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def start(self, case, *params):
        """Starts the nodelet as /<case>/capture; returns (process, recorder, log path)."""
        ns = '/' + case
        recorder = Recorder(ns, case + '/capture')
        time.sleep(0.5)  # let the subscribers register before the first frame
        log = os.path.join(self.dir, case + '.log')
        out = open(log, 'w')
        proc = subprocess.Popen([NODELET, 'standalone', 'omni_vision/Capture', '__name:=capture',
                                 '__ns:=' + ns] + list(params),
                                stdout=out, stderr=subprocess.STDOUT)
        out.close()
        self.addCleanup(self.stop, proc)
        self.addCleanup(recorder.close)
        return proc, recorder, log

    @staticmethod
    def stop(proc, timeout=15.0):
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        return proc.returncode

    def wait_for(self, predicate, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if predicate():
                return True
            time.sleep(0.05)
        return predicate()

    def log_text(self, log):
        with open(log) as f:
            return f.read()

    def test_file_playback(self):
        proc, rec, log = self.start('basic', '_video_device:=' + self.video,
                                    '_camera_info_url:=file://' + self.camera_yaml, '_fps:=60')
        # 90 frames at 60 fps: 1.5 s, after start-up.
        self.assertTrue(self.wait_for(lambda: rec.count() > 0, 20.0), self.log_text(log))
        last = [0, time.time()]

        def quiet():
            n = rec.count()
            if n != last[0]:
                last[0], last[1] = n, time.time()
            return time.time() - last[1] > 1.5
        self.assertTrue(self.wait_for(quiet, 20.0))
        self.assertIsNone(proc.poll(), 'the nodelet died at the end of the file:\n' + self.log_text(log))
        images, infos, _ = rec.snapshot()

        indices = [i[0] for i in images]
        stamps = [i[1].to_sec() for i in images]
        print('received %d frames, indices %d..%d' % (len(images), indices[0], indices[-1]))
        for _, _, _, enc, w, h, frame_id, grey in images:
            self.assertEqual(enc, 'bgr8')
            self.assertEqual((w, h), (WIDTH, HEIGHT))
            self.assertEqual(frame_id, 'camera_optical_frame')
            self.assertTrue(grey)
        # Frame order kept, nothing lost after the subscription was up, the whole file played.
        self.assertTrue(all(b == a + 1 for a, b in zip(indices, indices[1:])), indices)
        self.assertEqual(indices[-1], FRAMES - 1)
        self.assertLess(indices[0], FRAMES // 2, 'the first frames went missing')
        # Stamps strictly increasing and taken at capture: close to the receipt time.
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])))
        delays = [(i[2] - i[1]).to_sec() for i in images]
        print('stamp to receipt: max %.4f s, mean %.4f s' % (max(delays), sum(delays) / len(delays)))
        self.assertGreaterEqual(min(delays), -0.005)
        self.assertLess(max(delays), 0.25)
        # The requested rate.
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        print('frame rate %.2f Hz (requested 60)' % rate)
        self.assertAlmostEqual(rate, 60.0, delta=6.0)

        # camera_info from the YAML, stamped like the images.
        # (The two subscriptions connect at slightly different times: compare where both ran.)
        self.assertLessEqual(abs(len(infos) - len(images)), 5)
        info = infos[-1]
        self.assertAlmostEqual(info.K[0], FX)
        self.assertAlmostEqual(info.K[4], FX)
        self.assertAlmostEqual(info.K[2], 160.0)
        self.assertEqual((info.width, info.height), (WIDTH, HEIGHT))
        self.assertEqual(info.distortion_model, 'plumb_bob')
        self.assertAlmostEqual(info.D[0], -0.05)
        self.assertEqual(info.header.frame_id, 'camera_optical_frame')
        info_stamps = set(i.header.stamp.to_sec() for i in infos)
        common = [t for t in stamps if t >= min(info_stamps)]
        self.assertTrue(all(t in info_stamps for t in common), 'camera_info stamps differ from the images\'')
        self.assertGreater(len(common), len(stamps) - 5)

        # The stream has ended; the nodelet stays up and says so, then stops cleanly.
        self.assertTrue(self.wait_for(
            lambda: any('end of the video file' in s[2] for s in rec.snapshot()[2]), 5.0))
        code = self.stop(proc)
        self.assertEqual(code, 0, self.log_text(log))

    def test_loop(self):
        proc, rec, log = self.start('looping', '_video_device:=' + self.video, '_loop:=true',
                                    '_fps:=60', '_frame_id:=cam_test', '_camera_name:=looper')
        self.assertTrue(self.wait_for(lambda: rec.count() > 0, 20.0), self.log_text(log))
        # Well past the 1.5 s of the file.
        self.assertTrue(self.wait_for(lambda: rec.count() >= 2.5 * FRAMES, 15.0),
                        'only %d frames:\n%s' % (rec.count(), self.log_text(log)))
        images, infos, _ = rec.snapshot()
        indices = [i[0] for i in images]
        stamps = [i[1].to_sec() for i in images]
        wraps = sum(1 for a, b in zip(indices, indices[1:]) if b < a)
        print('loop: %d frames, %d wraps' % (len(images), wraps))
        self.assertGreaterEqual(wraps, 2)
        for a, b in zip(indices, indices[1:]):
            self.assertTrue(b == a + 1 or (a == FRAMES - 1 and b == 0), (a, b))
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])))
        self.assertEqual(images[-1][6], 'cam_test')
        # No camera_info_url and an unknown name: uncalibrated, with the frame size.
        self.assertEqual((infos[-1].width, infos[-1].height), (WIDTH, HEIGHT))
        self.assertEqual(infos[-1].K[0], 0.0)
        self.assertIn('uncalibrated', self.log_text(log))
        # camera_calibration's COMMIT goes to <camera>/set_camera_info.
        rospy.wait_for_service('/looping/camera/set_camera_info', 5.0)
        self.assertIsNone(proc.poll())

    def test_missing_file_then_present(self):
        path = os.path.join(self.dir, 'arrives_later.avi')
        proc, rec, log = self.start('missing', '_video_device:=' + path, '_reconnect_period:=0.5')
        self.assertTrue(self.wait_for(
            lambda: any(s[1] == DiagnosticStatus.ERROR for s in rec.snapshot()[2]), 10.0),
            'no ERROR on /diagnostics:\n' + self.log_text(log))
        error = [s for s in rec.snapshot()[2] if s[1] == DiagnosticStatus.ERROR][0]
        print('diagnostics while missing: %s' % error[2])
        self.assertIn(path, error[2])
        time.sleep(2.0)
        self.assertIsNone(proc.poll(), 'the nodelet died:\n' + self.log_text(log))
        self.assertEqual(rec.count(), 0)
        # The source appears: it is opened on the next attempt and streams.
        tmp = path + '.part'
        shutil.copy(self.video, tmp)
        os.rename(tmp, path)
        self.assertTrue(self.wait_for(lambda: rec.count() > 10, 10.0), self.log_text(log))
        self.assertTrue(self.wait_for(
            lambda: rec.snapshot()[2][-1][1] != DiagnosticStatus.ERROR, 5.0))
        print('diagnostics after it appeared: %s' % rec.snapshot()[2][-1][2])

    def run_bad(self, case, *params):
        proc, _, log = self.start(case, *params)
        try:
            proc.wait(30.0)
        except subprocess.TimeoutExpired:
            self.fail('the nodelet kept running with %s' % (params,))
        # A failure exit, not a signal: a crash on the way out (as the loader's once was,
        # nodelet_core#121) is a bug too.
        self.assertGreater(proc.returncode, 0, 'exit %d with %s' % (proc.returncode, params))
        return self.log_text(log)

    def test_bad_parameters(self):
        out = self.run_bad('bad_fps', '_video_device:=' + self.video, '_fps:=-1')
        self.assertIn('fps', out)
        self.assertIn("is -1; allowed: 0 (the source's own rate) or a number in (0, 1000]", out)
        out = self.run_bad('bad_width', '_video_device:=/dev/video0', '_width:=-320')
        self.assertIn('width', out)
        self.assertIn('-320', out)
        out = self.run_bad('bad_url', '_video_device:=' + self.video, '_camera_info_url:=http://x/c.yaml')
        self.assertIn('camera_info_url', out)
        self.assertIn('http://x/c.yaml', out)
        out = self.run_bad('bad_device', '_video_device:=-2')
        self.assertIn('video_device', out)
        self.assertIn('-2', out)
        out = self.run_bad('bad_period', '_video_device:=' + self.video, '_reconnect_period:=0')
        self.assertIn('reconnect_period', out)


if __name__ == '__main__':
    rostest.rosrun('omni_vision', 'capture', CaptureTest)
