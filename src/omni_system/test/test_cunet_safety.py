#!/usr/bin/env python3
"""The real robot's safety paths: robot.launch vision:=false against driver_sim.launch, each a
roslaunch of its own on free ports with a key made for the run (cunet_harness). What is judged
is what the simulated motors really do: /driver_sim/joint_states, their true wheel speeds.

- stalled clock: a stale /use_sim_time true on the master with /clock stopped is reset by
  robot.launch; after /cmd_vel stops, every wheel is at rest within 0.5 s of wall time;
- a control loop on real hardware started under simulated time refuses, naming /use_sim_time;
  one bound beyond loopback without cunet/udp/allow_network refuses, naming both parameters;
- one deaf driver (it stops hearing the PC) while driving: every wheel at rest within 0.2 s and
  ERROR on /diagnostics;
- replay: the PC's frames captured while driving and replayed, after the control loop is
  killed, from the address and port the drivers take for the PC's: no wheel turns;
- shutdown: after SIGINT, SIGTERM or `rosnode kill` of the control loop, each driver's last
  accepted command is zero, and it came before the PC went silent.
"""
import os
import signal
import subprocess
import threading
import time
import unittest

import rosnode
import roslib.packages
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from omni_msgs.srv import SetDriverFault
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from omni_system.cunet_harness import CunetBench, TwistRepeater, UdpTap, free_udp_port, node_pid, wait_for
HW_STATUS = 'control_loop: hardware'
COMMAND = (0.2, 0.1, 0.5)  # m/s, m/s, rad/s: every wheel turns, none near zero
# A wheel at rest: under 5 mm/s at the 0.05 m rim. Braked from 5.5 rad/s, a driver is under
# 0.2 rad/s within 40 ms; its PI loop then takes ~0.1 s more to settle the rest.
AT_REST = 0.1  # rad/s
TURNING = 0.3   # rad/s: COMMAND turns the slowest wheel at 0.5 rad/s


class CunetSafetyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_cunet_safety')
        cls.robot_launch = rospy.get_param('~robot_launch')
        cls.driver_sim_launch = rospy.get_param('~driver_sim_launch')
        cls.lock = threading.Lock()
        cls.truth = []  # (wall time, [speeds]) from the simulated motors
        cls.hw = []     # (wall time, level, message)
        cls.driver_diag = {}  # station name -> (wall time, {key: value})
        cls.twist = TwistRepeater()
        rospy.Subscriber('/driver_sim/joint_states', JointState, cls.on_truth, queue_size=200)
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diag, queue_size=200)

    def setUp(self):
        self.bench = None
        self.twist.command = None

    def tearDown(self):
        self.twist.command = None
        if self.bench is not None:
            self.bench.close()

    # ---- inputs and records ----

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth.append((time.monotonic(), list(msg.velocity)))

    @classmethod
    def on_diag(cls, msg):
        now = time.monotonic()
        with cls.lock:
            for s in msg.status:
                if s.name == HW_STATUS:
                    cls.hw.append((now, s.level, s.message))
                elif s.name.startswith('driver_sim: ') and 'wheel_' in s.name:
                    cls.driver_diag[s.name] = (now, dict((kv.key, kv.value) for kv in s.values))

    def wait_for(self, predicate, timeout, what):
        t = wait_for(predicate, timeout)
        if t is not None:
            return t
        tail = ''
        if self.bench is not None:
            for side in (self.bench.robot, self.bench.drivers):
                if side is not None:
                    tail += '\n--- %s ---\n%s' % (side.log.name, side.tail(1500))
        self.fail('timed out after %.1f s waiting for %s; last hardware status: %s%s' %
                  (timeout, what, self.hw[-1] if self.hw else None, tail))

    def hw_since(self, t0, level):
        with self.lock:
            return [h for h in self.hw if h[0] >= t0 and h[1] == level]

    def truth_since(self, t0, t1=None):
        with self.lock:
            return [(t, v) for (t, v) in self.truth if t >= t0 and (t1 is None or t <= t1)]

    def all_turning(self):
        with self.lock:
            last = self.truth[-1][1] if self.truth else None
        return last is not None and all(abs(v) > TURNING for v in last)

    def all_at_rest(self):
        with self.lock:
            last = self.truth[-1][1] if self.truth else None
        return last is not None and all(abs(v) < AT_REST for v in last)

    # ---- the two sides ----

    def start(self, **robot_args):
        self.bench = CunetBench(self.robot_launch, self.driver_sim_launch)
        self.bench.start_drivers()
        self.bench.start_robot(**robot_args)
        self.wait_until_ok()

    def wait_until_ok(self):
        t0 = time.monotonic()
        self.wait_for(lambda: self.hw_since(t0, DiagnosticStatus.OK), 30.0,
                      'the hardware to report OK (drivers on the bus)')

    def drive(self):
        self.twist.command = COMMAND
        self.wait_for(self.all_turning, 5.0, 'every wheel to turn')
        time.sleep(0.3)

    def control_loop_pid(self):
        pid = None
        end = time.monotonic() + 10
        while pid is None and time.monotonic() < end:
            pid = node_pid('/test_cunet_safety', '/control_loop')
            time.sleep(0.1)
        self.assertIsNotNone(pid, 'the control loop registered')
        return pid

    # ---- the cases ----

    def test_stalled_clock_is_reset_and_the_timeout_fires_on_wall_time(self):
        # A master left with simulated time, and a /clock that stands still.
        rospy.set_param('/use_sim_time', True)
        clock_pub = rospy.Publisher('/clock', Clock, queue_size=1, latch=True)
        clock_pub.publish(Clock(clock=rospy.Time(1234, 0)))
        try:
            self.start()
            self.assertFalse(rospy.get_param('/use_sim_time'), 'robot.launch resets /use_sim_time')
            self.drive()
            self.twist.command = None
            # Counted from the last /cmd_vel sent: the 0.25 s timeout, then the stop brakes at
            # 2.5 m/s^2 and 9 rad/s^2 (under 0.1 s from this command), the drivers follow within
            # ~30 ms, and the true speeds come at 50 Hz (up to 20 ms late).
            t_rest = self.wait_for(self.all_at_rest, 1.0, 'every wheel at rest after /cmd_vel stopped')
            t_stop = self.twist.last_sent
            rospy.loginfo('at rest %.3f s after the last command', t_rest - t_stop)
            self.assertLess(t_rest - t_stop, 0.5)
        finally:
            clock_pub.unregister()

    def run_control_loop_by_hand(self, **params):
        """Starts a control loop on `cunet` hardware outside any launch file, with a good key and
        free ports plus `params` (relative to its private namespace); returns its exit code and
        output once it has ended."""
        bench = self.bench = CunetBench(self.robot_launch, self.driver_sim_launch)
        exe = roslib.packages.find_node('omni_control', 'control_loop_node')[0]
        cunet_yaml = os.path.join(roslib.packages.get_pkg_dir('omni_hw'), 'config', 'cunet.yaml')
        urdf = os.path.join(roslib.packages.get_pkg_dir('omni_description'), 'urdf', 'omni.urdf')
        with open(urdf) as f:
            rospy.set_param('/robot_description', f.read())
        ns = '/control_loop_by_hand'
        if rospy.has_param(ns):
            rospy.delete_param(ns)
        subprocess.run(['rosparam', 'load', cunet_yaml, ns], check=True)
        rospy.set_param(ns + '/hardware', 'cunet')
        rospy.set_param(ns + '/cunet/key_file', bench.key)
        rospy.set_param(ns + '/cunet/udp/pc_port', free_udp_port())
        rospy.set_param(ns + '/cunet/udp/drivers_port', free_udp_port())
        for name, value in params.items():
            rospy.set_param(ns + '/' + name, value)
        proc = subprocess.run([exe, '__name:=control_loop_by_hand'], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, timeout=30, text=True)
        return proc.returncode, proc.stdout

    def test_control_loop_on_real_hardware_refuses_simulated_time(self):
        rospy.set_param('/use_sim_time', True)
        try:
            code, out = self.run_control_loop_by_hand()
            self.assertNotEqual(code, 0, out)
            self.assertIn('/use_sim_time', out)
            self.assertIn('not started', out)
        finally:
            rospy.set_param('/use_sim_time', False)

    def test_control_loop_refuses_a_network_bind_not_allowed(self):
        # Any address but loopback exposes the bus port beyond this host: it must be asked for.
        code, out = self.run_control_loop_by_hand(**{'cunet/udp/bind_address': '0.0.0.0'})
        self.assertNotEqual(code, 0, out)
        self.assertIn('cunet/udp/allow_network', out)
        self.assertIn('bind_address', out)
        self.assertIn('not started', out)

    def test_one_deaf_driver_stops_every_wheel(self):
        self.start()
        set_fault = rospy.ServiceProxy('/driver_sim/set_fault', SetDriverFault)
        set_fault.wait_for_service(10.0)
        self.drive()
        t_fault = time.monotonic()
        self.assertTrue(set_fault(joint='wheel_1_joint', deaf=True, drop_fraction=-1.0,
                                  corrupt_fraction=-1.0).success)
        t_rest = self.wait_for(self.all_at_rest, 1.0, 'every wheel at rest after one driver went deaf')
        t_err = self.wait_for(lambda: self.hw_since(t_fault, DiagnosticStatus.ERROR), 1.0,
                              'ERROR on /diagnostics')
        message = self.hw_since(t_fault, DiagnosticStatus.ERROR)[0][2]
        rospy.loginfo('deaf driver: at rest after %.3f s, ERROR after %.3f s: %s',
                      t_rest - t_fault, t_err - t_fault, message)
        self.assertLess(t_rest - t_fault, 0.2)
        self.assertIn('wheel_1_joint', message)
        # The three healthy wheels stay stopped while the command goes on.
        time.sleep(0.5)
        for t, speeds in self.truth_since(t_rest + 0.05):
            for i, v in enumerate(speeds):
                self.assertLess(abs(v), AT_REST, 'wheel %d turns %.3f rad/s with a deaf driver' % (i, v))

    def test_replayed_pc_frames_turn_no_wheel(self):
        bench = self.bench = CunetBench(self.robot_launch, self.driver_sim_launch)
        pc_port, drivers_port = free_udp_port(), free_udp_port()
        tap = UdpTap(pc_port, drivers_port)
        try:
            bench.start_drivers(pc_port=tap.drivers_side_port, drivers_port=drivers_port)
            bench.start_robot(pc_port=pc_port, drivers_port=tap.pc_side_port)
            self.wait_until_ok()
            t_drive = time.monotonic()
            self.drive()
            time.sleep(1.0)
            frames = [d for (t, d) in tap.captured if t >= t_drive]
            self.assertGreater(len(frames), 300, 'frames captured while driving')
            tap.capturing = False
            pid = self.control_loop_pid()
            self.twist.command = None
            t_kill = time.monotonic()
            os.kill(pid, signal.SIGKILL)
            # Replayed at once (inside the drivers' 50 ms watchdog: the counters refuse them)
            # and on (after the drivers renewed their nonces: the tags refuse them).
            tap.replay(frames[:1500])
            t_end = time.monotonic()
            # The wheels were driving when the PC died: the drivers' watchdog brakes them
            # (50 ms, then ~50 ms of braking). From 0.3 s on nothing may turn.
            late = self.truth_since(t_kill + 0.3, t_end)
            self.assertGreater(len(late), 50, 'true wheel speeds during the replay')
            for t, speeds in late:
                for i, v in enumerate(speeds):
                    self.assertLess(abs(v), AT_REST, 'wheel %d turns %.3f rad/s %.2f s into the replay' %
                                    (i, v, t - t_kill))
            # The replay reached the drivers, and they refused it.
            def reports_after_replay():
                with self.lock:
                    d = dict((k, v) for k, (t, v) in self.driver_diag.items() if t > t_end)
                return d if len(d) == 4 else None
            self.wait_for(reports_after_replay, 5.0, 'the drivers to report after the replay')
            refused = 0
            for name, values in sorted(reports_after_replay().items()):
                rospy.loginfo('%s after the replay: refused %s (bad tag), %s (replayed)', name,
                              values.get('commands refused: bad tag'), values.get('commands refused: replayed'))
                refused += int(values.get('commands refused: bad tag', 0)) + int(values.get('commands refused: replayed', 0))
            self.assertGreater(refused, 1000, 'the drivers refused the replayed frames')
        finally:
            tap.close()

    def shutdown_case(self, how):
        self.bench.start_robot()
        self.wait_until_ok()
        self.drive()
        pid = self.control_loop_pid()
        if how == 'rosnode kill':
            rosnode.kill_nodes(['/control_loop'])
        else:
            os.kill(pid, {'SIGINT': signal.SIGINT, 'SIGTERM': signal.SIGTERM}[how])
        self.twist.command = None
        t_signal = time.monotonic()
        # The PC is silent once its process is gone; the drivers' watchdog trips 50 ms later.
        self.wait_for(lambda: not os.path.exists('/proc/%d' % pid), 10.0, 'the control loop to exit')
        t_exit = time.monotonic()
        # The driver simulator reports at 1 Hz: wait for a report of every station made after
        # the PC went silent (its heartbeat stale).
        def silent_reports():
            with self.lock:
                d = dict((k, v) for k, (t, v) in self.driver_diag.items() if t > t_exit + 0.1)
            return d if len(d) == 4 and all(v.get('PC heartbeat') == 'stale' for v in d.values()) else None
        self.wait_for(silent_reports, 5.0, 'every driver to report the PC silent')
        diag = silent_reports()
        for name in sorted(diag):
            values = diag[name]
            rospy.loginfo('%s after %s: %s', name, how, values)
            # The last command a driver accepted is the last before the PC went silent.
            self.assertEqual(float(values['last accepted command (rad/s)']), 0.0,
                             '%s: last accepted command after %s' % (name, how))
        self.assertTrue(self.all_at_rest())
        self.bench.robot.stop()
        rospy.loginfo('%s: checked %.2f s after the signal', how, time.monotonic() - t_signal)

    def test_shutdown_commands_zero(self):
        self.bench = CunetBench(self.robot_launch, self.driver_sim_launch)
        self.bench.start_drivers()
        for how in ('SIGINT', 'SIGTERM', 'rosnode kill'):
            self.shutdown_case(how)


if __name__ == '__main__':
    rostest.rosrun('omni_control', 'test_cunet_safety', CunetSafetyTest)
