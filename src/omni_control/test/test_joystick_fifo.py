#!/usr/bin/env python3
"""rostest: joy_node on a FIFO of js_event records -> /joy -> teleop -> the base on loop-back.

The test plays the joystick: it writes Linux `struct js_event` records (u32 ms, s16 value,
u8 type, u8 number) into the FIFO that joy_node reads, as the kernel would from /dev/input/js*.
Expected values are worked out here from the joy node's conventions and teleop.yaml, and the
stop times from base_controller.yaml: 0.8 m/s^2 up, 2.5 m/s^2 for a stop, 0.25 s cmd_vel timeout.
"""
import errno
import math
import os
import struct
import subprocess
import threading
import time
import unittest

import rosgraph
import roslib.packages
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy

EV_BUTTON, EV_AXIS, EV_INIT = 0x01, 0x02, 0x80
N_AXES, N_BUTTONS = 8, 12
DEADZONE = 0.05                # teleop.launch
SCALE_LINEAR = 0.3             # teleop.yaml, x and y
ACCEL, DECEL = 0.8, 2.5        # base_controller.yaml, per linear axis: speeding up, stopping
JOY_TIMEOUT = 0.5              # teleop.yaml
AUTOREPEAT = 20.0              # teleop.launch


def joy_axis(raw):
    """The joy node's mapping: deadzone, rescaled to reach +-1, sign flipped."""
    dead = 32767.0 * DEADZONE
    v = raw - dead if raw > dead else raw + dead if raw < -dead else 0.0
    return max(-1.0, min(1.0, -v / (32767.0 - dead)))


def record(value, ev_type, number):
    return struct.pack('<IhBB', int(time.monotonic() * 1000) & 0xffffffff, value, ev_type, number)


def init_burst(buttons=()):
    """What the kernel sends on open: every axis and button with the init flag."""
    # Axis 2 reads -20000 at open: the joy node does not trust initial axis values (0 on /joy).
    data = b''.join(record(-20000 if i == 2 else 0, EV_AXIS | EV_INIT, i) for i in range(N_AXES))
    return data + b''.join(record(1 if i in buttons else 0, EV_BUTTON | EV_INIT, i)
                           for i in range(N_BUTTONS))


class JoystickFifoTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_joystick_fifo')
        cls.fifo = rospy.get_param('/joy_node/dev')
        # A fresh FIFO; joy_node retries until it exists and moves to a replaced one.
        if os.path.lexists(cls.fifo):
            os.unlink(cls.fifo)
        os.mkfifo(cls.fifo)
        cls.writer = None
        cls.lock = threading.Lock()
        cls.joys, cls.cmds, cls.mux_cmds, cls.odoms, cls.diags = [], [], [], [], []
        rospy.Subscriber('/joy', Joy, cls.on(cls.joys))
        # Teleop's own output, and what the command mux (in the follower) makes of it.
        rospy.Subscriber('/teleop/cmd_vel', Twist, cls.on(cls.cmds))
        rospy.Subscriber('/cmd_vel', Twist, cls.on(cls.mux_cmds))
        rospy.Subscriber('/odom', Odometry, cls.on(cls.odoms))
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on(cls.diags))
        cls.wait_for(lambda: cls.odoms, 30.0, 'no /odom from the base')
        cls.wait_for(lambda: cls.cmd_publishers() > 0, 30.0,
                     'teleop never advertised /teleop/cmd_vel')

    @classmethod
    def tearDownClass(cls):
        cls.close_writer()
        if os.path.lexists(cls.fifo):
            os.unlink(cls.fifo)

    @classmethod
    def cmd_publishers(cls):
        master = rosgraph.Master('/test_joystick_fifo')
        pubs, _, _ = master.getSystemState()
        return sum(len(nodes) for topic, nodes in pubs if topic == '/teleop/cmd_vel')

    @classmethod
    def on(cls, store):
        def callback(msg):
            with cls.lock:
                store.append((rospy.get_time(), msg))
        return callback

    @classmethod
    def wait_for(cls, condition, timeout, what):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            with cls.lock:
                if condition():
                    return
            time.sleep(0.01)
        raise AssertionError(what)

    @classmethod
    def open_writer(cls, timeout=10.0):
        """Opens the FIFO for writing once joy_node reads it; returns the wait (s)."""
        start = time.monotonic()
        while True:
            try:
                cls.writer = os.open(cls.fifo, os.O_WRONLY | os.O_NONBLOCK)
                return time.monotonic() - start
            except OSError as e:
                if e.errno != errno.ENXIO or time.monotonic() - start > timeout:
                    raise
            time.sleep(0.01)

    @classmethod
    def close_writer(cls):
        if cls.writer is not None:
            os.close(cls.writer)
            cls.writer = None

    def write(self, data):
        now = rospy.get_time()
        self.assertEqual(os.write(self.writer, data), len(data))
        return now

    def since(self, store, t):
        with self.lock:
            return [(r, m) for r, m in store if r >= t]

    def latest_odom(self):
        with self.lock:
            return self.odoms[-1][1]

    def status(self, suffix, after=0.0):
        """The /diagnostics statuses named '<node>: <suffix>' received after `after`."""
        with self.lock:
            return [(r, s) for r, a in self.diags if r >= after for s in a.status
                    if s.name.endswith(': ' + suffix)]

    def test_1_connect_initial_state_and_autorepeat(self):
        wait = self.open_writer()
        rospy.loginfo('joy_node had the FIFO open for reading after %.2f s', wait)
        t0 = self.write(init_burst())
        self.wait_for(lambda: any(r >= t0 for r, _ in self.joys), 5.0, 'no /joy after the init burst')
        _, joy = self.since(self.joys, t0)[0]
        self.assertEqual(len(joy.axes), N_AXES)
        self.assertEqual(len(joy.buttons), N_BUTTONS)
        self.assertEqual(list(joy.axes), [0.0] * N_AXES)  # initial axis values not trusted
        self.assertEqual(list(joy.buttons), [0] * N_BUTTONS)
        self.assertEqual(joy.header.frame_id, self.fifo)  # as the joy node: the device path
        # Stamped with ROS time when published (here ROS time is wall time).
        self.assertLess(abs(joy.header.stamp.to_sec() - t0), 0.2)
        # Held still, the state is repeated at autorepeat_rate (20 Hz): 20 in 1 s, +-2 for
        # where the window cuts the sequence and scheduling jitter.
        rospy.sleep(0.2)
        t1 = rospy.get_time()
        rospy.sleep(1.0)
        repeats = [r for r, _ in self.since(self.joys, t1) if r < t1 + 1.0]
        self.assertGreaterEqual(len(repeats), AUTOREPEAT - 2)
        self.assertLessEqual(len(repeats), AUTOREPEAT + 2)
        # Released pad: teleop sends nothing at all (no zero is owed before anything moved).
        self.assertEqual(self.since(self.cmds, 0.0), [])

    def test_2_drive_with_enable_button(self):
        odom0 = self.latest_odom()
        raw_x, raw_y = -32767, 16384  # stick full up (axis 1), half right (axis 0)
        vx, vy = SCALE_LINEAR * joy_axis(raw_x), SCALE_LINEAR * joy_axis(raw_y)
        self.assertAlmostEqual(vx, 0.3, places=12)  # raw -32767 on axis 1 -> +1.0
        # Two axis events in one write land inside one 1 ms coalesce window: one message.
        t_axes = self.write(record(raw_y, EV_AXIS, 0) + record(raw_x, EV_AXIS, 1))
        self.wait_for(lambda: any(r >= t_axes and abs(m.axes[1] - 1.0) < 1e-6 for r, m in self.joys),
                      2.0, '/joy never showed the stick')
        for _, m in self.since(self.joys, t_axes):
            self.assertEqual(m.axes[0] != 0.0, m.axes[1] != 0.0, 'axis events were not coalesced')
        self.assertEqual(self.since(self.cmds, 0.0), [], 'teleop drove without the enable button')

        t_press = self.write(record(1, EV_BUTTON, 0))
        self.wait_for(lambda: any(r >= t_press for r, _ in self.cmds), 2.0, 'no command after the press')
        _, joy = [(r, m) for r, m in self.since(self.joys, t_press) if m.buttons[0] == 1][0]
        self.assertAlmostEqual(joy.axes[1], 1.0, delta=1e-6)
        self.assertAlmostEqual(joy.axes[0], joy_axis(raw_y), delta=1e-6)  # float32 on the wire
        self.assertAlmostEqual(joy.axes[0], -14745.65 / 31128.65, delta=1e-6)  # -0.4737
        _, cmd = self.since(self.cmds, t_press)[-1]
        self.assertAlmostEqual(cmd.linear.x, vx, delta=1e-6)
        self.assertAlmostEqual(cmd.linear.y, vy, delta=1e-6)
        self.assertEqual(cmd.angular.z, 0.0)

        # The base ramps each axis at 0.8 m/s^2: vx = 0.3 needs 0.375 s, vy 0.18 s. It cannot be
        # there sooner; it should be there by 0.375 s plus 0.15 s of transport and 50 Hz odom.
        def at_speed():
            t = self.odoms[-1][1].twist.twist.linear
            return abs(t.x - vx) < 1e-3 and abs(t.y - vy) < 1e-3
        self.wait_for(at_speed, 2.0, 'odom never reached the commanded speed')
        t_reach = rospy.get_time() - t_press
        rospy.loginfo('odom at %.3f, %.3f m/s %.3f s after the press', vx, vy, t_reach)
        self.assertGreater(t_reach, 0.99 * vx / ACCEL - 0.02)  # 20 ms: one odom period
        self.assertLess(t_reach, vx / ACCEL + 0.15)
        rospy.sleep(1.0)
        odom1 = self.latest_odom()
        # Still at speed, not turning, and displaced along the commanded direction (within
        # 0.05 rad: the x ramp outlasts the y ramp by 0.2 s, which bends the first 5 cm).
        self.assertAlmostEqual(odom1.twist.twist.linear.x, vx, delta=1e-3)
        self.assertAlmostEqual(odom1.twist.twist.linear.y, vy, delta=1e-3)
        self.assertAlmostEqual(odom1.twist.twist.angular.z, 0.0, delta=1e-9)
        dx = odom1.pose.pose.position.x - odom0.pose.pose.position.x
        dy = odom1.pose.pose.position.y - odom0.pose.pose.position.y
        self.assertGreater(math.hypot(dx, dy), 0.3)
        self.assertAlmostEqual(math.atan2(dy, dx), math.atan2(vy, vx), delta=0.05)
        with self.lock:
            commands = [r for r, _ in self.cmds if r >= t_press + 0.5]
        # A command per /joy message: 20 Hz from autorepeat (stick and button held still).
        self.assertGreater(len(commands), 15)

    def test_3_release_sends_one_zero_and_stops(self):
        t_release = self.write(record(0, EV_BUTTON, 0))
        rospy.sleep(1.0)
        after = [m for _, m in self.since(self.cmds, t_release)]
        zeros = [i for i, m in enumerate(after) if m.linear.x == 0.0 and m.linear.y == 0.0
                 and m.angular.z == 0.0]
        # At most one command already in flight at the write, then exactly one zero, then silence.
        self.assertEqual(len(zeros), 1, [(m.linear.x, m.linear.y) for m in after])
        self.assertEqual(zeros[0], len(after) - 1)
        self.assertLessEqual(len(after), 2)
        # A release is a stop: braking at 2.5 m/s^2 from 0.3 m/s takes 0.12 s, the longer axis; +0.15 s margin for
        # transport and the 50 Hz odom.
        with self.lock:
            stopped = [r for r, m in self.odoms if r >= t_release and m.twist.twist.linear.x == 0.0
                       and m.twist.twist.linear.y == 0.0]
        self.assertTrue(stopped, 'the base did not stop after the release')
        t_stop = stopped[0] - t_release
        rospy.loginfo('released: robot stopped %.3f s after the release', t_stop)
        self.assertGreater(t_stop, 0.99 * 0.3 / DECEL - 0.02)
        self.assertLess(t_stop, 0.3 / DECEL + 0.15)
        teleop = self.status('teleop', t_release)
        self.assertTrue(teleop)
        self.assertEqual(teleop[-1][1].message, 'released')
        # Through the mux: teleop's zero passes at once; after teleop's 0.5 s of precedence
        # the mux adds its own single zero; nothing else.
        muxed = [m for _, m in self.since(self.mux_cmds, t_release)]
        self.assertTrue(muxed)
        self.assertLessEqual(len(muxed), 3)
        first_zero = next(i for i, m in enumerate(muxed) if m.linear.x == 0.0 and m.linear.y == 0.0)
        self.assertTrue(all(m.linear.x == 0.0 and m.linear.y == 0.0 for m in muxed[first_zero:]))

    def test_4_device_loss_stops_the_robot_and_silences_joy(self):
        t_press = self.write(record(1, EV_BUTTON, 0))  # the stick is still deflected
        self.wait_for(lambda: any(r >= t_press and m.twist.twist.linear.x > 0.29 for r, m in self.odoms),
                      3.0, 'not driving again')
        rospy.sleep(0.3)
        t_close = rospy.get_time()
        self.close_writer()  # the "joystick" vanishes: EOF on joy_node's side
        rospy.sleep(1.5)

        # Nothing is published on /joy while the device is lost (one message may have been in
        # flight at the close: anything stamped after it is a failure).
        late = [m for _, m in self.since(self.joys, t_close) if m.header.stamp.to_sec() > t_close + 0.005]
        self.assertEqual(late, [], 'joy_node published while the device was lost')
        # joy_node reports the loss at once, not on the 1 Hz tick.
        lost = [(r, s) for r, s in self.status('joystick', t_close) if s.level == DiagnosticStatus.ERROR]
        self.assertTrue(lost, 'no ERROR on /diagnostics for the lost joystick')
        self.assertEqual(lost[0][1].message, 'joystick lost: ' + self.fifo)
        rospy.loginfo('joystick lost reported %.3f s after the close', lost[0][0] - t_close)
        self.assertLess(lost[0][0] - t_close, 0.2)

        # Teleop's joy_timeout: one zero 0.5 s after the last /joy (up to 1/20 s before the
        # close), checked at 20 Hz; then silence.
        after = [(r, m) for r, m in self.since(self.cmds, t_close)]
        zeros = [(r, m) for r, m in after if m.linear.x == 0.0 and m.linear.y == 0.0]
        self.assertEqual(len(zeros), 1)
        self.assertEqual(zeros[0][0], after[-1][0], 'a command after the zero')
        t_zero = zeros[0][0] - t_close
        rospy.loginfo('device lost: teleop zero %.3f s after the close', t_zero)
        self.assertGreater(t_zero, JOY_TIMEOUT - 1.0 / AUTOREPEAT - 0.02)
        self.assertLess(t_zero, JOY_TIMEOUT + 0.05 + 0.1)
        # The robot stops within joy_timeout + braking (0.12 s) + 0.15 s margin; the base's own
        # 0.25 s cmd_vel timeout usually stops it sooner.
        with self.lock:
            stopped = [r for r, m in self.odoms if r >= t_close and m.twist.twist.linear.x == 0.0
                       and m.twist.twist.linear.y == 0.0]
        self.assertTrue(stopped, 'the base did not stop after the joystick was lost')
        t_stop = stopped[0] - t_close
        rospy.loginfo('device lost: robot stopped %.3f s after the writer closed', t_stop)
        self.assertLess(t_stop, JOY_TIMEOUT + 0.3 / DECEL + 0.15)
        teleop = self.status('teleop', t_close)
        self.assertEqual(teleop[-1][1].message, 'timed out: joystick silent, robot stopped')

    def test_5_reconnect(self):
        t_open = rospy.get_time()
        wait = self.open_writer()
        rospy.loginfo('writer reopened: joy_node reading again after %.2f s', wait)
        # joy_node closed and retries every 0.5 s; the reopened FIFO counts as connected
        # only once records arrive.
        self.assertLess(wait, 0.5 + 0.1)
        t_burst = self.write(init_burst())
        self.wait_for(lambda: any(r >= t_burst for r, _ in self.joys), 2.0, 'no /joy after reconnecting')
        rospy.sleep(0.5)
        msgs = self.since(self.joys, t_burst)
        # A fresh state, and autorepeat again at 20 Hz.
        self.assertEqual(list(msgs[-1][1].buttons), [0] * N_BUTTONS)
        self.assertEqual(list(msgs[-1][1].axes), [0.0] * N_AXES)
        self.assertGreaterEqual(len(msgs), 8)
        ok = [s for _, s in self.status('joystick', t_open) if s.level == DiagnosticStatus.OK]
        self.assertTrue(ok)
        self.assertEqual(ok[-1].message, 'joystick open: ' + self.fifo)

    def test_6_bad_parameters_stop_the_nodes(self):
        def run(node, name, *args):
            exe = roslib.packages.find_node('omni_control', node)[0]
            p = subprocess.run([exe, '__name:=' + name] + list(args), capture_output=True,
                               text=True, timeout=30)
            return p.returncode, p.stdout + p.stderr
        code, out = run('joy_node', 'bad_deadzone', '_deadzone:=1.5')
        self.assertNotEqual(code, 0)
        self.assertIn("deadzone' is 1.5", out)
        self.assertIn('[0, 0.9]', out)
        code, out = run('joy_node', 'bad_repeat', '_autorepeat_rate:=100.0', '_coalesce_interval:=0.05')
        self.assertNotEqual(code, 0)
        self.assertIn('autorepeat_rate', out)
        self.assertIn('1/coalesce_interval', out)
        code, out = run('teleop_node', 'bad_button', '_enable_button:=-2')
        self.assertNotEqual(code, 0)
        self.assertIn("'enable_button' is -2", out)
        # roscpp parses only scalars on the command line: maps go on the server.
        rospy.set_param('/bad_axes/axis_linear', {'x': 1, 'q': 2})
        code, out = run('teleop_node', 'bad_axes')
        self.assertNotEqual(code, 0)
        self.assertIn("axis_linear' has the key 'q'", out)
        rospy.set_param('/bad_scale/scale_linear', {'x': 'fast', 'y': 0.3})
        code, out = run('teleop_node', 'bad_scale')
        self.assertNotEqual(code, 0)
        self.assertIn('scale_linear/x', out)


if __name__ == '__main__':
    rostest.rosrun('omni_control', 'joystick_fifo', JoystickFifoTest)
