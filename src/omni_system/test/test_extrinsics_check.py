#!/usr/bin/env python3
"""rostest: `rosrun omni_vision calibrate_extrinsics --verify` on sim.launch, with the simulated
camera tilted ~tilt_offset_deg more than the tracker believes. The tool drives a 0.8 m square
through the path action and compares the camera's view of it with the odometry. With no offset
it exits 0 with the tilt error within 0.3 deg of zero; with one it exits 1, finds the error
within 0.3 deg, and prints the fix. At the seed camera 1 deg of tilt distorts the square by a few
mm RMS against the odometry, which the carpet's creep blurs by about a millimetre."""
import re
import subprocess
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped


class ExtrinsicsCheck(unittest.TestCase):
    def test_verify(self):
        rospy.init_node('test_extrinsics_check')
        offset = float(rospy.get_param('~tilt_offset_deg'))
        rospy.wait_for_message('/omni_vision/pose', PoseWithCovarianceStamped, timeout=60.0)
        proc = subprocess.run(['rosrun', 'omni_vision', 'calibrate_extrinsics', '--verify', '--speed', '0.3'],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=200)
        print(proc.stdout, flush=True)
        m = re.search(r'tilt error ([+-][0-9.]+) deg', proc.stdout)
        self.assertIsNotNone(m, proc.stdout)
        found = float(m.group(1))
        print('[extrinsics] true tilt +%.2f deg: found %+.2f deg, exit %d' % (offset, found, proc.returncode),
              flush=True)
        self.assertAlmostEqual(found, offset, delta=0.3)
        if abs(offset) <= 0.3:
            self.assertEqual(proc.returncode, 0, proc.stdout)
            self.assertIn('OK', proc.stdout)
        else:
            self.assertEqual(proc.returncode, 1, proc.stdout)
            self.assertIn('FIX', proc.stdout)
            self.assertIn('camera_tilt_deg:=%.2f' % (45.47 + found), proc.stdout)


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_extrinsics_check', ExtrinsicsCheck)
