#!/usr/bin/env python3
"""Drives the paper's manual-driving patterns (its figs. 5-9) through /cmd_vel and prints
the odometry of each: forward, sideways, diagonal, turning on the spot, and a circle.

Each pattern is commanded for `duration` seconds, then the base is left to stop (the
controller's timeout and deceleration limit) before the displacement is read.
"""
import math
import sys

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

PATTERNS = [
    # name, vx, vy, wz (body frame), seconds
    ('forward', 0.2, 0.0, 0.0, 2.0),
    ('sideways (left)', 0.0, 0.2, 0.0, 2.0),
    ('diagonal (45 deg)', 0.2 / math.sqrt(2), 0.2 / math.sqrt(2), 0.0, 2.0),
    ('turn on the spot', 0.0, 0.0, 1.0, 2.0 * math.pi),
    ('circle (r = 0.3 m)', 0.15, 0.0, 0.5, 4.0 * math.pi),
]


class Demo:
    def __init__(self):
        self.odom = None
        rospy.Subscriber('/odom', Odometry, self.on_odom)
        self.pub = rospy.Publisher('/cmd_vel', Twist, queue_size=10)

    def on_odom(self, msg):
        self.odom = msg

    def pose(self):
        p = self.odom.pose.pose
        return p.position.x, p.position.y, 2.0 * math.atan2(p.orientation.z, p.orientation.w)

    def run(self):
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        while self.odom is None and not rospy.is_shutdown():
            if rospy.Time.now() > deadline:
                print('manual demo: no /odom from the control loop', flush=True)
                return 1
            rospy.sleep(0.1)
        print(f"{'pattern':<20} {'dx (m)':>8} {'dy (m)':>8} {'turned (deg)':>12} {'path (m)':>9}")
        for name, vx, vy, wz, seconds in PATTERNS:
            x0, y0, th0 = self.pose()
            cmd = Twist()
            cmd.linear.x, cmd.linear.y, cmd.angular.z = vx, vy, wz
            rate = rospy.Rate(20)
            end = rospy.Time.now() + rospy.Duration(seconds)
            path, turned, last = 0.0, 0.0, (x0, y0, th0)

            def accumulate():
                nonlocal path, turned, last
                x, y, th = self.pose()
                path += math.hypot(x - last[0], y - last[1])
                turned += math.remainder(th - last[2], 2 * math.pi)
                last = (x, y, th)

            while rospy.Time.now() < end and not rospy.is_shutdown():
                self.pub.publish(cmd)
                accumulate()
                rate.sleep()
            rospy.sleep(0.8)  # timeout (0.25 s) plus deceleration
            accumulate()
            x1, y1, th1 = last
            # Displacement in the body frame at the start of the pattern.
            dx = math.cos(th0) * (x1 - x0) + math.sin(th0) * (y1 - y0)
            dy = -math.sin(th0) * (x1 - x0) + math.cos(th0) * (y1 - y0)
            print(f'{name:<20} {dx:8.3f} {dy:8.3f} {math.degrees(turned):12.1f} {path:9.3f}', flush=True)
        print('manual demo: done', flush=True)
        return 0


if __name__ == '__main__':
    rospy.init_node('manual_patterns')
    sys.exit(Demo().run())
