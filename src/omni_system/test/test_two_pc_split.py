#!/usr/bin/env python3
"""rostest: the paper's two-PC split, with the camera PC's clock ahead by camera_clock_offset.

The .test runs the control PC (launch/sim.launch pc:=control, ROS_IP 127.0.0.1); this test
starts the vision PC (launch/sim.launch pc:=vision, ROS_HOSTNAME 127.0.0.2: see start_vision)
as a second roslaunch on the same master, while it holds simulated time, then checks:

- the split is real: every vision node's XML-RPC URI is on 127.0.0.2, every control node's on
  127.0.0.1, and the camera fixes reach the fusion from the vision side;
- every image stamp is its capture time (a multiple of 1/30 s) plus the offset;
- an offset within the fusion's max_future (50 ms) is accepted: the seed goal (0, 1.2) ->
  (0.40, 2.00) is reached through the camera, and the fused pose lags the truth by
  speed x offset while moving (see below);
- a larger offset makes every fix "from the future": no fresh pose, the goal is REJECTED, the
  robot does not move, and the fusion's diagnostics name the measured offset.

Tolerances, from the physics:
- At rest a clock offset costs nothing (odometry does not change over the offset), so the final
  bar is the camera run's: the follower stops within 2 mm of where the fused pose says, and the
  tracker's bias at (0.40, 2.00) is ~1-2.5 mm (clean 320x240 frames: 0.87 mm RMS, 2.5 mm max):
  5 mm and 1 deg against /sim/ground_truth.
- Moving, a fix stamped t + d (captured at t) is matched with odometry at t + d, so the
  correction is off by the odometry's travel over d: the fused pose lags the truth by v x d
  along the motion. At the seed line's cruise speed (0.36 m/s in y, 0.18 in x: 0.40 m/s)
  d = 20 ms gives 8.0 mm. The lag measured over the cruise must match v x d within 2.5 mm
  (the tracker's bias along the line, which the zero-offset run shows on its own).
- The follower keeps the fused pose on the line; the lag is along the line, so the truth's
  distance off the line stays at the camera run's (tracker error across the line + the
  follower's 2 mm on ground truth): 6 mm. Along the line the robot leads the plan by the lag
  when braking starts and carries it past the goal before the feedback brings it back: the
  overshoot is at most v x d plus the tracker's bias at the goal (the final bar, 5 mm).
- The fusion measures arrival - stamp = latency - offset (latency 0 here). A fix arrives at
  the simulated time of its capture or later: once it is published the camera lets the
  simulator run on to its next frame (33 ms), and the fusion, in another process, may take it
  in later still (measured: up to 35 ms). So the measured "ahead" is in [offset - 68 ms,
  offset] (two frames and a cycle), which tells 0.2 s from anything the fusion accepts.
"""
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest
from urllib.parse import urlparse

import rosgraph
import rospkg
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from omni_msgs.msg import SimSync

from omni_system.sim_client import SimClient, make_goal, pose_of, wait_while_active, move_base_client

START, GOAL = (0.0, 1.2), (0.40, 2.00)
FPS = 30.0
VISION_IP, CONTROL_IP = '127.0.0.2', '127.0.0.1'
VISION_NODES = ['/camera_manager', '/sim_camera', '/marker_tracker', '/camera_tf']
CONTROL_NODES = ['/control_loop', '/robot_state_publisher', '/world_to_map', '/control_manager', '/pose_fusion', '/follower',
                 '/teleop']
LINE = (GOAL[0] - START[0], GOAL[1] - START[1])
LENGTH = math.hypot(*LINE)
U = (LINE[0] / LENGTH, LINE[1] / LENGTH)
CRUISE = 0.38 * LENGTH / LINE[1]  # m/s along the line: y at the trajectory's 0.38 m/s (follower.yaml)
FINAL_MM, FINAL_DEG, OFF_LINE_MM, LAG_MM, OVERSHOOT_MM = 5.0, 1.0, 6.0, 2.5, 5.0
ARRIVAL_SPREAD = 2.0 / FPS + 0.002  # s: two frames and a simulator cycle
LATENCY = 0.0  # s: sim.launch's camera (SimCamera's latency default)
FUTURE, NO_ODOM = 'refused: stamp in the future', 'refused: no odometry at the stamp'
STATES = {v: k for k, v in vars(GoalStatus).items() if k.isupper() and isinstance(v, int)}


