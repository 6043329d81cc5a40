#!/usr/bin/env python3
"""The patterns' geometry (omni_control.patterns) and the pattern tool's arguments. No ROS
graph needed: run by `make test` (JUnit through rosunit) and by hand with plain python3."""
import contextlib
import io
import math
import os
import sys
import unittest

# By hand, from the source tree; under catkin the devel space has it already.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from omni_control import patterns  # noqa: E402
from omni_control.pattern_tool import parse_args  # noqa: E402

CORNER = math.radians(10.0)  # the follower's corner_angle: gentler turns are not stopped at
WORKSPACE = (-0.7, 0.7, 1.0, 3.0)  # INTERFACES: where goals are accepted
EXACT = 1e-9  # m, rad: plain trigonometry on values of order 1


def segments(points):
    return [math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(points, points[1:])]


class LinesTest(unittest.TestCase):
    def check_line(self, name, direction_deg, heading_deg):
        heading = math.radians(heading_deg)
        pts = patterns.waypoints(name, 0.8, (0.1, 2.2), heading)
        self.assertEqual(len(pts), 2)
        (x0, y0, h0), (x1, y1, h1) = pts
        self.assertAlmostEqual(math.hypot(x1 - x0, y1 - y0), 0.8, delta=EXACT)
        self.assertAlmostEqual(0.5 * (x0 + x1), 0.1, delta=EXACT)
        self.assertAlmostEqual(0.5 * (y0 + y1), 2.2, delta=EXACT)
        direction = math.atan2(y1 - y0, x1 - x0)
        self.assertAlmostEqual(math.remainder(direction - heading - math.radians(direction_deg), 2 * math.pi), 0.0,
                               delta=EXACT)
        self.assertEqual((h0, h1), (heading, heading))

    def test_line_runs_along_the_body_x(self):
        self.check_line('line', 0.0, 0.0)
        self.check_line('line', 0.0, 30.0)

    def test_sideways_runs_along_the_body_y(self):
        self.check_line('sideways', 90.0, 0.0)
        self.check_line('sideways', 90.0, -60.0)

    def test_diagonal_runs_at_45_degrees(self):
        self.check_line('diagonal', 45.0, 0.0)
        self.check_line('diagonal', 45.0, 90.0)

    def test_duration_bound_is_the_issues(self):
        pts = patterns.waypoints('sideways', 0.8)
        self.assertAlmostEqual(patterns.duration_bound(pts, 0.4), 1.15 * 0.8 / 0.4 + 1.5, delta=EXACT)


