#!/usr/bin/env python3
"""omni_system.path_record's analysis on made-up runs whose errors are known exactly: the
distance from the path, the exemption of its first 0.1 m, the branch held where a path
crosses itself, the yaw error, the final error, the corners, the table's verdicts. No ROS
graph needed: run by `make test` (JUnit through rosunit) and by hand."""
import math
import os
import sys
import tempfile
import unittest

from omni_system import path_record

# The plan's polyline is 1 mm of arc per sample on a 0.4 m circle: it lies inside the arc
# by r (1 - cos(0.5 mm / r)) = 0.3 um, far below the millimetres judged.
R, CENTRE, SPEED = 0.4, (0.0, 2.0), 0.3
POLY = 1e-6  # m


def circle_plan(n=2513, t0=10.0, yaw=lambda a: 0.0):
    plan = []
    for k in range(n + 1):
        a = -0.5 * math.pi + 2 * math.pi * k / n
        s = R * 2 * math.pi * k / n
        plan.append((t0 + s / SPEED, CENTRE[0] + R * math.cos(a), CENTRE[1] + R * math.sin(a), yaw(a)))
    return plan


def radial(plan, offset_of_s, yaw_offset=0.0, every=5):
    """Ground truth off the plan by offset_of_s(s) outwards, at every `every`-th sample."""
    truth, s = [], 0.0
    for i, (t, x, y, yaw) in enumerate(plan):
        if i:
            s += math.hypot(x - plan[i - 1][1], y - plan[i - 1][2])
        if i % every and i != len(plan) - 1:
            continue
        dx, dy = x - CENTRE[0], y - CENTRE[1]
        r = math.hypot(dx, dy)
        d = offset_of_s(s)
        truth.append((t, x + d * dx / r, y + d * dy / r, yaw + yaw_offset))
    return truth


def segment_distance(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    u = max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)))
    return math.hypot(a[0] + u * dx - p[0], a[1] + u * dy - p[1])


def points_of(plan, step=25):
    return [(p[1], p[2], p[3]) for p in plan[::step]] + [plan[-1][1:]]


