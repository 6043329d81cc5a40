#!/usr/bin/env python3
"""rostest: pose fusion fed hand-made fixes, with no camera (standalone node).

- No fix yet: tf world -> odom is identity (no initial pose given), /omni_control/pose is
  silent and /diagnostics warns.
- Fixes made from the ground truth 100 ms in the past, at 16.7 Hz, while driving at 0.3 m/s:
  the fused pose matches the truth now. Naively fused it would be 30 mm behind; what is
  left is odometry over at most 160 ms (under 50 mm of travel on carpet: slip of a few
  hundredths of a millimetre), asserted under 0.5 mm.
- Fixes stop: /omni_control/pose falls silent camera_timeout after the last fix's stamp,
  tf world -> odom goes on.
- Fixes stamped 1 s in the future, in the wrong frame, or NaN are refused: the correction
  does not move and /diagnostics reports each at once.
- Position only (/omni_vision/position, the heading ball hidden): within max_heading_age of a
  full fix the position is taken and the heading stays the odometry's; later it is refused
  and reported at once.
- A bad parameter stops the node with a message naming it.
"""
import math
import subprocess
import time
import unittest

import roslib.packages
import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseWithCovarianceStamped

from omni_system.sim_client import SimClient
from test_pose_fusion import FusionRecord, errors, rms, tf_pose  # noqa: E402

CAMERA_TIMEOUT = 0.2  # pose_fusion_no_camera.test
ODOM_PERIOD = 0.02
CLOCK_PERIOD = 0.01  # the simulator's /clock at its clock_rate (omni_hw/config/bullet.yaml)
NODE = roslib.packages.find_node('omni_control', 'pose_fusion_node')[0]


def fix_msg(stamp, pose, frame='world'):
    msg = PoseWithCovarianceStamped()
    msg.header.stamp = rospy.Time.from_sec(stamp)
    msg.header.frame_id = frame
    msg.pose.pose.position.x, msg.pose.pose.position.y = pose[0], pose[1]
    msg.pose.pose.orientation.z = math.sin(0.5 * pose[2])
    msg.pose.pose.orientation.w = math.cos(0.5 * pose[2])
    for i in (0, 7):
        msg.pose.covariance[i] = 1e-6
    msg.pose.covariance[35] = 1e-4
    return msg


