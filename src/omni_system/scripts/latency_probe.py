#!/usr/bin/env python3
"""Camera -> cmd_vel latency of the running system, in wall time (run it at sim_speed 1).

For each camera image it notes when the image arrived here, then follows that frame through
the pipeline by what arrives next, all received in this one process on one monotonic clock:
the tracker's fix with the image's stamp (/omni_vision/pose), the first fused pose after that
fix (/omni_control/pose: the fusion publishes one at each fix it accepts, as well as at each
odometry message), and the first /cmd_vel after that fused pose (the follower's step that used
it: it steps on each fused pose as it comes). The latency is the wall time
from the image to that /cmd_vel. This process receives every message through the same ROS
transport, so its own receive delay is added at both ends and cancels to first order.
Only frames while the follower is commanding (a goal running) count. Prints the statistics
every `report_every` frames and at exit.
"""
import math
import statistics
import threading
import time

import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo


class Probe:
    def __init__(self):
        self.lock = threading.Lock()
        self.images = {}      # stamp -> wall time of arrival
        self.waiting_fix = {}
        self.waiting_fused = []   # (image stamp, t_image, t_fix)
        self.waiting_cmd = []     # (image stamp, t_image, t_fix, t_fused)
        self.samples = []         # (total, image->fix, fix->fused, fused->cmd) seconds
        # The fused pose and /cmd_vel come here on two connections, which this process may read
        # in either order: a command that overtook its pose counts one step late above. The
        # first /cmd_vel after the fix is free of that (and may, rarely, be an older step's).
        self.waiting_any_cmd = []  # t_image
        self.after_fix = []        # image -> first cmd_vel after the fix, seconds
        self.report_every = rospy.get_param('~report_every', 30)
        # camera_info is published with each image, with the same header: its arrival is the
        # image's, without copying 230 kB per frame into Python.
        rospy.Subscriber('/camera/camera_info', CameraInfo, self.on_image, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber('/omni_vision/pose', PoseWithCovarianceStamped, self.on_fix, queue_size=100,
                         tcp_nodelay=True)
        rospy.Subscriber('/omni_control/pose', Odometry, self.on_fused, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber('/cmd_vel', Twist, self.on_cmd, queue_size=100, tcp_nodelay=True)

    def on_image(self, msg):
        with self.lock:
            self.images[msg.header.stamp.to_nsec()] = time.monotonic()
            if len(self.images) > 300:
                self.images.pop(next(iter(self.images)))

    def on_fix(self, msg):
        now = time.monotonic()
        with self.lock:
            t_image = self.images.pop(msg.header.stamp.to_nsec(), None)
            if t_image is not None:
                self.waiting_fused.append((msg.header.stamp.to_sec(), t_image, now))
                self.waiting_any_cmd.append(t_image)

    def on_fused(self, msg):
        now = time.monotonic()
        with self.lock:
            for s, t_image, t_fix in self.waiting_fused:
                self.waiting_cmd.append((s, t_image, t_fix, now))
            self.waiting_fused = []

    def on_cmd(self, msg):
        now = time.monotonic()
        done = []
        with self.lock:
            for s, t_image, t_fix, t_fused in self.waiting_cmd:
                self.samples.append((now - t_image, t_fix - t_image, t_fused - t_fix, now - t_fused))
            done, self.waiting_cmd = self.waiting_cmd, []
            self.after_fix.extend(now - t for t in self.waiting_any_cmd)
            self.waiting_any_cmd = []
            n = len(self.samples)
        if done and n and n % self.report_every < len(done):
            self.report()

    def report(self):
        with self.lock:
            samples = list(self.samples)
            after_fix = list(self.after_fix)
        if not samples:
            print('latency probe: no samples (is a goal running?)', flush=True)
            return
        def stats(i, rows=samples):
            v = sorted(s[i] * 1e3 for s in rows)
            # Nearest rank: with n < 100 samples, p99 is the largest.
            def pct(p):
                return v[min(len(v) - 1, max(0, math.ceil(p / 100.0 * len(v)) - 1))]
            return 'median %.1f, p90 %.1f, p99 %.1f, max %.1f ms' % (statistics.median(v), pct(90), pct(99), v[-1])
        print('latency probe, %d frames: camera image -> cmd_vel %s; image -> fix %s; fix -> fused pose %s; '
              'fused pose -> cmd_vel %s; camera image -> first cmd_vel after the fix %s' %
              (len(samples), stats(0), stats(1), stats(2), stats(3), stats(0, [(a,) for a in after_fix])), flush=True)


def main():
    rospy.init_node('latency_probe')
    probe = Probe()
    rospy.on_shutdown(probe.report)
    rospy.spin()


if __name__ == '__main__':
    main()