CLOCK_TRAIL = 0.0221  # s: one 20 ms odometry step (the fusion takes fixes in at its steps) and a cycle


def along(x, y):
    """Distance from the start along the line."""
    return (x - START[0]) * U[0] + (y - START[1]) * U[1]


def across(x, y):
    """Distance from the line (the infinite line through start and goal)."""
    return abs((x - START[0]) * U[1] - (y - START[1]) * U[0])


def report(text):
    """A result line in the test's stdout log (unittest captures print)."""
    sys.__stdout__.write('[two_pc_split] ' + text + '\n')
    sys.__stdout__.flush()


class TwoPcSplit(unittest.TestCase):
    def setUp(self):
        self.offset = float(rospy.get_param('~camera_clock_offset', 0.0))
        self.sim_launch = rospy.get_param('~sim_launch')
        self.max_future = float(rospy.get_param('/pose_fusion/max_future', 0.05))
        self.lock = threading.Lock()
        self.truth, self.fused, self.fixes, self.diags, self.camera_syncs = [], [], [], [], []
        rospy.Subscriber('/sim/ground_truth', Odometry, self.on_truth, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber('/omni_control/pose', Odometry, self.on_fused, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber('/omni_vision/pose', PoseWithCovarianceStamped, self.on_fix, queue_size=None,
                         tcp_nodelay=True)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=None)
        rospy.Subscriber('/sim/sync', SimSync, self.on_sync, queue_size=None, tcp_nodelay=True)

    # ---- recording ----

    def on_truth(self, msg):
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(),) + pose_of(msg))

    def on_fused(self, msg):
        with self.lock:
            self.fused.append((msg.header.stamp.to_sec(),) + pose_of(msg))

    def on_fix(self, msg):
        with self.lock:
            self.fixes.append(msg.header.stamp.to_sec())

    def on_diag(self, msg):
        for s in msg.status:
            if 'pose_fusion' in s.name:
                with self.lock:
                    self.diags.append((s.level, s.message, {kv.key: kv.value for kv in s.values}))

    def on_sync(self, msg):
        if msg.client.lstrip('/') == 'sim_camera':
            with self.lock:
                self.camera_syncs.append(msg.until.to_sec())

    def wait_for(self, what, predicate, timeout, client=None, t=None):
        """Waits by wall time; holding the simulator at t meanwhile, if given, with a sync every
        0.5 s: the simulator drops a lockstep client silent for its sync_timeout (2 s)."""
        wall_end = time.monotonic() + timeout
        last_sync = time.monotonic()
        while not predicate():
            if time.monotonic() > wall_end or rospy.is_shutdown():
                self.fail('timed out waiting for ' + what)
            if client and time.monotonic() - last_sync > 0.5:
                client.sync(t)
                last_sync = time.monotonic()
            time.sleep(0.02)

    # ---- the vision PC ----

    def start_vision(self):
        # The vision PC's address. Not as ROS_IP: roscpp takes any ROS_IP of 127.* to mean
        # "localhost only" and binds its TCPROS server to 127.0.0.1 alone, while advertising
        # 127.0.0.2, so no one could connect. ROS_HOSTNAME (which takes precedence over ROS_IP)
        # names the same address without that; a real camera PC would use either with its LAN
        # address.
        env = dict(os.environ)
        env.pop('ROS_IP', None)
        env['ROS_HOSTNAME'] = VISION_IP
        env['ROSCONSOLE_STDOUT_LINE_BUFFERED'] = '1'  # its log below, when it fails
        # Its output, kept with the other ROS logs (ROS_HOME/log).
        log_dir = rospkg.get_log_dir()
        os.makedirs(log_dir, exist_ok=True)
        self.vision_log = tempfile.NamedTemporaryFile(prefix='two_pc_vision_', suffix='.log', dir=log_dir,
                                                      delete=False)
        cmd = ['roslaunch', self.sim_launch, 'pc:=vision', 'rviz:=false',
               'camera_clock_offset:=%r' % self.offset]
        report('vision PC: ' + ' '.join(cmd) + ' (ROS_HOSTNAME=%s)' % VISION_IP)
        return subprocess.Popen(cmd, env=env, stdout=self.vision_log, stderr=subprocess.STDOUT,
                                start_new_session=True)

    def stop_vision(self, proc):
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)  # roslaunch stops its nodes
            try:
                proc.wait(20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(5)

    def vision_log_tail(self):
        with open(self.vision_log.name, errors='replace') as f:
            return f.read()[-3000:]

    def check_split(self):
        master = rosgraph.Master('/test_two_pc_split')
        hosts = {}
        for name in VISION_NODES + CONTROL_NODES:
            # A node may still be registering (a slow start: the sanitizer build).
            wall_end = time.monotonic() + 30
            while True:
                try:
                    hosts[name] = urlparse(master.lookupNode(name)).hostname
                    break
                except rosgraph.masterapi.Error:
                    if time.monotonic() > wall_end:
                        raise
                    time.sleep(0.1)
        report('XML-RPC hosts: ' + ', '.join(f'{n} {h}' for n, h in hosts.items()))
        for name in VISION_NODES:
            self.assertEqual(hosts[name], VISION_IP, f'{name} is not on the vision PC')
        for name in CONTROL_NODES:
            self.assertEqual(hosts[name], CONTROL_IP, f'{name} is not on the control PC')
        # The data crosses: the fixes' publisher is on the vision PC, the fusion (a nodelet in
        # the control side's manager, which the master knows it by) takes them.
        pubs, subs, _ = master.getSystemState()
        pose_pubs = dict(pubs).get('/omni_vision/pose', [])
        pose_subs = dict(subs).get('/omni_vision/pose', [])
        self.assertEqual(pose_pubs, ['/camera_manager'])
        self.assertIn('/control_manager', pose_subs)
        self.assertEqual(urlparse(master.lookupNode('/camera_manager')).hostname, VISION_IP)

    # ---- the run ----

    def test_two_pc_split(self):
        client = SimClient()
        # Before holding simulated time: actionlib's wait times out in ROS time.
        action = move_base_client()
        t = client.register(until=0.5)  # simulated time is held at 0.5 s
        vision = self.start_vision()
        try:
            # The camera joins the lockstep once it has heard the clock, which moves only while
            # the simulator runs: let it run one 2 ms cycle per 0.1 s of wall time until the
            # camera's first sync is in (the robot rests meanwhile).
            wall_end = time.monotonic() + 60
            while True:
                with self.lock:
                    if self.camera_syncs:
                        first_frame = self.camera_syncs[0] - 0.002  # its until: frame + one cycle
                        break
                self.assertIsNone(vision.poll(), 'the vision roslaunch ended:\n' + self.vision_log_tail())
                if time.monotonic() > wall_end:
                    self.fail('the simulated camera never joined:\n' + self.vision_log_tail())
                t = round(t + 0.002, 6)
                client.sync(t)
                time.sleep(0.1)
            self.wait_for('the fusion subscribed to the camera PC', lambda: self.fusion_connected(), 30, client, t)
            self.check_split()
            # The first frame builds the camera's scene, which takes seconds of wall time on a
            # loaded machine: the simulator may drop the camera meanwhile (silent for its
            # sync_timeout), so hold it just past that frame until the fix is in; from then on
            # the camera is in step. The goal starts 0.7 s (20 frames) later, on a control step.
            t = round(first_frame + 0.004, 3)
            client.sync(t)
            wall_end = time.monotonic() + 60
            next_step = time.monotonic() + 2.0
            while not self.fixes:
                # Rarely (1 run in ~10) the camera's ground-truth subscription connects only
                # after the simulator has passed that frame: the camera then skips it (no
                # ground truth for it) and waits for the next, 33 ms on. After 2 s without a
                # fix, let time move a frame on per second.
                if time.monotonic() > wall_end:
                    self.fail('no camera fix:\n' + self.vision_log_tail())
                if time.monotonic() > next_step:
                    t = round(t + 0.034, 6)
                    next_step = time.monotonic() + 1.0
                client.sync(t)
                time.sleep(0.5)
            report(f'the camera joined at {first_frame:.3f} s of simulated time')
            t = client.idle(t, round(math.ceil((first_frame + 0.7) * 50) / 50 - t, 6))
            self.wait_for('15 fixes', lambda: len(self.fixes) >= 15, 10, client, t)
            self.check_stamps()
            if self.offset - LATENCY > self.max_future:
                self.run_rejected(client, action, t)
            else:
                self.run_goal(client, action, t)
        finally:
            self.stop_vision(vision)

    def fusion_connected(self):
        pubs, subs, _ = rosgraph.Master('/test_two_pc_split').getSystemState()
        return '/control_manager' in dict(subs).get('/omni_vision/pose', []) and \
            '/camera_manager' in dict(pubs).get('/omni_vision/pose', [])

    def check_stamps(self):
        with self.lock:
            fixes = list(self.fixes)
        self.assertGreaterEqual(len(fixes), 15, 'too few camera fixes: the tracker did not see the robot')
        for s in fixes:
            k = (s - self.offset) * FPS
            self.assertLess(abs(k - round(k)), 1e-4, f'fix stamp {s:.9f} is not k/30 s + {self.offset} s')
        report(f'{len(fixes)} fixes, stamps k/30 s + {self.offset:.3f} s (first {fixes[0]:.4f} s)')

    def last_diag(self):
        with self.lock:
            return self.diags[-1] if self.diags else None

    def measured_ahead(self, values):
        """Seconds the camera's stamps are ahead of ROS time, as the fusion measured them."""
        return -float(values['arrival - stamp of the last fix (s)'])

    def run_goal(self, client, action, t):
        action.send_goal(make_goal(*GOAL))
        # Simulated time is held: poll by wall time.
        self.wait_for('the goal accepted', lambda: action.get_state() != GoalStatus.PENDING, 30, client, t)
        self.assertEqual(action.get_state(), GoalStatus.ACTIVE, action.get_goal_status_text())
        t_goal = t
        client.release()
        state, text = wait_while_active(action)
        with self.lock:
            t_done = self.truth[-1][0]
        # A second at rest after the result, and the fusion's diagnostics (1 Hz) of that time.
        self.wait_for('1 s at rest', lambda: self.truth[-1][0] >= t_done + 1.0, 30)
        with self.lock:
            truth, fused, fixes, diags = list(self.truth), list(self.fused), list(self.fixes), list(self.diags)
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)

        final = truth[-1]
        err = math.hypot(final[1] - GOAL[0], final[2] - GOAL[1])
        yaw_err = abs(math.degrees(math.remainder(final[3], 2 * math.pi)))
        moving = [s for s in truth if s[0] >= t_goal]
        worst_line = max(across(s[1], s[2]) for s in moving)
        overshoot = max(0.0, max(along(s[1], s[2]) for s in moving) - LENGTH)
        # The fused pose against the truth at the same stamps (odometry's 20 ms grid lies on
        # the ground truth's 2 ms grid); along the line: the truth ahead is positive.
        by_stamp = {round(s[0], 4): s for s in truth}
        speed = {}
        for a, b in zip(truth, truth[10:]):
            speed[round(b[0], 4)] = math.hypot(b[1] - a[1], b[2] - a[2]) / (b[0] - a[0])
        lags, worst_fused, worst_across = [], 0.0, 0.0
        for f in fused:
            key = round(f[0], 4)
            if key not in by_stamp or f[0] < t_goal:
                continue
            g = by_stamp[key]
            dx, dy = g[1] - f[1], g[2] - f[2]
            worst_fused = max(worst_fused, math.hypot(dx, dy))
            worst_across = max(worst_across, abs(dx * U[1] - dy * U[0]))
            if speed.get(key, 0.0) > 0.95 * CRUISE:
                lags.append(dx * U[0] + dy * U[1])
        self.assertGreater(len(lags), 20, 'too few fused poses at cruise speed')
        lag = sum(lags) / len(lags)
        expected_lag = CRUISE * self.offset
        level, message, values = diags[-1]
        ahead = self.measured_ahead(values)
        report(f'offset {self.offset * 1e3:+.0f} ms: {text}; at rest {err * 1e3:.2f} mm, {yaw_err:.3f} deg off; '
               f'max {worst_line * 1e3:.2f} mm off the line, {overshoot * 1e3:.2f} mm past the goal; fused pose lags the truth by {lag * 1e3:.2f} mm '
               f'at cruise ({CRUISE:.3f} m/s x offset = {expected_lag * 1e3:.2f} mm; {len(lags)} poses), '
               f'max |fused - truth| {worst_fused * 1e3:.2f} mm (across the line {worst_across * 1e3:.2f}); time to goal {t_done - t_goal:.2f} s')
        report(f'fusion: "{message}"; arrival - stamp {values["arrival - stamp of the last fix (s)"]} s, '
               f'accepted {values["fixes accepted"]}, refused future {values[FUTURE]}, '
               f'no odometry {values[NO_ODOM]}; {len(fixes)} fixes sent')
        self.assertLess(err * 1e3, FINAL_MM)
        self.assertLess(yaw_err, FINAL_DEG)
        self.assertLess(worst_line * 1e3, OFF_LINE_MM)
        self.assertLess(overshoot * 1e3, expected_lag * 1e3 + OVERSHOOT_MM)
        self.assertLess(abs(lag - expected_lag) * 1e3, LAG_MM)
        self.assertGreaterEqual(ahead, self.offset - ARRIVAL_SPREAD - 1e-6)
        # A node's ROS time is the last /clock it took in, which can trail the ground truth
        # (published first in the same cycle) by a cycle or two when the machine is loaded.
        self.assertLessEqual(ahead, self.offset + CLOCK_TRAIL)
        # Every fix was taken (the diagnostics are of up to a second ago: count refusals).
        refused = {k: int(v) for k, v in values.items() if k.startswith('refused: ')}
        self.assertEqual(sum(refused.values()), 0, refused)
        self.assertGreater(int(values['fixes accepted']), 0.8 * len(fixes))

    def run_rejected(self, client, action, t):
        # Diagnostics are pushed at once when refusals start: wait for the fusion to say so.
        self.wait_for('the fusion to report refused fixes',
                      lambda: self.last_diag() and int(self.last_diag()[2].get(FUTURE, '0')) > 0, 10, client, t)
        action.send_goal(make_goal(*GOAL))
        self.wait_for('the goal result', lambda: action.get_state() not in (GoalStatus.PENDING, GoalStatus.ACTIVE),
                      10, client, t)
        state, text = action.get_state(), action.get_goal_status_text()
        start = client.truth_pose()
        t = client.idle(t, 1.0)  # one more second: nothing moves
        wall_end = time.monotonic() + 5
        while time.monotonic() < wall_end:  # the diagnostics of that second
            with self.lock:
                if self.diags and float(self.diags[-1][2]['fix rate (Hz)']) == 0.0 and \
                        int(self.diags[-1][2][FUTURE]) >= 40:
                    break
            time.sleep(0.02)
        end = client.truth_pose()
        with self.lock:
            fused, fixes = list(self.fused), list(self.fixes)
        level, message, values = self.last_diag()
        moved = math.hypot(end[0] - start[0], end[1] - start[1])
        ahead = self.measured_ahead(values)
        m = re.search(r'([0-9.]+) s ahead of ROS time', message)
        report(f'offset {self.offset * 1e3:+.0f} ms: goal {STATES.get(state, state)} "{text}"; moved '
               f'{moved * 1e3:.3f} mm; {len(fused)} fused poses; {len(fixes)} fixes sent')
        report(f'fusion (level {level}): "{message}"; arrival - stamp '
               f'{values["arrival - stamp of the last fix (s)"]} s, accepted {values["fixes accepted"]}, '
               f'refused future {values[FUTURE]}')
        self.assertEqual(state, GoalStatus.REJECTED, text)
        self.assertIn('no fresh pose', text)
        self.assertLess(moved, 0.0005)
        self.assertEqual(fused, [], '/omni_control/pose published on refused fixes')
        self.assertEqual(int(values['fixes accepted']), 0)
        # The diagnostics are up to a second old (more fixes at sim_speed 0): none accepted is
        # the exact check; the refusal count must cover most of what was sent.
        self.assertGreaterEqual(int(values[FUTURE]), 0.8 * len(fixes))
        self.assertGreater(level, 0, 'the fusion does not warn')
        self.assertIsNotNone(m, 'the fusion does not name the offset: ' + message)
        self.assertIn('max_future', message)
        self.assertIn('chrony', message)
        for measured in (ahead, float(m.group(1))):
            self.assertGreaterEqual(measured, self.offset - ARRIVAL_SPREAD - 1e-3)
            self.assertLessEqual(measured, self.offset + CLOCK_TRAIL)


if __name__ == '__main__':
    rospy.init_node('test_two_pc_split')
    rostest.rosrun('omni_control', 'test_two_pc_split', TwoPcSplit)