class PoseFusionNoCamera(unittest.TestCase):
    def test_hand_made_fixes(self):
        rec = FusionRecord()
        lock, truth, fused = rec.lock, rec.truth, rec.fused
        world_odom, diags, buffer, tf_sub = rec.world_odom, rec.diags, rec.buffer, rec.tf_sub
        fix_pub = rospy.Publisher('/omni_vision/pose', PoseWithCovarianceStamped, queue_size=10, tcp_nodelay=True)
        client = SimClient()

        wall_end = time.monotonic() + 30
        master = rosgraph.Master(rospy.get_name())
        while time.monotonic() < wall_end:
            pubs = {t: n for t, n in master.getSystemState()[0]}
            if fix_pub.get_num_connections() > 0 and \
                    tf_sub.get_num_connections() >= len(pubs.get('/tf', [])) > 0:
                break
            time.sleep(0.05)
        self.assertGreater(fix_pub.get_num_connections(), 0, 'the fusion node does not listen')

        def correction():
            return tf_pose(buffer.lookup_transform('world', 'odom', rospy.Time(0)))

        def diag_since(t0):
            # Reports are stamped with the fusion's ROS time, which may trail the test's by
            # one /clock period (the simulator's clock_rate, 100 Hz).
            with lock:
                return [d for d in diags if d[0] >= t0 - CLOCK_PERIOD - 1e-6]

        # 1. No fix yet.
        t = client.register(until=0.1)
        t = client.idle(t, 1.4, step=0.02)
        self.assertEqual(correction(), (0.0, 0.0, 0.0))
        with lock:
            print(f'first world -> odom at {world_odom[0][0]:.3f} s' if world_odom else 'no world -> odom', flush=True)
            self.assertEqual(fused, [])
            # Counted loosely: the node's /odom connection may come up after time started.
            self.assertGreater(len(world_odom), 5)
            self.assertGreater(world_odom[-1][0], t - 0.05)
            self.assertTrue(all(p == (0.0, 0.0, 0.0) for _, p in world_odom))
        waiting = [d for d in diag_since(0.0) if d[1] == DiagnosticStatus.WARN and 'no camera fix yet' in d[2]]
        self.assertTrue(waiting, 'no "no camera fix yet" warning')

        # 2. Fixes 100 ms old every 60 ms (so at most 160 ms old) while driving +y at 0.3 m/s.
        published = []

        def send_fix(now):
            if round(now / ODOM_PERIOD) % 3 == 0:
                with lock:
                    p = truth.at(now - 0.1)
                fix_pub.publish(fix_msg(now - 0.1, p))
                published.append(now - 0.1)

        t_drive = t
        t = client.drive(t, 0.0, 0.3, 0.0, 2.0, on_step=send_fix)
        t_last_fix = published[-1]
        t = client.idle(t, 0.6, step=0.02)  # fixes stop; the base stops within 0.25 s
        with lock:
            moving = errors([s for s in fused if t_drive + 0.5 <= s[0] <= t_drive + 2.0], truth)
            after = [s for s in fused if s[0] > t_last_fix]
            last_fused = max(s[0] for s in fused)
            wo_after = [w for w in world_odom if w[0] > t_last_fix + CAMERA_TIMEOUT]
        pos = [e[0] for e in moving]
        print(f'fixes 100 ms old, driving at 0.3 m/s: {len(pos)} fused poses, RMS {rms(pos):.3f} mm, '
              f'max {max(pos):.3f} mm (naive: 30 mm)', flush=True)
        self.assertGreater(len(pos), 50)
        self.assertLess(max(pos), 0.5)
        print(f'last fix stamped {t_last_fix:.3f} s; fused pose until {last_fused:.3f} s '
              f'(+{1000 * (last_fused - t_last_fix):.0f} ms, {len(after)} messages), then silent', flush=True)
        self.assertLessEqual(last_fused - t_last_fix, CAMERA_TIMEOUT + 1e-6)
        self.assertGreaterEqual(last_fused - t_last_fix, CAMERA_TIMEOUT - ODOM_PERIOD - 1e-6)
        self.assertGreater(len(wo_after), 15)
        stale = [d for d in diag_since(t_last_fix) if d[1] == DiagnosticStatus.WARN and 'stale' in d[2]]
        self.assertTrue(stale, f'no stale warning in {diag_since(t_last_fix)}')
        self.assertLess(stale[0][0], t_last_fix + CAMERA_TIMEOUT + 0.1)  # pushed at once
        good = correction()
        # The correction is the truth at the fix against odometry, ~ the start pose.
        self.assertAlmostEqual(good[1], 1.2, delta=0.005)

        # 3. Refused fixes: future, wrong frame, NaN. None moves the correction or revives the pose.
        cases = [
            ('future', fix_msg(t + 1.0, (5.0, 5.0, 1.0)), 'refused: stamp in the future', 'ahead of ROS time'),
            ('wrong frame', fix_msg(t - 0.05, (5.0, 5.0, 1.0), frame='map'), 'refused: wrong frame', "frame 'map'"),
            ('nan', fix_msg(t - 0.05, (float('nan'), 5.0, 1.0)), 'refused: non-finite', 'non-finite'),
        ]
        for name, msg, counter, text in cases:
            sent = t
            fix_pub.publish(msg)
            t = client.idle(t, 0.3, step=0.02)
            self.assertEqual(correction(), good, name)
            reports = [d for d in diag_since(sent) if d[3].get(counter) == '1']
            self.assertTrue(reports, f'{name}: no report with "{counter}" = 1')
            first = reports[0]
            print(f'{name}: reported at {first[0]:.3f} s (sent {sent:.3f} s): "{first[2]}"', flush=True)
            self.assertEqual(first[1], DiagnosticStatus.WARN)
            self.assertIn(text, first[2])
            self.assertLess(first[0], sent + 0.1)  # pushed at once, not at the 1 Hz tick
        with lock:
            self.assertEqual([s for s in fused if s[0] > last_fused], [])

        # 4. Position only. At rest: a full fix at the truth, then a position 10 mm off with a
        # yaw 1 rad off, which is not measured: the correction moves 10 mm and does not turn.
        pos_pub = rospy.Publisher('/omni_vision/position', PoseWithCovarianceStamped, queue_size=10,
                                  tcp_nodelay=True)
        wall_end = time.monotonic() + 10
        while pos_pub.get_num_connections() == 0 and time.monotonic() < wall_end:
            time.sleep(0.05)
        with lock:
            here = truth.at(t - 0.05)
        fix_pub.publish(fix_msg(t - 0.05, here))
        t = client.idle(t, 0.3, step=0.02)
        base = correction()
        t_full = t - 0.3 - 0.05
        pos_pub.publish(fix_msg(t - 0.05, (here[0] + 0.01, here[1], here[2] + 1.0)))
        t = client.idle(t, 0.3, step=0.02)
        moved = correction()
        print(f'position only: correction {base} -> {moved}', flush=True)
        self.assertAlmostEqual(math.hypot(moved[0] - base[0], moved[1] - base[1]), 0.01, delta=1e-4)
        self.assertAlmostEqual(moved[2], base[2], delta=1e-9)
        # More than max_heading_age (2 s) after the full fix: refused, reported at once.
        t = client.idle(t, 2.2 - (t - t_full), step=0.02)
        sent = t
        pos_pub.publish(fix_msg(t - 0.05, (here[0] + 0.05, here[1], here[2])))
        t = client.idle(t, 0.3, step=0.02)
        self.assertEqual(correction(), moved)
        counter = 'refused: position only, no full fix within max_heading_age'
        reports = [d for d in diag_since(sent) if d[3].get(counter) == '1']
        self.assertTrue(reports, f'no report with "{counter}" = 1')
        self.assertIn('heading ball', reports[0][2])
        self.assertLess(reports[0][0], sent + 0.1)
        client.release()

    def test_bad_parameter_stops_the_node(self):
        proc = subprocess.run([NODE, '__name:=bad_gain', '_correction_gain:=1.5'],
                              capture_output=True, text=True, timeout=30)
        out = proc.stdout + proc.stderr
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn('correction_gain', out)
        self.assertIn('1.5', out)
        self.assertIn('(0, 1]', out)


if __name__ == '__main__':
    rospy.init_node('test_pose_fusion_no_camera')
    rostest.rosrun('omni_control', 'test_pose_fusion_no_camera', PoseFusionNoCamera)
