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


if __name__ == '__main__':
    if any(arg.startswith('--gtest_output=xml:') for arg in sys.argv):
        import rosunit
        rosunit.unitrun('omni_control', 'test_wheel_check', '__main__')  # every class here
    else:
        unittest.main()
