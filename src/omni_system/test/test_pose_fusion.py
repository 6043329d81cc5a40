#!/usr/bin/env python3
"""rostest: pose fusion in the closed simulation (camera latency 50 ms, no follower).

The robot rests, drives +y at 0.3 m/s, then diagonally while turning; world -> base_link
(through tf, and as /omni_control/pose) is compared with /sim/ground_truth at the same
stamps. Then the tracker is shut down (camera lost): /omni_control/pose must fall silent
within camera_timeout of the last fix's stamp while tf world -> odom goes on.

Tolerances: the tracker is good to ~1-2 mm RMS, 2.5 mm max on clean frames. With the
fix's stamp matched to odometry at that stamp, what is added while moving is odometry
over one frame (33 ms, 10 mm of travel: slip well under 0.1 mm) and the interpolation of
50 Hz odometry (sagitta ~0.01 mm): the fused error stays at the tracker's. Without latency
compensation it would be v x latency = 0.3 m/s x 50 ms = 15 mm while moving; the limits
below are well under that, and the same run fused the naive way is computed here to
show the difference.
"""
import bisect
import math
import threading
import time
import unittest

import rosgraph
import rosnode
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from tf2_msgs.msg import TFMessage

from omni_system.sim_client import SimClient, pose_of, yaw_of

ODOM_PERIOD = 0.02     # /odom at 50 Hz


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], math.remainder(a[2] + b[2], 2 * math.pi))


def inverse(p):
    c, s = math.cos(p[2]), math.sin(p[2])
    return (-c * p[0] - s * p[1], s * p[0] - c * p[1], -p[2])


def tf_pose(tf):
    t = tf.transform
    return t.translation.x, t.translation.y, yaw_of(t.rotation)


class Series:
    """Poses by stamp, interpolated (yaw the short way)."""

    def __init__(self):
        self.t, self.p = [], []

    def add(self, t, p):
        if not self.t or t > self.t[-1]:
            self.t.append(t)
            self.p.append(p)

    def at(self, t):
        i = bisect.bisect_left(self.t, t - 1e-7)
        if i >= len(self.t):
            return None
        if abs(self.t[i] - t) < 1e-7:
            return self.p[i]
        if i == 0:
            return None
        a, b = self.p[i - 1], self.p[i]
        w = (t - self.t[i - 1]) / (self.t[i] - self.t[i - 1])
        return (a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * math.remainder(b[2] - a[2], 2 * math.pi))


def errors(samples, truth):
    """(position mm, yaw deg) of (stamp, pose) samples against the truth at their stamps."""
    out = []
    for stamp, p in samples:
        gt = truth.at(stamp)
        if gt is not None:
            out.append((1000 * math.hypot(p[0] - gt[0], p[1] - gt[1]),
                        math.degrees(abs(math.remainder(p[2] - gt[2], 2 * math.pi)))))
    return out


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values))


class FusionRecord:
    """What the fusion puts out, each appended under `lock`: the ground truth (a Series), the
    fused pose /omni_control/pose (`fused`: (stamp, pose); `frames`: its (frame, child) pairs),
    tf world -> odom as broadcast (`world_odom`: (stamp, pose)) and the fusion's status on
    /diagnostics (`diags`: (stamp, level, message, values)); with a tf `buffer` beside, and
    `tf_sub` to count the /tf connections."""

    def __init__(self):
        self.lock = threading.Lock()
        self.truth = Series()
        self.fused, self.frames, self.world_odom, self.diags = [], set(), [], []
        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(60))
        tf2_ros.TransformListener(self.buffer)
        rospy.Subscriber('/sim/ground_truth', Odometry, self.on_truth, tcp_nodelay=True)
        rospy.Subscriber('/omni_control/pose', Odometry, self.on_fused, tcp_nodelay=True)
        self.tf_sub = rospy.Subscriber('/tf', TFMessage, self.on_tf, tcp_nodelay=True)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, tcp_nodelay=True)

    def on_truth(self, msg):
        with self.lock:
            self.truth.add(msg.header.stamp.to_sec(), pose_of(msg))

    def on_fused(self, msg):
        with self.lock:
            self.frames.add((msg.header.frame_id, msg.child_frame_id))
            self.fused.append((msg.header.stamp.to_sec(), pose_of(msg)))

    def on_tf(self, msg):
        with self.lock:
            for tf in msg.transforms:
                if tf.header.frame_id == 'world' and tf.child_frame_id == 'odom':
                    self.world_odom.append((tf.header.stamp.to_sec(), tf_pose(tf)))

    def on_diag(self, msg):
        with self.lock:
            for s in msg.status:
                if s.name.endswith('pose_fusion'):
                    self.diags.append((msg.header.stamp.to_sec(), s.level, s.message,
                                       {kv.key: kv.value for kv in s.values}))