class CurvesTest(unittest.TestCase):
    def check_gentle(self, pts, shortest=0.5 * patterns.SPACING):
        angles = patterns.turn_angles(pts)
        self.assertLess(max(angles), CORNER)
        self.assertEqual(patterns.corners(pts), [])
        for d in segments(pts):
            self.assertLessEqual(d, patterns.SPACING + 1e-4)
            self.assertGreater(d, shortest)

    def test_circle_is_a_closed_gentle_polyline_on_the_radius(self):
        pts = patterns.waypoints('circle', 0.4)
        for x, y, yaw in pts:
            self.assertAlmostEqual(math.hypot(x - 0.0, y - 2.0), 0.4, delta=EXACT)
            self.assertEqual(yaw, 0.0)
        self.assertAlmostEqual(pts[0][0], pts[-1][0], delta=EXACT)
        self.assertAlmostEqual(pts[0][1], pts[-1][1], delta=EXACT)
        # Starts below the centre, driving along +x (counter-clockwise).
        self.assertAlmostEqual(pts[0][1], 1.6, delta=EXACT)
        self.assertGreater(pts[1][0], pts[0][0])
        self.check_gentle(pts)
        # A polygon of n sides is 2 n r sin(pi/n) long: short of 2 pi r by pi^2/(6 n^2), 0.02 %.
        n = len(pts) - 1
        self.assertAlmostEqual(patterns.path_length(pts), 2 * n * 0.4 * math.sin(math.pi / n), delta=EXACT)
        self.assertLess(2 * math.pi * 0.4 - patterns.path_length(pts), 2e-4 * 2 * math.pi * 0.4)

    def test_circle_spin_turns_once_while_circling(self):
        pts = patterns.waypoints('circle_spin', 0.4, heading=math.radians(20.0))
        steps = [b[2] - a[2] for a, b in zip(pts, pts[1:])]
        self.assertTrue(all(0.0 < s < CORNER for s in steps))
        self.assertAlmostEqual(pts[-1][2] - pts[0][2], 2 * math.pi, delta=EXACT)
        self.assertAlmostEqual(pts[0][2], math.radians(20.0), delta=EXACT)
        self.check_gentle(pts)

    def test_figure8_has_its_width_height_and_crossing(self):
        pts = patterns.waypoints('figure8', 1.0)
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        # An extreme between two waypoints is missed by the sag there: at the tips (radius
        # 0.72 m, 2.5 cm steps) (0.0125)^2 / (2 x 0.72) = 0.1 mm; at the top and bottom the
        # steps turn 5 deg at most, r (1 - cos 2.5 deg) = 0.1 mm on the 0.09 m radius. An
        # extent loses that at both of its ends.
        self.assertAlmostEqual(max(xs) - min(xs), 1.0, delta=2.5e-4)
        self.assertAlmostEqual(max(ys) - min(ys), 0.6, delta=2.5e-4)
        self.assertAlmostEqual(0.5 * (max(xs) + min(xs)), 0.0, delta=1e-4)
        self.assertAlmostEqual(0.5 * (max(ys) + min(ys)), 2.0, delta=1e-4)
        # From the crossing, through it again half way, back to it.
        for p in (pts[0], pts[len(pts) // 2], pts[-1]):
            self.assertAlmostEqual(math.hypot(p[0], p[1] - 2.0), 0.0, delta=1e-3)
        # Closer where it is tight (the top and bottom of a lobe), never a corner.
        self.check_gentle(pts, 0.2 * patterns.SPACING)
        self.assertLess(max(patterns.turn_angles(pts)), patterns.MAX_TURN + math.radians(0.5))
        self.assertLess(max(segments(pts)), patterns.SPACING + 1e-4)

    def test_square_stops_at_each_corner(self):
        pts = patterns.waypoints('square', 0.5, (0.0, 2.0), math.radians(90.0))
        self.assertEqual(len(pts), 5)
        for d in segments(pts):
            self.assertAlmostEqual(d, 0.5, delta=EXACT)
        self.assertEqual(len(patterns.corners(pts)), 3)
        for a in patterns.turn_angles(pts):
            self.assertAlmostEqual(a, 0.5 * math.pi, delta=EXACT)
        self.assertAlmostEqual(pts[0][0], pts[-1][0], delta=EXACT)
        self.assertAlmostEqual(pts[0][1], pts[-1][1], delta=EXACT)
        # Rotated with the heading: the first side runs along the body x, here world +y.
        self.assertAlmostEqual(pts[1][0] - pts[0][0], 0.0, delta=EXACT)
        self.assertAlmostEqual(pts[1][1] - pts[0][1], 0.5, delta=EXACT)

    def test_spin_turns_once_in_place_the_short_way_each_step(self):
        pts = patterns.waypoints('spin', centre=(0.2, 1.8), heading=math.radians(-30.0))
        for x, y, _ in pts:
            self.assertEqual((x, y), (0.2, 1.8))
        steps = [b[2] - a[2] for a, b in zip(pts, pts[1:])]
        self.assertTrue(all(0.0 < s < math.pi for s in steps))
        self.assertAlmostEqual(sum(steps), 2 * math.pi, delta=EXACT)
        self.assertEqual(patterns.path_length(pts), 0.0)
        self.assertAlmostEqual(patterns.duration_bound(pts, 0.0), 1.15 * 2 * math.pi / 1.35 + 1.5, delta=EXACT)


class DefaultsTest(unittest.TestCase):
    def test_every_default_pattern_is_inside_the_workspace(self):
        for name in patterns.NAMES:
            for x, y, _ in patterns.waypoints(name):
                self.assertTrue(WORKSPACE[0] <= x <= WORKSPACE[1] and WORKSPACE[2] <= y <= WORKSPACE[3],
                                '%s: (%.3f, %.3f)' % (name, x, y))

    def test_the_issues_sizes_and_speeds(self):
        self.assertEqual(patterns.DEFAULTS['circle'], (0.4, 0.3))
        self.assertEqual(patterns.DEFAULTS['circle_spin'], (0.4, 0.25))
        self.assertEqual(patterns.DEFAULTS['square'], (0.5, 0.4))
        self.assertEqual(patterns.DEFAULTS['figure8'], (1.0, 0.3))
        self.assertEqual(patterns.DEFAULTS['sideways'], (0.8, 0.4))
        self.assertEqual(patterns.DEFAULTS['diagonal'], (0.8, 0.4))

    def test_unknown_name_and_bad_size_are_refused(self):
        with self.assertRaises(ValueError):
            patterns.waypoints('zigzag')
        with self.assertRaises(ValueError):
            patterns.waypoints('circle', -0.1)
        with self.assertRaises(ValueError):
            patterns.waypoints('line', float('nan'))

    def test_to_path_keeps_each_heading_untimed(self):
        try:
            import nav_msgs.msg  # noqa: F401
        except ImportError:
            self.skipTest('no ROS messages on this python')
        pts = patterns.waypoints('circle_spin', 0.4)
        path = patterns.to_path(pts, 'map')
        self.assertEqual(path.header.frame_id, 'map')
        self.assertEqual(len(path.poses), len(pts))
        for ps, (x, y, yaw) in zip(path.poses, pts):
            q = ps.pose.orientation
            self.assertEqual(ps.header.stamp.to_sec(), 0.0)
            self.assertEqual((ps.pose.position.x, ps.pose.position.y), (x, y))
            self.assertAlmostEqual(math.remainder(2 * math.atan2(q.z, q.w) - yaw, 2 * math.pi), 0.0, delta=EXACT)


class ArgumentsTest(unittest.TestCase):
    def test_defaults_come_from_the_pattern(self):
        args = parse_args(['circle_spin'])
        self.assertEqual((args.size, args.speed, args.centre, args.heading), (0.4, 0.25, (0.0, 2.0), 0.0))

    def test_options(self):
        args = parse_args(['square', '--size', '0.3', '--speed', '0.2', '--centre', '0.1,1.9', '--heading', '45'])
        self.assertEqual((args.size, args.speed, args.centre, args.heading), (0.3, 0.2, (0.1, 1.9), 45.0))

    def test_bad_arguments_exit(self):
        for argv in (['circle', '--centre', '1'], ['line', '--speed', '-1'], ['hexagon'], ['line', '--size', '0']):
            with self.assertRaises(SystemExit), contextlib.redirect_stderr(io.StringIO()):
                parse_args(argv)


if __name__ == '__main__':
    if any(arg.startswith('--gtest_output=xml:') for arg in sys.argv):
        import rosunit
        rosunit.unitrun('omni_control', 'test_patterns', '__main__')  # every class here
    else:
        unittest.main()
