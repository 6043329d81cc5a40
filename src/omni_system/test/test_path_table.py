#!/usr/bin/env python3
"""rostest: one row of issue 17's table through the whole simulated system.

The pattern is driven as `rosrun omni_control pattern NAME` drives it (its default size and
speed, centred at (0, 2.0)): to its start, then the pattern through /omni_control/follow_path.
The pattern part is judged on /sim/ground_truth against the planned trajectory
(omni_system.path_record, the same analysis as `make demo-paths`), by the issue's own figures:
- the distance from the path, RMS and max, the first 0.1 m exempt from the max (the start from
  rest), and the yaw RMS, as the table gives them per pattern;
- the square's corners are stopped at, so the robot passes each within 5 mm;
- the end within 5 mm and 1 deg of the last waypoint: the follower settles within 2 mm and
  0.23 deg of its fused pose, and the camera adds its own 2-2.5 mm and 0.6 deg;
- at most 1.15 x (length / speed) + 1.5 s, the issue's bound on a near time-optimal
  trajectory (the ramps, the stops and the settle included).
The limits are the issue's; a failure prints every figure measured, for tuning the follower.
"""
import math
import unittest

import actionlib
import rospy
import rostest
from omni_msgs.msg import FollowPathAction

from omni_system import path_record


class PathTableTest(unittest.TestCase):
    def test_pattern_through_the_camera(self):
        name = rospy.get_param('~pattern')
        record = path_record.PathRecord()
        stepper = path_record.Stepper(record)
        stepper.start()
        try:
            action = actionlib.SimpleActionClient('/omni_control/follow_path', FollowPathAction)
            self.assertTrue(action.wait_for_server(rospy.Duration(30.0)), 'no /omni_control/follow_path server')
            stats, _, failure = path_record.run_pattern(action, record, name, say=lambda t: print(t, flush=True))
        finally:
            stepper.stop()
        self.assertIsNone(stepper.error, 'lockstep stepping: %s' % stepper.error)
        self.assertIsNotNone(stats, failure)
        print(path_record.summary(stats), flush=True)
        verdicts = path_record.check(stats)
        report = '\n'.join('  ' + line for line in path_record.report(verdicts))
        print(report, flush=True)
        self.assertIsNone(failure, failure)
        # Every sample seen (500 Hz), so the max missed nothing.
        gaps = max(b[0] - a[0] for a, b in zip(stats.truth, stats.truth[1:]))
        self.assertLess(gaps, 0.0021)
        # The trajectory is the pattern: as long as its waypoints (the rounding of a polyline's
        # 3.6 deg turns shortens a circle by well under 1 %).
        self.assertAlmostEqual(stats.plan_length, stats.pattern_length, delta=0.01 * stats.pattern_length + 0.005)
        self.assertTrue(math.isfinite(stats.max))
        if not all(v[3] for v in verdicts):
            self.fail('%s misses the table:\n%s' % (name, report))


if __name__ == '__main__':
    rospy.init_node('test_path_table', anonymous=False)
    rostest.rosrun('omni_system', 'test_path_table', PathTableTest)
