#!/usr/bin/env python3
"""rostest: /diagnostics_agg of sim.launch has the four groups, each with its statuses.

Every status sim.launch publishes on /diagnostics lands in its group of Camera, Control,
Hardware or Simulation (nothing in the aggregator's catch-all "Other"), and no group is stale.
"""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray

# Every status of the simulation, and the group it belongs to.
GROUP_OF = {
    'camera_manager: marker_tracker': 'Camera',
    'camera_manager: obstacle_sensor': 'Camera',
    'control_loop: control_loop': 'Control',
    'control_loop: base_controller': 'Control',
    'pose_fusion: pose_fusion': 'Control',
    'follower: follower': 'Control',
    'teleop: teleop': 'Control',
    'control_loop: hardware': 'Hardware',
    'sim_camera: sim_camera': 'Simulation',
}
STALE = 3  # DiagnosticStatus's STALE level (Noetic's message has no constant for it)


class DiagnosticsAggTest(unittest.TestCase):
    def test_four_groups(self):
        rospy.init_node('test_diagnostics_agg')
        lock = threading.Lock()
        latest = {}

        def on_agg(msg):
            with lock:
                latest.clear()
                latest.update({s.name: s.level for s in msg.status})

        rospy.Subscriber('/diagnostics_agg', DiagnosticArray, on_agg)
        wanted = ['/%s/%s' % (group, name) for name, group in GROUP_OF.items()]
        deadline = time.monotonic() + 40.0
        levels = {}
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with lock:
                levels = dict(latest)
            if all(w in levels for w in wanted):
                break
            time.sleep(0.2)
        print('/diagnostics_agg: %s' % sorted(levels), flush=True)
        for group in sorted(set(GROUP_OF.values())):
            self.assertIn('/' + group, levels, 'no %s group' % group)
            self.assertNotEqual(levels['/' + group], STALE, '%s is stale' % group)
        for w in wanted:
            self.assertIn(w, levels)
        self.assertEqual([n for n in levels if n.startswith('/Other')], [], 'statuses left ungrouped')


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_diagnostics_agg', DiagnosticsAggTest)