class AnalysisTest(unittest.TestCase):
    def test_offset_circle(self):
        plan = circle_plan()
        # 2 mm out everywhere, 9 mm out over the first 5 cm (exempt from the max, not the RMS).
        truth = radial(plan, lambda s: 0.009 if s < 0.05 else 0.002, math.radians(0.5))
        stats = path_record.analyse('circle', points_of(plan), SPEED, plan, truth, plan[-1][0], 9.0, 11.1)
        self.assertAlmostEqual(stats.max, 0.002, delta=POLY)
        self.assertAlmostEqual(stats.max_all, 0.009, delta=POLY)
        frac = 0.05 / (2 * math.pi * R)  # of the samples, evenly spaced along the circle
        self.assertAlmostEqual(stats.rms, math.sqrt(frac * 0.009 ** 2 + (1 - frac) * 0.002 ** 2), delta=2e-5)
        self.assertAlmostEqual(math.degrees(stats.yaw_rms), 0.5, delta=1e-9)
        self.assertAlmostEqual(stats.final_position, 0.002, delta=POLY)
        self.assertAlmostEqual(math.degrees(stats.final_yaw), 0.5, delta=1e-9)
        verdicts = {v[0]: v[3] for v in path_record.check(stats)}
        self.assertTrue(all(verdicts.values()), verdicts)
        # 7 mm at one point past the exemption: over the circle's 6 mm max.
        truth = radial(plan, lambda s: 0.007 if 1.0 < s < 1.001 else 0.002, every=1)
        stats = path_record.analyse('circle', points_of(plan), SPEED, plan, truth, plan[-1][0], 9.0, 11.1)
        self.assertAlmostEqual(stats.max, 0.007, delta=POLY)
        self.assertFalse(dict((v[0], v[3]) for v in path_record.check(stats))['distance max past 0.1 m (m)'])

    def test_plot_and_csv_are_written(self):
        plan = circle_plan()
        truth = radial(plan, lambda s: 0.002 + 0.001 * math.sin(20 * s))
        stats = path_record.analyse('circle', points_of(plan), SPEED, plan, truth, plan[-1][0], 9.0, 11.1)
        with tempfile.TemporaryDirectory() as folder:
            png, csv = os.path.join(folder, 'circle.png'), os.path.join(folder, 'circle.csv')
            path_record.plot(stats, png, 'circle')
            path_record.write_csv(stats, csv)
            with open(png, 'rb') as f:
                self.assertEqual(f.read(8), b'\x89PNG\r\n\x1a\n')
            with open(csv) as f:
                rows = f.read().splitlines()
        self.assertEqual(len(rows), 1 + len(plan) + len(truth))

    def test_heading_at_the_nearest_point_of_a_turning_path(self):
        plan = circle_plan(yaw=lambda a: math.remainder(a + 0.5 * math.pi, 2 * math.pi))
        truth = radial(plan, lambda s: 0.001, math.radians(-1.2))
        stats = path_record.analyse('circle_spin', points_of(plan), SPEED, plan, truth, plan[-1][0], 9.0, 13.0)
        self.assertAlmostEqual(math.degrees(stats.yaw_rms), 1.2, delta=1e-6)
        self.assertAlmostEqual(math.degrees(stats.yaw_max), 1.2, delta=1e-6)

    def test_the_branch_is_held_where_the_path_crosses_itself(self):
        # A figure 8 crossing at the centre at 6 s: a sample at that time but on the other
        # branch (the one of 0.1 s) is judged against its own branch, not the one it lies on.
        plan, n = [], 4000
        for k in range(n + 1):
            u = 2 * math.pi * k / n
            plan.append((12.0 * k / n, 0.5 * math.sin(u), 2.0 + 0.3 * math.sin(2 * u), 0.0))
        other = plan[n // 120]
        truth = [(6.0, other[1], other[2], 0.0)]
        own = min(segment_distance(truth[0][1:3], a[1:3], b[1:3])
                  for a, b in zip(plan[n // 4:3 * n // 4], plan[n // 4 + 1:3 * n // 4 + 1]))
        self.assertGreater(own, 0.003)
        stats = path_record.analyse('figure8', points_of(plan), SPEED, plan, truth, 6.0)
        self.assertAlmostEqual(stats.max_all, own, delta=1e-9)

    def test_square_corners_and_duration(self):
        corners = [(-0.25, 1.75), (0.25, 1.75), (0.25, 2.25), (-0.25, 2.25), (-0.25, 1.75)]
        plan, t = [], 0.0
        for a, b in zip(corners, corners[1:]):
            for k in range(500):
                w = k / 500
                plan.append((t, a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), 0.0))
                t += 0.004
        plan.append((t, corners[-1][0], corners[-1][1], 0.0))
        # The robot waits 4 mm short of the third corner (x and y both 2.83 mm inside) while
        # the plan passes within 1 cm of it.
        truth = list(plan)
        cut = 1000
        for j in range(cut - 10, cut + 11):
            truth[j] = (plan[j][0], 0.25 - 0.004 / math.sqrt(2), 2.25 - 0.004 / math.sqrt(2), 0.0)
        points = [(c[0], c[1], 0.0) for c in corners]
        stats = path_record.analyse('square', points, 0.4, plan, truth, t, 7.5, 7.25, points[:-1])
        misses = [m for _, m in stats.corners]
        self.assertAlmostEqual(misses[2], 0.004, delta=1e-9)
        self.assertEqual([m for i, m in enumerate(misses) if i != 2], [0.0, 0.0, 0.0])
        verdicts = {v[0]: v for v in path_record.check(stats)}
        self.assertTrue(verdicts['corner 3 (0.250, 2.250) closest (m)'][3])
        # Within 5 mm of the end from 7.98 s (the result's 7.5 s is the follower's, not judged).
        self.assertAlmostEqual(stats.duration, 8.0 - 0.005 / 0.25, delta=0.005)
        self.assertFalse(verdicts['duration (s)'][3])


if __name__ == '__main__':
    if any(arg.startswith('--gtest_output=xml:') for arg in sys.argv):
        import rosunit
        rosunit.unitrun('omni_system', 'test_path_analysis', AnalysisTest)
    else:
        unittest.main()
