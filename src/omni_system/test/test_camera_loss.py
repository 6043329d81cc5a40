#!/usr/bin/env python3
"""rostest: the camera pipeline killed mid-run; the robot stops, and the joystick still drives it.

The run is the seed goal through /move_base, or (~path true) the same line as a path of two
waypoints through /omni_control/follow_path.

In the middle of the seed run (cruising at 0.40 m/s along the line) the test SIGKILLs the
process of camera_manager, the nodelet manager that holds the simulated camera and the tracker:
what a crashed camera computer looks like to the rest. Then, against /sim/ground_truth:
- the robot is at rest within 0.5 s of simulated time after the kill, and within the time and
  distance budget below of where it was at the kill;
- world -> odom keeps its last correction (the fusion lives on, in its own process);
- the fusion, the follower and the base are alive, and the goal ends ABORTED ("pose lost");
- the joystick (js_event records into joy_node's FIFO -> teleop -> the follower's command mux
  -> the base) drives the robot forward although the follower has no pose at all.

The stop budget, from the configuration: the fusion falls silent when its last fix is older than
camera_timeout (pose_fusion.yaml), the follower stops when its fused pose is older than
pose_timeout (follower.yaml), at its next 20 ms step; then the base brakes for a stop at
stop_deceleration per axis (base_controller.yaml, 2.5 m/s^2) from the cruise, (0.19, 0.38) m/s:
0.15 s and 32 mm. The kill can come up to one frame (33 ms) after the last fix. The budget must fit the
issue's 100 mm and 0.5 s, and the measured stop must fit both.
"""
import errno
import math
import os
import signal
import struct
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist

from omni_system.run_record import RunRecord

from omni_system.sim_client import make_goal, yaw_of, move_base_client

START = (0.0, 1.2, 0.0)  # sim.launch's default start
GOAL = (0.4, 2.0, 0.0)
STEP = 0.02                 # the follower's control period
MAX_STOP = (0.5, 0.100)     # s, m: what the issue asks of a camera loss
# At rest: the drivers' PI loops hold the wheels within a few mm/s of zero for a while after
# a hard stop (the carpet's creep); below this the robot travels well under a millimetre.
REST_SPEED = 0.005          # m/s
MOTOR_LAG = 0.03            # s: the motor and driver behind the commanded ramp (sim_hard_floor)
EV_BUTTON, EV_AXIS, EV_INIT = 0x01, 0x02, 0x80


def record(value, ev_type, number):
    return struct.pack('<IhBB', int(time.monotonic() * 1000) & 0xffffffff, value, ev_type, number)


