#!/usr/bin/env python3
"""rostest: tracker accuracy on simulated frames over the whole workspace.

The robot starts out of view (no pose may come then), drives in, and sweeps the workspace
x in [-0.7, 0.7], y in [1.0, 3.0] in rows while turning, in lockstep with the simulator and
the simulated camera. Every published pose is compared with the ground truth at the image's
stamp. Also measured on the same frames: the error of the paper's eq. 3-7 (the ground-truth
blue ball projected with the true camera, then converted the paper's way).
"""
import bisect
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo

from omni_system.sim_client import SimClient, pose_of, yaw_of

H, TILT = 1.83, math.radians(45.47)
WORKSPACE = (-0.7, 0.7, 1.0, 3.0)
MARKER_Z = 0.20


def in_workspace(x, y, margin=0.0):
    return WORKSPACE[0] + margin <= x <= WORKSPACE[1] - margin and WORKSPACE[2] + margin <= y <= WORKSPACE[3] - margin


def project(info, x, y, z):
    """World point -> pixel with the seed convention (no distortion in the sim camera)."""
    c, s = math.cos(TILT), math.sin(TILT)
    d = (x, y, z - H)
    xo = d[0]
    yo = -c * d[1] - s * d[2]
    zo = s * d[1] - c * d[2]
    fx, cx, fy, cy = info.K[0], info.K[2], info.K[4], info.K[5]
    return fx * xo / zo + cx, fy * yo / zo + cy


def paper(info, u, v):
    f, cx, cy = info.K[0], info.K[2], info.K[5]
    ty = math.atan((cy - v) / f)
    tx = math.atan((u - cx) / f)
    y = H * math.tan(TILT + ty)
    return y * math.tan(tx), y


