#!/usr/bin/env python3
"""rostest: the same commanded run gives the same ground truth at sim_speed 1 and 0.

The simulator is started twice (as its own process, sim_speed 1 then 0) and driven by the
same lockstep client. Physics, control and command timing are all on simulated time, and
the client's commands reach the simulator at the same simulated instants, so the two runs
are the same to the last bit; the stated tolerance is 1 µm (and 1e-6 rad), far below
anything physical, to leave room only for floating-point reassociation. The hard floor is
used so that slip, the most path-dependent part of the model, is part of the run, and the
first command pushes the robot into a box (launch file: its face at x = 0.40 m stops the tyres,
0.165 m ahead of the centre, at x = 0.235 m; unhindered it would reach 0.3 m), so that contact is part of it too.
"""
import math
import subprocess
import unittest

import roslib.packages
import rospy
import rostest

from omni_system.sim_client import SimClient

NODE = roslib.packages.find_node('omni_control', 'control_loop_node')[0]
PROFILE = [(0.4, 0.0, 0.0, 1.0), (0.2, 0.3, 1.0, 1.0), (0.0, -0.4, -1.5, 1.0)]


class SpeedEquivalence(unittest.TestCase):
    def run_once(self, client, speed):
        rospy.set_param('/control_loop/sim_speed', speed)
        client.reset()
        proc = subprocess.Popen([NODE, '__name:=control_loop'])
        try:
            t = client.register(until=0.5)
            log = []
            for vx, vy, wz, seconds in PROFILE:
                t = client.drive(t, vx, vy, wz, seconds, on_step=lambda _t: log.append(client.truth_pose()))
            t = client.idle(t, 0.5, on_step=lambda _t: log.append(client.truth_pose()))
            client.release()
            return log
        finally:
            proc.terminate()
            proc.wait(timeout=10)

    def test_same_run_at_any_speed(self):
        client = SimClient()
        real_time = self.run_once(client, 1.0)
        fast = self.run_once(client, 0.0)
        self.assertEqual(len(real_time), len(fast))
        worst_pos = max(math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in zip(real_time, fast))
        worst_yaw = max(abs(math.remainder(a[2] - b[2], 2 * math.pi)) for a, b in zip(real_time, fast))
        moved = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(real_time, real_time[1:]))
        max_x = max(p[0] for p in real_time)
        print(f'sim_speed 1 vs 0 over {len(fast)} samples ({moved:.3f} m travelled, x {max_x:.4f} m at most): '
              f'largest difference {worst_pos:.2e} m, {worst_yaw:.2e} rad', flush=True)
        self.assertGreater(moved, 0.2)
        # The box held the first second's 0.4 m/s: the robot got no farther than its face.
        self.assertLess(max_x, 0.24)
        self.assertGreater(max_x, 0.22)
        self.assertLess(worst_pos, 1e-6)
        self.assertLess(worst_yaw, 1e-6)


if __name__ == '__main__':
    rospy.init_node('test_speed_equivalence')
    rostest.rosrun('omni_control', 'test_speed_equivalence', SpeedEquivalence)