class CameraLossTest(unittest.TestCase):
    def test_camera_killed_mid_run(self):
        rospy.init_node('test_camera_loss')
        camera_timeout = rospy.get_param('/pose_fusion/camera_timeout')
        pose_timeout = rospy.get_param('/follower/pose_timeout')
        stop_decel = rospy.get_param('/control_loop/linear/stop_deceleration')
        # Cruise on the seed line: y (0.8 m of it) at the trajectory's axis limit, x at half.
        vy = rospy.get_param('/follower/trajectory/linear/max_velocity')
        cruise = (0.5 * vy, vy)
        brake_time = max(cruise) / stop_decel
        brake_distance = math.hypot(*(v * v / (2.0 * stop_decel) for v in cruise))
        fifo = rospy.get_param('/joy_node/dev')
        if os.path.lexists(fifo):
            os.unlink(fifo)
        os.mkfifo(fifo)
        rec = RunRecord(START, GOAL)
        tf_buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(tf_buffer)
        cmds = []
        rospy.Subscriber('/cmd_vel', Twist, lambda m: cmds.append((rospy.get_time(), m.linear.x, m.linear.y)))

        # The seed goal through the /move_base action, once the fused pose is there: the test
        # may start seconds after the simulation (a loaded machine), the run must not.
        self.wait_for(lambda: rec.fused, 60.0, 'no fused pose (/omni_control/pose)')
        if rospy.get_param('~path', False):
            # The same line as a path through the follow_path action: its midpoint, then the goal.
            import actionlib
            from nav_msgs.msg import Path
            from omni_msgs.msg import FollowPathAction, FollowPathGoal
            action = actionlib.SimpleActionClient('/omni_control/follow_path', FollowPathAction)
            self.assertTrue(action.wait_for_server(rospy.Duration(30)), 'no /omni_control/follow_path action server')
            path = Path()
            path.header.frame_id = 'world'
            mid = make_goal((START[0] + GOAL[0]) / 2, (START[1] + GOAL[1]) / 2).target_pose
            path.poses = [mid, make_goal(*GOAL).target_pose]
            action.send_goal(FollowPathGoal(path=path))
        else:
            action = move_base_client()
            action.send_goal(make_goal(*GOAL))

        # 1. Mid-run: 1.2 s into the trajectory (it cruises from 0.5 s to 2.1 s).
        window = self.wait_for(rec.trajectory_window, 30.0, 'the seed goal never started')
        self.wait_for(lambda: rospy.get_time() >= window[0] + 1.2, 30.0, 'simulated time stopped')
        before = rec.latest_truth()
        self.assertGreater(before[4], 0.35, 'not cruising when the camera is killed: truth %s at %.3f s, window %s, phase %s' % (
            before, rospy.get_time(), window, rec.phase(rospy.get_time())))
        pid = xmlrpc.client.ServerProxy(rosnode.get_api_uri(rosgraph.Master('/test_camera_loss'),
                                                            '/camera_manager')).getPid('/test_camera_loss')[2]
        os.kill(pid, signal.SIGKILL)
        t_seen = rospy.get_time()
        self.wait_for(lambda: rospy.get_time() > t_seen + 0.5, 30.0, 'simulated time stopped after the kill')
        with rec.lock:
            last_fix = max(f[0] for f in rec.fixes)
            # The kill's simulated time: our clock when it was sent (this process may lag the
            # simulator a little), but not before the last frame the camera delivered.
            t_kill = max(t_seen, last_fix)
            at_kill = next(s for s in rec.truth if s[0] >= t_kill)
        print('camera_manager (pid %d) killed at %.3f s, robot at (%.3f, %.3f) at %.0f mm/s' % (
            pid, t_kill, at_kill[1], at_kill[2], at_kill[4] * 1e3), flush=True)

        # 2. At rest. The simulator drops the dead camera as soon as its process's /clock link
        # closes (test_lockstep_client_killed); simulated time goes on.
        def rest():
            with rec.lock:
                after = [s for s in rec.truth if s[0] > t_kill]
            if not after or after[-1][0] < t_kill + 1.0:
                return None
            moving = [s for s in after if s[4] > REST_SPEED]
            return (moving[-1] if moving else after[0]), after[-1]
        last_moving, settled = self.wait_for(rest, 60.0, 'no ground truth 1 s after the kill')
        stop_time = last_moving[0] - t_kill
        # What is left below REST_SPEED is the drivers settling, not travel.
        creep = math.hypot(settled[1] - last_moving[1], settled[2] - last_moving[2])
        self.assertLess(creep, 0.001, 'still creeping %.1f mm after coming to rest' % (creep * 1e3))
        with rec.lock:
            trace = [(round((s[0] - t_kill) * 1e3), round(s[4] * 1e3, 1)) for s in rec.truth
                     if t_kill <= s[0] <= t_kill + stop_time + 0.02]
        print('speed after the kill (ms, mm/s): %s' % trace[::5], flush=True)
        stop_distance = math.hypot(settled[1] - at_kill[1], settled[2] - at_kill[2])
        # The budget: detection (from the last fix, which is at most one frame before the kill),
        # then braking.
        detect = camera_timeout + pose_timeout + STEP
        budget_time = detect + brake_time + MOTOR_LAG
        budget_distance = 0.40 * detect + brake_distance + 0.40 * MOTOR_LAG
        print('stopped %.3f s after the kill (last fix %.3f s before it), %.1f mm from the kill point; '
              'budget %.3f s, %.1f mm (camera_timeout %.3f s, pose_timeout %.3f s, stop_deceleration %.1f m/s^2)' % (
                  stop_time, t_kill - last_fix, stop_distance * 1e3, budget_time, budget_distance * 1e3,
                  camera_timeout, pose_timeout, stop_decel), flush=True)
        # The configuration itself must keep the promise, not only this run.
        self.assertLessEqual(budget_time, MAX_STOP[0], 'the configured timeouts and braking cannot stop in time')
        self.assertLessEqual(budget_distance, MAX_STOP[1], 'the configured timeouts and braking cannot stop in 100 mm')
        self.assertLessEqual(stop_time, budget_time)
        self.assertLessEqual(stop_distance, budget_distance)

        # 3. world -> odom keeps its last correction; the control side is alive.
        t1 = tf_buffer.lookup_transform('world', 'odom', rospy.Time(0), rospy.Duration(5.0))
        rospy.sleep(0.5)
        t2 = tf_buffer.lookup_transform('world', 'odom', rospy.Time(0), rospy.Duration(5.0))
        # A loaded machine (a sanitizer build) may deliver the newer transforms to this process
        # late: wait for them by wall time rather than judge one sample.
        deadline = time.monotonic() + 10.0
        while t2.header.stamp <= t1.header.stamp and time.monotonic() < deadline:
            time.sleep(0.05)
            t2 = tf_buffer.lookup_transform('world', 'odom', rospy.Time(0), rospy.Duration(5.0))
        self.assertGreater(t2.header.stamp.to_sec(), t1.header.stamp.to_sec(), 'world -> odom is not published')
        self.assertGreater(t1.header.stamp.to_sec(), last_fix + 0.5)
        for a, b in ((t1.transform.translation.x, t2.transform.translation.x),
                     (t1.transform.translation.y, t2.transform.translation.y),
                     (yaw_of(t1.transform.rotation), yaw_of(t2.transform.rotation))):
            self.assertEqual(a, b)
        self.assertAlmostEqual(t2.transform.translation.y, 1.2, delta=0.01)  # the start's correction
        alive = rosnode.rosnode_ping_all()[0]
        for node in ('/control_loop', '/control_manager', '/pose_fusion', '/follower', '/teleop', '/joy_node'):
            self.assertIn(node, alive)
        self.assertNotIn('/camera_manager', alive)
        # The follower holds the goal for lost_timeout (2 s), then aborts it.
        self.assertTrue(action.wait_for_result(rospy.Duration(10.0)), 'the goal did not end after the camera loss')
        self.assertEqual(action.get_state(), GoalStatus.ABORTED, action.get_goal_status_text())
        self.assertIn('pose lost', action.get_goal_status_text())

        # 4. The joystick: hold the enable button, stick full forward, for 1.5 s.
        writer = self.open_fifo(fifo)
        init = b''.join(record(0, EV_AXIS | EV_INIT, i) for i in range(8)) + \
            b''.join(record(0, EV_BUTTON | EV_INIT, i) for i in range(12))
        os.write(writer, init)
        rospy.sleep(0.3)
        start = rec.latest_truth()
        t_press = rospy.get_time()
        os.write(writer, record(1, EV_BUTTON, 0) + record(-32767, EV_AXIS, 1))
        rospy.sleep(1.5)
        os.write(writer, record(0, EV_AXIS, 1) + record(0, EV_BUTTON, 0))
        rospy.sleep(1.0)
        end = rec.latest_truth()
        os.close(writer)
        os.unlink(fifo)
        moved = end[1] - start[1], end[2] - start[2]
        teleop = [c for c in cmds if c[0] > t_press]
        print('joystick: robot moved (%.1f, %.1f) mm in world; %d /cmd_vel commands, peak vx %.2f m/s' % (
            moved[0] * 1e3, moved[1] * 1e3, len(teleop), max(c[1] for c in teleop) if teleop else 0.0), flush=True)
        # Forward is +x of the robot, which faces world +x (yaw 0). 0.3 m/s (teleop.yaml) for
        # ~1.5 s, less the 0.375 s ramp: ~0.39 m; at least a third of it, and straight.
        self.assertGreater(moved[0], 0.15)
        self.assertLess(abs(moved[1]), 0.05)
        self.assertLess(end[4], 0.002, 'still moving after the release')

    def open_fifo(self, fifo, timeout=20.0):
        wall_end = time.monotonic() + timeout
        while True:
            try:
                return os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
            except OSError as e:  # ENXIO: joy_node has not opened it for reading yet
                if e.errno != errno.ENXIO or time.monotonic() > wall_end:
                    raise
                time.sleep(0.05)

    def wait_for(self, condition, timeout, what):
        wall_end = time.monotonic() + timeout
        while not rospy.is_shutdown():
            value = condition()
            if value:
                return value
            if time.monotonic() > wall_end:
                break
            time.sleep(0.01)
        self.fail(what)


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_camera_loss', CameraLossTest)
