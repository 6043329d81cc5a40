#!/usr/bin/env python3
"""The wiring check's findings and report (omni_control.wheel_check) and the tool's
arguments. No ROS graph needed: run by `make test` and by hand with plain python3."""
import contextlib
import io
import json
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from omni_control import wheel_check  # noqa: E402
from omni_control.check_wheels_tool import parse_args  # noqa: E402


class OnBlocksFindings(unittest.TestCase):
    def test_healthy_wheels_give_no_findings_and_exit_zero(self):
        findings = wheel_check.on_blocks_findings([('wheel_0_joint', 'ok', 'turned 3.14 rad')] * 2)
        self.assertEqual(findings, [])
        self.assertEqual(wheel_check.exit_code(findings), 0)
        self.assertEqual(json.loads(wheel_check.report(findings, True)), [])
        self.assertEqual(wheel_check.report(findings, False), 'all wheels healthy')

    def test_runaway_is_fixed_by_rewiring_and_slow_is_not_moving(self):
        findings = wheel_check.on_blocks_findings([
            ('wheel_0_joint', 'runaway', 'ran against its command'),
            ('wheel_1_joint', 'ok', ''),
            ('wheel_2_joint', 'not_moving', 'turned 0 rad'),
            ('wheel_3_joint', 'slow', 'turned 1 rad of 3.14')])
        self.assertEqual([(f['joint'], f['finding']) for f in findings],
                         [('wheel_0_joint', 'runaway'), ('wheel_2_joint', 'not_moving'),
                          ('wheel_3_joint', 'not_moving')])
        self.assertIn('rewire wheel_0_joint', findings[0]['fix'])
        self.assertIn('cannot fix it', findings[0]['fix'])
        self.assertEqual(wheel_check.exit_code(findings), 1)
        parsed = json.loads(wheel_check.report(findings, True))
        self.assertEqual(parsed, findings)
        self.assertIn('  fix: rewire', wheel_check.report(findings, False))

    def test_a_test_that_did_not_run_is_an_error_not_a_pass(self):
        with self.assertRaises(RuntimeError):
            wheel_check.on_blocks_findings([('wheel_0_joint', 'refused', 'a cmd_vel is fresh')])
        with self.assertRaises(ValueError):
            wheel_check.finding('wheel_0_joint', 'broken', '', '')


class Arguments(unittest.TestCase):
    def test_modes_and_bounds(self):
        self.assertTrue(parse_args(['--on-blocks']).on_blocks)
        self.assertTrue(parse_args(['--camera', '--json']).json)
        for bad in ([], ['--on-blocks', '--camera'], ['--on-blocks', '--speed', '1.5'],
                    ['--on-blocks', '--angle', '4']):
            with self.assertRaises(SystemExit), contextlib.redirect_stderr(io.StringIO()):
                parse_args(bad)


class CameraFindings(unittest.TestCase):
    J = ['wheel_%d_joint' % i for i in range(4)]

    def test_a_healthy_wiring_gives_nothing(self):
        self.assertEqual(wheel_check.camera_findings(self.J, [0, 1, 2, 3], [1, 1, 1, 1], True), [])

    def test_a_swapped_pair_and_a_mirrored_unit(self):
        f = wheel_check.camera_findings(self.J, [3, 1, 2, 0], [1, 1, -1, 1], True)
        kinds = sorted((x['joint'], x['finding']) for x in f)
        self.assertEqual(kinds, [('wheel_0_joint', 'swapped'), ('wheel_2_joint', 'mirrored'),
                                 ('wheel_3_joint', 'swapped')])
        self.assertIn('direction: -1 for wheel_2_joint', [x for x in f if x['finding'] == 'mirrored'][0]['fix'])
        self.assertIn('exchange the entries of wheel_0_joint and wheel_3_joint', f[0]['fix'])
        self.assertEqual(wheel_check.exit_code(f), 1)

    def test_no_confident_wiring_is_an_error(self):
        with self.assertRaises(RuntimeError):
            wheel_check.camera_findings(self.J, [0, 1, 2, 3], [1, 1, 1, 1], False)

    def test_displacement_is_in_the_start_body_frame(self):
        import math
        d = wheel_check.displacement((1.0, 2.0, math.pi / 2), (1.0, 2.04, math.pi / 2 + 0.1))
        self.assertAlmostEqual(d[0], 0.04)
        self.assertAlmostEqual(d[1], 0.0)
        self.assertAlmostEqual(d[2], 0.1)

if __name__ == '__main__':
    if any(arg.startswith('--gtest_output=xml:') for arg in sys.argv):
        import rosunit
        rosunit.unitrun('omni_control', 'test_wheel_check', '__main__')  # every class here
    else:
        unittest.main()
