#!/usr/bin/env python3
"""Waits for the simulated robot to come to rest at a goal; exits 0 then, 1 on timeout.

    rosrun omni_system check_goal.py --x 0.4 --y 2.0 [--tolerance 0.01] [--timeout 120]

Judged on /sim/ground_truth (the simulator's truth, not the camera's estimate): within
`tolerance` m of (x, y) and slower than 1 cm/s. The timeout is wall time, so a stalled
simulated clock still ends the check. `make install-test` runs it from an install space.
"""
import argparse
import math
import sys
import threading
import time

import rospy
from nav_msgs.msg import Odometry

AT_REST = 0.01  # m/s


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--x', type=float, required=True)
    parser.add_argument('--y', type=float, required=True)
    parser.add_argument('--tolerance', type=float, default=0.01, help='m (default 0.01)')
    parser.add_argument('--timeout', type=float, default=120.0, help='wall s (default 120)')
    args = parser.parse_args(rospy.myargv()[1:])

    rospy.init_node('check_goal', anonymous=True, disable_signals=True)
    lock = threading.Lock()
    last = {}

    def on_truth(msg):
        p, v = msg.pose.pose.position, msg.twist.twist.linear
        with lock:
            last['d'] = math.hypot(p.x - args.x, p.y - args.y)
            last['v'] = math.hypot(v.x, v.y)
            last['p'] = (p.x, p.y)
            last['t'] = msg.header.stamp.to_sec()

    rospy.Subscriber('/sim/ground_truth', Odometry, on_truth)
    end = time.monotonic() + args.timeout
    next_print = 0.0
    while time.monotonic() < end:
        with lock:
            state = dict(last)
        if state and state['d'] <= args.tolerance and state['v'] < AT_REST:
            print('check_goal: reached (%.3f, %.3f), %.1f mm from the goal, at t = %.2f s'
                  % (state['p'][0], state['p'][1], state['d'] * 1000.0, state['t']), flush=True)
            return 0
        if state and time.monotonic() >= next_print:
            print('check_goal: t = %.2f s, %.3f m to go' % (state['t'], state['d']), flush=True)
            next_print = time.monotonic() + 5.0
        time.sleep(0.05)
    print('check_goal: FAILED: not at rest within %.3f m of (%.2f, %.2f) after %.0f s%s'
          % (args.tolerance, args.x, args.y, args.timeout,
             '' if last else ' (no /sim/ground_truth received)'), flush=True)
    return 1


if __name__ == '__main__':
    sys.exit(main())
