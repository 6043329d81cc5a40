#!/usr/bin/env python3
"""rostest: a lockstep client's process killed; simulated time goes on at once.

sim.launch at real time. Once the simulated camera runs in lockstep (frames on
camera/image_raw), the test ends camera_manager, the process that holds it: with SIGKILL (~kill
sigkill, a crash) or `rosnode kill` (~kill rosnode, a clean shutdown). The simulator notices when
that process's /clock link closes and drops its clients: simulated time must go on past what the
dead client had allowed within ~max_stall of wall time (before, it stopped for sync_timeout, 2 s),
and keep up with real time afterwards. A clean shutdown closes the links only after roscpp has
noticed the request (up to 0.1 s) and unregistered its publishers with the master: about 0.13 s
here.
"""
import os
import signal
import threading
import time
import xmlrpc.client
import unittest

import rosgraph
import rosnode
import rospy
import rostest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image

WATCH = 3.0       # s of wall time watched after the kill
RESUMED = 0.04    # s of simulated time past the kill that show it goes on
CLIENT = '/camera_manager'


class TestLockstepClientKilled(unittest.TestCase):
    def test_time_goes_on_after_the_kill(self):
        lock = threading.Lock()
        clocks = []  # (wall, simulated) of each /clock
        frames = []

        def on_clock(msg):
            with lock:
                clocks.append((time.monotonic(), msg.clock.to_sec()))

        rospy.Subscriber('/clock', Clock, on_clock, queue_size=1000)
        rospy.Subscriber('camera/image_raw', Image, lambda m: frames.append(m.header.stamp.to_sec()), queue_size=10)
        give_up = time.monotonic() + 60.0
        while len(frames) < 10 and time.monotonic() < give_up and not rospy.is_shutdown():
            time.sleep(0.05)
        self.assertGreaterEqual(len(frames), 10, 'no frames from the simulated camera')

        how = rospy.get_param('~kill', 'sigkill')
        max_stall = rospy.get_param('~max_stall', 0.2)
        if how == 'sigkill':
            # The process id from the node itself (getPid), as rosnode does.
            uri = rosgraph.Master(rospy.get_name()).lookupNode(CLIENT)
            pid = xmlrpc.client.ServerProxy(uri).getPid(rospy.get_name())[2]
            wall_kill = time.monotonic()
            os.kill(pid, signal.SIGKILL)
        else:
            wall_kill = time.monotonic()
            killed, failed = rosnode.kill_nodes([CLIENT])
            self.assertEqual(failed, [], 'rosnode kill %s failed' % CLIENT)
        with lock:
            t_kill = clocks[-1][1]
        time.sleep(WATCH)
        with lock:
            seen = [c for c in clocks if wall_kill <= c[0] <= wall_kill + WATCH]
        self.assertGreater(len(seen), 2, 'no /clock after the kill')
        # Past any time the dead client had already allowed: its next frame, 33 ms ahead. The
        # follower's own wait for a late pose (0.2 s of wall time once the fused pose stops,
        # camera_timeout 75 ms after the last fix) comes after this.
        resumed = next((c for c in seen if c[1] >= t_kill + RESUMED), None)
        self.assertIsNotNone(resumed, 'simulated time stopped at %.3f s after the kill' % seen[-1][1])
        delay = resumed[0] - wall_kill
        advanced = seen[-1][1] - t_kill
        print('killed %s (%s) at %.3f s: simulated time %.3f s past it after %.3f s of wall time; '
              'it advanced %.2f s in %.2f s of wall time' % (
                  CLIENT, how, t_kill, RESUMED, delay, advanced, seen[-1][0] - wall_kill), flush=True)
        self.assertLess(delay, max_stall, 'simulated time went on only %.3f s of wall time after the kill' % delay)
        self.assertGreater(advanced, 0.8 * (seen[-1][0] - wall_kill), 'simulated time fell behind real time')

if __name__ == '__main__':
    rospy.init_node('test_lockstep_client_killed')
    rostest.rosrun('omni_system', 'test_lockstep_client_killed', TestLockstepClientKilled)