class VisionAccuracy(unittest.TestCase):
    def test_accuracy_over_the_workspace(self):
        label = rospy.get_param('~label')
        lock = threading.Lock()
        poses, frames = {}, []
        info_box = {}
        truth_t, truth = [], []
        latencies = []

        received = {}  # stamp -> wall time the camera_info arrived here

        def on_pose(msg):
            now = time.monotonic()
            with lock:
                stamp = round(msg.header.stamp.to_sec(), 6)
                poses[stamp] = msg
                if stamp in received:
                    latencies.append(now - received[stamp])

        def on_info(msg):
            now = time.monotonic()
            with lock:
                stamp = round(msg.header.stamp.to_sec(), 6)
                frames.append(stamp)
                received[stamp] = now
                info_box['info'] = msg

        rospy.Subscriber('/omni_vision/pose', PoseWithCovarianceStamped, on_pose, tcp_nodelay=True)
        rospy.Subscriber('/camera/camera_info', CameraInfo, on_info, tcp_nodelay=True)
        def keep_truth(msg):
            with lock:
                truth_t.append(msg.header.stamp.to_sec())
                truth.append(pose_of(msg))

        rospy.Subscriber('/sim/ground_truth', Odometry, keep_truth, tcp_nodelay=True)
        client = SimClient()

        t = client.register(until=0.5)
        t = client.idle(t, 1.0)  # out of view: no pose allowed
        with lock:
            out_of_view = len(poses)
            frames_out = len(frames)

        # Drive in, then rows across the workspace while turning at 0.6 rad/s.
        waypoints = [(0.0, 1.1), (-0.62, 1.1)]
        for i, y in enumerate([1.1, 1.4, 1.7, 2.0, 2.3, 2.6, 2.9]):
            xs = (-0.62, 0.62) if i % 2 == 0 else (0.62, -0.62)
            waypoints += [(xs[0], y), (xs[1], y)]
        for wx, wy in waypoints:
            for _ in range(400):
                x, y, yaw = client.truth_pose()
                dx, dy = wx - x, wy - y
                dist = math.hypot(dx, dy)
                if dist < 0.03:
                    break
                speed = min(0.4, 2.0 * dist)
                vx, vy = speed * dx / dist, speed * dy / dist
                c, s = math.cos(yaw), math.sin(yaw)
                wz = 0.6 if y > 1.0 else 0.0  # turning once in view
                t = client.drive(t, c * vx + s * vy, -s * vx + c * vy, wz, client.period)
        t = client.idle(t, 0.5)
        client.release()

        with lock:
            info = info_box['info']
            frame_list = list(frames[frames_out:])
            pose_map = dict(poses)
            tt, tp = list(truth_t), list(truth)

        def truth_at(stamp):
            i = bisect.bisect_left(tt, stamp - 1e-7)
            if i >= len(tt):
                return None
            if abs(tt[i] - stamp) < 1e-7 or i == 0:
                return tp[i]
            a, b = tp[i - 1], tp[i]
            w = (stamp - tt[i - 1]) / (tt[i] - tt[i - 1])
            return (a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]),
                    a[2] + w * math.remainder(b[2] - a[2], 2 * math.pi))

        errors, yaw_errors, paper_errors = [], [], []
        missed, wrong = [], []
        slow_errors = []
        in_ws = 0
        for stamp in frame_list:
            gt = truth_at(stamp)
            if gt is None or not in_workspace(gt[0], gt[1], 0.02):
                continue
            in_ws += 1
            u, v = project(info, gt[0], gt[1], MARKER_Z)
            px, py = paper(info, u, v)
            paper_errors.append(math.hypot(px - gt[0], py - gt[1]))
            msg = pose_map.get(stamp)
            if msg is None:
                missed.append((stamp, gt))
                continue
            p = msg.pose.pose
            errors.append(math.hypot(p.position.x - gt[0], p.position.y - gt[1]))
            if errors[-1] > 0.01:
                wrong.append((stamp, gt, (p.position.x, p.position.y)))
            before, after = truth_at(stamp - 0.02), truth_at(stamp + 0.02)
            if before and after and math.hypot(after[0] - before[0], after[1] - before[1]) < 0.001:
                slow_errors.append(errors[-1])
            yaw_errors.append(math.degrees(abs(math.remainder(yaw_of(p.orientation) - gt[2], 2 * math.pi))))

        rms = math.sqrt(sum(e * e for e in errors) / len(errors)) * 1000
        worst = max(errors) * 1000
        yaw_rms = math.sqrt(sum(e * e for e in yaw_errors) / len(yaw_errors))
        detection = len(errors) / in_ws
        paper_rms = math.sqrt(sum(e * e for e in paper_errors) / len(paper_errors)) * 1000
        for stamp, gt in missed[:8]:
            print(f'[{label}] no pose at {stamp:.3f}: robot at ({gt[0]:.3f}, {gt[1]:.3f}, {math.degrees(gt[2]):.0f} deg)')
        for stamp, gt, got in wrong[:8]:
            print(f'[{label}] error > 10 mm at {stamp:.3f}: robot at ({gt[0]:.3f}, {gt[1]:.3f}), pose ({got[0]:.3f}, {got[1]:.3f})')
        if slow_errors:
            print(f'[{label}] at rest: {len(slow_errors)} frames, RMS '
                  f'{1000 * math.sqrt(sum(e * e for e in slow_errors) / len(slow_errors)):.2f} mm')
        # The camera publishes image and camera_info together; the pose leaves the tracker
        # in the same nodelet manager. Their arrival gap here is image -> pose in-process.
        lat = sorted(latencies)
        lat_med = lat[len(lat) // 2] * 1000 if lat else float('nan')
        lat_p99 = lat[int(0.99 * (len(lat) - 1))] * 1000 if lat else float('nan')
        print(f'[{label}] image -> pose latency: median {lat_med:.3f} ms, p99 {lat_p99:.3f} ms', flush=True)
        print(f'[{label}] {in_ws} frames in the workspace, detection {100 * detection:.2f} %, '
              f'position RMS {rms:.2f} mm, max {worst:.2f} mm, yaw RMS {yaw_rms:.3f} deg; '
              f'out of view: {out_of_view} poses in {frames_out} frames; '
              f'paper eq. 3-7 on the same frames: RMS {paper_rms:.0f} mm', flush=True)
        self.assertGreater(in_ws, 300)
        self.assertEqual(out_of_view, 0)
        self.assertGreater(frames_out, 20)
        self.assertGreaterEqual(detection, rospy.get_param('~min_detection'))
        self.assertLessEqual(rms, rospy.get_param('~max_rms_mm'))
        self.assertLessEqual(worst, rospy.get_param('~max_error_mm'))
        self.assertLessEqual(yaw_rms, rospy.get_param('~max_yaw_rms_deg'))


if __name__ == '__main__':
    rospy.init_node('test_vision_accuracy')
    rostest.rosrun('omni_vision', 'test_vision_accuracy', VisionAccuracy)