class PoseFusionSim(unittest.TestCase):
    def test_fused_pose_in_the_closed_simulation(self):
        rec = FusionRecord()
        lock, truth, fused, frames = rec.lock, rec.truth, rec.fused, rec.frames
        world_odom, diags, buffer, tf_sub = rec.world_odom, rec.diags, rec.buffer, rec.tf_sub
        odom = Series()
        fixes = []        # (stamp, pose, newest odometry stamp at arrival)

        def on_odom(msg):
            with lock:
                odom.add(msg.header.stamp.to_sec(), pose_of(msg))

        def on_fix(msg):
            with lock:
                fixes.append((msg.header.stamp.to_sec(), pose_of(msg), odom.t[-1] if odom.t else None))

        rospy.Subscriber('/odom', Odometry, on_odom, tcp_nodelay=True)
        rospy.Subscriber('/omni_vision/pose', PoseWithCovarianceStamped, on_fix, tcp_nodelay=True)
        client = SimClient()

        # Simulated time waits for this test: connect to every /tf publisher first, so that
        # the very first world -> odom is seen.
        wall_end = time.monotonic() + 30
        master = rosgraph.Master(rospy.get_name())
        while time.monotonic() < wall_end:
            pubs = {t: n for t, n in master.getSystemState()[0]}
            if '/omni_control/pose' in pubs and tf_sub.get_num_connections() >= len(pubs.get('/tf', [])) > 0:
                break
            time.sleep(0.05)

        samples_tf = []  # (stamp, pose) of world -> base_link looked up at the latest time

        def look_up(t):
            try:
                tf = buffer.lookup_transform('world', 'base_link', rospy.Time(0))
            except tf2_ros.TransformException:
                return
            samples_tf.append((tf.header.stamp.to_sec(), tf_pose(tf)))

        t = client.register(until=0.1)
        t = client.idle(t, 0.9, step=0.02)
        t_rest = t
        t = client.drive(t, 0.0, 0.3, 0.0, 2.0, on_step=look_up)    # +y at 0.3 m/s
        t = client.drive(t, 0.2, 0.2, 0.8, 2.0, on_step=look_up)    # diagonal, turning
        t_moving_end = t
        t = client.idle(t, 0.5, step=0.02)

        # Camera lost: the tracker's loader is shut down, which unloads it from the manager.
        _, failed = rosnode.kill_nodes(['/marker_tracker'])
        self.assertEqual(failed, [])
        t_loss = t
        t = client.idle(t, 1.0, step=0.02)
        t = client.idle(t, 0.2, step=0.02)  # for the last messages to arrive
        client.release()
        time.sleep(0.3)

        with lock:
            fused_all = list(fused)
            fix_list = list(fixes)
            wo = list(world_odom)
            diag_list = list(diags)
        latency = rospy.get_param('~latency')
        camera_timeout = rospy.get_param('/pose_fusion/camera_timeout')  # pose_fusion.test
        initial = (0.0, rospy.get_param('~initial_y'), 0.0)

        # 1. Before the first fix world -> odom is the initial value (odometry starts at
        # zero at the start pose); the first broadcast always precedes any fix.
        self.assertTrue(wo, 'no tf world -> odom')
        first = wo[0][1]
        print(f'first world -> odom at {wo[0][0]:.3f} s: {first}', flush=True)
        for a, b in zip(first, initial):
            self.assertAlmostEqual(a, b, places=9)
        self.assertTrue(fix_list, 'no camera fix')
        self.assertEqual(frames, {('world', 'base_link')})

        # 2. Accuracy: fused pose and tf against the ground truth at their stamps.
        at_rest = errors([s for s in fused_all if 0.5 <= s[0] <= t_rest], truth)
        moving = errors([s for s in fused_all if t_rest + 0.5 <= s[0] <= t_moving_end], truth)
        tf_moving = errors([s for s in samples_tf if t_rest + 0.5 <= s[0] <= t_moving_end], truth)

        # The naive fusion of the same run: each fix against the odometry newest at its arrival.
        naive = []
        k = -1
        for stamp, _ in fused_all:
            while k + 1 < len(fix_list) and fix_list[k + 1][2] is not None and fix_list[k + 1][2] <= stamp:
                k += 1
            o = odom.at(stamp)
            if k < 0 or o is None:
                continue
            _, fix_pose, odom_stamp = fix_list[k]
            naive.append((stamp, compose(compose(fix_pose, inverse(odom.at(odom_stamp))), o)))
        naive_moving = errors([s for s in naive if t_rest + 0.5 <= s[0] <= t_moving_end], truth)

        def report(name, e):
            pos = [x[0] for x in e]
            yaw = [x[1] for x in e]
            print(f'{name}: {len(e)} samples, position RMS {rms(pos):.2f} mm, max {max(pos):.2f} mm; '
                  f'yaw RMS {rms(yaw):.3f} deg, max {max(yaw):.3f} deg', flush=True)
            return rms(pos), max(pos), rms(yaw)

        rest_rms, rest_max, _ = report('at rest, /omni_control/pose', at_rest)
        mov_rms, mov_max, mov_yaw = report('moving, /omni_control/pose', moving)
        tf_rms, tf_max, _ = report('moving, tf world -> base_link (latest)', tf_moving)
        naive_rms, naive_max, _ = report('moving, naive (no latency compensation)', naive_moving)
        delays = sorted(f[2] - f[0] for f in fix_list if f[2] is not None)
        print(f'camera latency {latency * 1000:.0f} ms; fix arrival - stamp (newest odometry): median '
              f'{1000 * delays[len(delays) // 2]:.1f} ms', flush=True)

        self.assertGreater(len(at_rest), 20)
        self.assertGreater(len(moving), 100)
        self.assertGreater(len(tf_moving), 100)
        self.assertLess(rest_max, 3.5)    # the tracker's 2.5 mm max, plus margin
        self.assertLess(mov_rms, 3.0)     # the tracker's 1-2 mm RMS
        self.assertLess(mov_max, 6.0)     # well under the 15 mm a missing compensation costs
        self.assertLess(tf_max, 6.0)
        self.assertLess(mov_yaw, 1.0)
        # The test would see a missing compensation: the naive fusion is off by v x latency.
        self.assertGreater(naive_rms, 2.0 * mov_rms)

        # 3. Camera lost: silent within camera_timeout of the last fix's stamp.
        last_fix = max(f[0] for f in fix_list)
        after = [s for s in fused_all if s[0] > last_fix]
        last_fused = max(s[0] for s in fused_all)
        silent_after = last_fused - last_fix
        print(f'tracker shutdown requested at {t_loss:.3f} s; last fix stamped {last_fix:.3f} s; fused pose published '
              f'{silent_after * 1000:.0f} ms past it ({len(after)} messages), then silent '
              f'(camera_timeout {camera_timeout * 1000:.0f} ms)', flush=True)
        self.assertLess(last_fix, t_loss + 0.5, 'the fixes did not stop')
        self.assertLessEqual(silent_after, camera_timeout + 1e-6)
        self.assertGreaterEqual(silent_after, camera_timeout - ODOM_PERIOD - 1e-6)
        # ... while world -> odom goes on at 50 Hz, unchanged.
        wo_after = [w for w in wo if w[0] > last_fix + camera_timeout]
        self.assertGreater(len(wo_after), 40)
        self.assertGreater(wo_after[-1][0], t_loss + 0.9)
        for _, p in wo_after:
            self.assertEqual(p, wo_after[0][1])
        # ... and /diagnostics was told at once.
        stale = [d for d in diag_list if d[0] > last_fix and d[1] == DiagnosticStatus.WARN and 'stale' in d[2]]
        self.assertTrue(stale, 'no stale warning on /diagnostics')
        print(f'stale warning on /diagnostics at {stale[0][0]:.3f} s: "{stale[0][2]}"', flush=True)
        self.assertLess(stale[0][0], last_fix + camera_timeout + 0.1)
        # Two of the 1 Hz updates: one period alone can fall just outside, the ticks and the
        # tracker's shutdown being on different timers.
        ok = [d for d in diag_list if last_fix - 2.0 < d[0] < last_fix and d[1] == DiagnosticStatus.OK]
        self.assertTrue(ok, 'no OK status while the camera was fresh')
        self.assertGreater(float(ok[-1][3]['fix rate (Hz)']), 25.0)  # 30 fps, all frames detected


if __name__ == '__main__':
    rospy.init_node('test_pose_fusion')
    rostest.rosrun('omni_control', 'test_pose_fusion', PoseFusionSim)
