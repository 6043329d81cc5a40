#!/usr/bin/env python3
"""rostest: the paper's seed run, closed through the simulated camera (sim.launch, 320x240).

The robot starts at (0, 1.2, 0) and the follower takes the goal (0.40, 2.00, 0) from sim.launch's
goal arguments; the pose it steers by is the fusion of the tracker's fixes and the odometry.
Everything is judged against /sim/ground_truth:
- final position <= 5 mm, yaw <= 1 deg: the follower stops within its 2 mm / 0.23 deg
  tolerance of what the fused pose says, and the tracker at 320x240 is off by up to 2.5 mm
  and 0.36 deg RMS (vision_accuracy.test), so 2 + 2.5 mm and 0.23 + 2 x 0.36 deg with room;
- never more than 10 mm off the start -> goal line: on ground truth the same run stays within
  2 mm (follower_straight_run.test); the camera adds its 1-2.5 mm error and the frame-to-frame
  jitter the PID answers, so 10 mm is where something is really wrong;
- the goal reached within 8 s of simulated time from the trajectory start: the trajectory is
  2.66 s and settling 0.2 s; 8 s leaves room for a slow settle but not for a stall.
"""
import time
import unittest

import rospy
import rostest

from omni_system.run_record import RunRecord

from omni_system.sim_client import SimClient

START = (0.0, 1.2, 0.0)
GOAL = (0.4, 2.0, 0.0)
FINAL_POSITION = 0.005   # m
FINAL_YAW_DEG = 1.0
MAX_OFF_LINE = 0.010     # m
TIME_TO_GOAL = 8.0       # s, simulated
STEP = 0.05              # s: lockstep increments of the test


class SeedRunTest(unittest.TestCase):
    def test_seed_run_through_the_camera(self):
        rospy.init_node('test_seed_run')
        rec = RunRecord(START, GOAL)
        client = SimClient()
        t = client.register(until=0.01, timeout=60.0)
        reached = None
        while t < 15.0:
            t = client.idle(t, STEP, step=STEP)
            self.wait_record(rec, t)
            with rec.lock:
                outcome = rec.outcome
            if outcome:
                self.assertEqual(outcome[0], 'succeeded', outcome[1])
                reached = outcome[2]
                break
        self.assertIsNotNone(reached, 'goal not reached by %.1f s (phase: %s)' % (t, rec.phase(t)))
        t = client.idle(t, 0.5, step=STEP)  # at rest
        self.wait_record(rec, t)
        client.release()

        window = rec.trajectory_window()
        self.assertIsNotNone(window, 'no planned path was published')
        pos_err, yaw_err, last = rec.final_error()
        off, worst = rec.max_line_distance()
        truth = list(rec.truth)
        gaps = max(b[0] - a[0] for a, b in zip(truth, truth[1:]))
        print('seed run: time to goal %.2f s (trajectory %.2f s); final %.2f mm, %.3f deg; max off the line '
              '%.2f mm at (%.3f, %.3f); %d ground-truth samples, largest gap %.1f ms' % (
                  reached - window[0], window[1] - window[0], pos_err * 1e3, abs(yaw_err) * 57.29578,
                  off * 1e3, worst[1], worst[2], len(truth), gaps * 1e3), flush=True)
        # Every sample seen (500 Hz), so the line check missed nothing.
        self.assertLess(gaps, 0.0021)
        self.assertLess(abs(last[4]), 0.001, 'not at rest')
        self.assertLessEqual(reached - window[0], TIME_TO_GOAL)
        self.assertLessEqual(pos_err, FINAL_POSITION)
        self.assertLessEqual(abs(yaw_err) * 57.29578, FINAL_YAW_DEG)
        self.assertLessEqual(off, MAX_OFF_LINE)
        # The run went where it should: it started at START (the line's first point).
        self.assertLess(abs(truth[0][1] - START[0]) + abs(truth[0][2] - START[1]), 0.002)

    def wait_record(self, rec, t, timeout=30.0):
        """Waits until the record's own subscription has the ground truth of time t."""
        wall_end = time.monotonic() + timeout
        while True:
            last = rec.latest_truth()
            if last is not None and last[0] >= t - 1e-6:
                return
            if time.monotonic() > wall_end:
                self.fail('the record has no ground truth of %.3f s (newest: %s)' % (t, last and last[0]))
            time.sleep(0.002)

if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_seed_run', SeedRunTest)
