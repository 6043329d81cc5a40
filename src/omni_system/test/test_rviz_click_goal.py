#!/usr/bin/env python3
"""rostest: a goal clicked in rviz ("2D Nav Goal") drives the simulated robot there.

The test owns a virtual X display (Xvfb, display number chosen by Xvfb itself) and runs rviz
on it with the shared config. The view is rviz's TopDownOrtho, whose projection is known
exactly from the config: a pixel (u, v) of the W x H render window is the world point
    (X, Y) + ((u - W/2) right + (H/2 - v) up) / Scale,
right = (cos Angle, sin Angle), up = (-sin Angle, cos Angle). The test checks that projection
on a screenshot (the allowed-area marker's edges x = -0.7 and 0.7 must be drawn where it puts
them), presses 'g' and drags from the pixel of the intended goal towards screen right (yaw
0), and asserts:
  - the goal rviz publishes on /move_base_simple/goal is within 3 cm of the intended world
    point (one pixel is 1 / Scale, 3.6 mm at the config's 280 px/m: rounding to a whole pixel
    costs at most 2.5 mm, so 3 cm leaves room for a view that is off by a few pixels) and
    within 1.5 px of the point of the pixel actually clicked;
  - the follower runs it (/omni_control/goal) and reports success;
  - the ground truth ends within 5 mm of the received goal.
With ~waypoints ("x,y;x,y;...") it first presses 'c' ("Publish Point") and clicks each point
in turn: rviz must publish each on /clicked_point within 3 cm (as the goal), the follower must
show them numbered 1, 2, ... (/omni_control/path_markers), and the robot must stop on each on
the way to the goal (corners, stopped at): within 5 mm, the camera's error
(vision_accuracy.test) and the follower's 2 mm with room.
The click is retried only if no goal was received.
"""
import ctypes
import ctypes.util
import math
import os
import select
import subprocess
import tempfile
import threading
import time
import unittest

import cv2
import rosgraph
import rospy
import rostest
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, PoseStamped
from nav_msgs.msg import Odometry
from visualization_msgs.msg import MarkerArray

from omni_system.sim_client import yaw_of

SCREEN = (1280, 800)


class _XWindowAttributes(ctypes.Structure):
    _fields_ = [('x', ctypes.c_int), ('y', ctypes.c_int), ('width', ctypes.c_int), ('height', ctypes.c_int),
                ('border_width', ctypes.c_int), ('depth', ctypes.c_int), ('visual', ctypes.c_void_p),
                ('root', ctypes.c_ulong), ('class_', ctypes.c_int), ('bit_gravity', ctypes.c_int),
                ('win_gravity', ctypes.c_int), ('backing_store', ctypes.c_int),
                ('backing_planes', ctypes.c_ulong), ('backing_pixel', ctypes.c_ulong),
                ('save_under', ctypes.c_int), ('colormap', ctypes.c_ulong), ('map_installed', ctypes.c_int),
                ('map_state', ctypes.c_int), ('all_event_masks', ctypes.c_long),
                ('your_event_mask', ctypes.c_long), ('do_not_propagate_mask', ctypes.c_long),
                ('override_redirect', ctypes.c_int), ('screen', ctypes.c_void_p)]


def x_descendants(display_name, top):
    """Every window below top: (id, WM_NAME or None, viewable, (root x, root y, w, h)).
    Straight from libX11 (the library rviz itself runs on), so no X tool is needed."""
    x = ctypes.CDLL(ctypes.util.find_library('X11') or 'libX11.so.6')
    x.XOpenDisplay.restype = ctypes.c_void_p
    x.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x.XDefaultRootWindow.restype = ctypes.c_ulong
    x.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
    x.XQueryTree.argtypes = [ctypes.c_void_p, ctypes.c_ulong] + [ctypes.POINTER(ctypes.c_ulong)] * 2 + [
        ctypes.POINTER(ctypes.POINTER(ctypes.c_ulong)), ctypes.POINTER(ctypes.c_uint)]
    x.XGetWindowAttributes.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.POINTER(_XWindowAttributes)]
    x.XFetchName.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.POINTER(ctypes.c_char_p)]
    x.XTranslateCoordinates.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_int,
                                        ctypes.c_int, ctypes.POINTER(ctypes.c_int), ctypes.POINTER(ctypes.c_int),
                                        ctypes.POINTER(ctypes.c_ulong)]
    x.XFree.argtypes = [ctypes.c_void_p]
    x.XCloseDisplay.argtypes = [ctypes.c_void_p]
    dpy = x.XOpenDisplay(display_name.encode())
    if not dpy:
        raise RuntimeError(f'cannot open X display {display_name}')
    root = x.XDefaultRootWindow(dpy)
    found, todo = [], [top]
    try:
        while todo:
            r, parent, children, n = ctypes.c_ulong(), ctypes.c_ulong(), ctypes.POINTER(ctypes.c_ulong)(), ctypes.c_uint()
            if not x.XQueryTree(dpy, todo.pop(), ctypes.byref(r), ctypes.byref(parent), ctypes.byref(children),
                                ctypes.byref(n)):
                continue
            kids = [children[i] for i in range(n.value)]
            if children:
                x.XFree(children)
            for wid in kids:
                todo.append(wid)
                attrs = _XWindowAttributes()
                if not x.XGetWindowAttributes(dpy, wid, ctypes.byref(attrs)):
                    continue
                name = ctypes.c_char_p()
                has_name = x.XFetchName(dpy, wid, ctypes.byref(name)) and name.value is not None
                text = name.value.decode(errors='replace') if has_name else None
                if name:
                    x.XFree(name)
                ax, ay, child = ctypes.c_int(), ctypes.c_int(), ctypes.c_ulong()
                x.XTranslateCoordinates(dpy, wid, root, 0, 0, ctypes.byref(ax), ctypes.byref(ay), ctypes.byref(child))
                found.append((wid, text, attrs.map_state == 2, (ax.value, ay.value, attrs.width, attrs.height)))
    finally:
        x.XCloseDisplay(dpy)
    return found


class TopDownView:
    """The projection of rviz's TopDownOrtho view (FixedOrientationOrthoViewController)."""

    def __init__(self, config_path):
        with open(config_path) as f:
            cfg = yaml.safe_load(f)
        manager = cfg['Visualization Manager']
        view = manager['Views']['Current']
        if view['Class'] != 'rviz/TopDownOrtho' or view.get('Target Frame') != '<Fixed Frame>':
            raise ValueError(f'the test needs a TopDownOrtho view on the fixed frame, not {view}')
        self.fixed_frame = manager['Global Options']['Fixed Frame']
        self.scale = float(view['Scale'])
        self.centre = (float(view['X']), float(view['Y']))
        a = float(view.get('Angle', 0.0))
        self.right = (math.cos(a), math.sin(a))
        self.up = (-math.sin(a), math.cos(a))

    def to_pixel(self, x, y, size):
        dx, dy = (x - self.centre[0]) * self.scale, (y - self.centre[1]) * self.scale
        return (size[0] / 2 + dx * self.right[0] + dy * self.right[1],
                size[1] / 2 - (dx * self.up[0] + dy * self.up[1]))

    def to_world(self, u, v, size):
        a, b = u - size[0] / 2, size[1] / 2 - v
        return (self.centre[0] + (a * self.right[0] + b * self.up[0]) / self.scale,
                self.centre[1] + (a * self.right[1] + b * self.up[1]) / self.scale)


class RvizClickGoal(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_rviz_click_goal')
        cls.procs = []
        cls.tmp = tempfile.mkdtemp(prefix='rviz_click_')
        # Xvfb, rviz and xdotool are Debian's, with nothing of ours inside: under `make asan`
        # they run without the preloaded sanitizer runtimes (rviz never opened its window with
        # them, 120 s, on software GL).
        cls.base_env = {k: v for k, v in os.environ.items() if k != 'LD_PRELOAD'}
        cls.env = dict(cls.base_env, DISPLAY=cls.start_xvfb(), LIBGL_ALWAYS_SOFTWARE='1')
        cls.config = rospy.get_param('~rviz_config')
        # As sim.launch's rviz node: rviz -d omni.rviz.
        cls.procs.append(subprocess.Popen(['rviz', '-d', cls.config, '__name:=rviz'], env=cls.env,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))

    @classmethod
    def start_xvfb(cls):
        r, w = os.pipe()
        xvfb = subprocess.Popen(['Xvfb', '-displayfd', str(w), '-screen', '0', f'{SCREEN[0]}x{SCREEN[1]}x24',
                                 '-nolisten', 'tcp'], pass_fds=(w,), env=cls.base_env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        cls.procs.append(xvfb)
        os.close(w)
        text = b''
        deadline = time.monotonic() + 30
        while not text.endswith(b'\n') and time.monotonic() < deadline:
            ready, _, _ = select.select([r], [], [], 1.0)
            if ready:
                chunk = os.read(r, 16)
                if not chunk:
                    break
                text += chunk
        os.close(r)
        if not text.strip().isdigit():
            raise RuntimeError(f'Xvfb did not report a display number (got {text!r})')
        return ':' + text.decode().strip()

    @classmethod
    def tearDownClass(cls):
        for p in reversed(cls.procs):  # rviz first, then its display
            p.terminate()
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    # ---- X helpers ----

    def x(self, *args, timeout=30):
        return subprocess.run([str(a) for a in args], env=self.env, capture_output=True, text=True,
                              timeout=timeout)

    def xdo(self, *args):
        r = self.x('xdotool', *args)
        self.assertEqual(r.returncode, 0, f'xdotool {args}: {r.stderr}')
        return r.stdout

    def main_window(self):
        r = self.x('xdotool', 'search', '--sync', '--onlyvisible', '--name', ' - RViz$', timeout=120)
        self.assertEqual(r.returncode, 0, f'no rviz window: {r.stderr}')
        return int(r.stdout.split()[0])

    def render_window(self, main_id):
        """The largest viewable unnamed child of the main window (Ogre's GL one): (x, y, w, h)."""
        best = None
        for wid, name, viewable, (ax, ay, w, h) in x_descendants(self.env['DISPLAY'], main_id):
            if name is None and viewable and (best is None or w * h > best[2] * best[3]):
                best = (ax, ay, w, h)
        self.assertIsNotNone(best, 'no render window inside rviz')
        return best

    def screenshot(self):
        path = os.path.join(self.tmp, 'shot.png')
        r = self.x('import', '-window', 'root', path)
        self.assertEqual(r.returncode, 0, r.stderr)
        return cv2.imread(path)  # BGR

    def orange_columns(self, image, row):
        """Centres of runs of the allowed-area marker's orange (1.0, 0.6, 0) along a row."""
        cols = [u for u in range(image.shape[1])
                if image[row, u, 2] > 170 and 100 < image[row, u, 1] < 200 and image[row, u, 0] < 110
                and image[row, u, 2] - image[row, u, 1] > 30]
        runs = []
        for u in cols:
            if runs and u - runs[-1][-1] <= 1:
                runs[-1].append(u)
            else:
                runs.append([u])
        return [sum(r) / len(r) for r in runs]

    # ---- the test ----

    def wait_for(self, what, condition, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if condition():
                return
            time.sleep(0.1)
        self.fail(f'timed out ({timeout} s wall) waiting for {what}')

    def rviz_subscribed(self, topic):
        _, subs, _ = rosgraph.Master('/test_rviz_click_goal').getSystemState()
        return any(t == topic and '/rviz' in nodes for t, nodes in subs)

    def test_click_goal(self):
        view = TopDownView(self.config)
        self.assertEqual(view.fixed_frame, 'world')
        target = (rospy.get_param('~goal_x'), rospy.get_param('~goal_y'))
        lock = threading.Lock()
        got = {'goals': [], 'running': None, 'outcome': None, 'truth': None, 'fresh_pose': False, 'points': [],
               'labels': set(), 'closest': []}
        waypoints = [tuple(float(c) for c in w.split(',')) for w in rospy.get_param('~waypoints', '').split(';') if w]
        got['closest'] = [math.inf] * len(waypoints)

        def on_diag(msg):
            for s in msg.status:
                values = {v.key: v.value for v in s.values}
                if s.name.endswith('follower') and 'last outcome' in values:
                    with lock:
                        got['outcome'] = values['last outcome']
                        age = float(values.get('pose age (s)', '-1'))
                        got['fresh_pose'] = 0.0 <= age < 0.2

        def on_goal(msg):
            with lock:
                got['goals'].append(msg)

        def on_running(msg):
            with lock:
                got['running'] = msg

        def on_truth(msg):
            with lock:
                got['truth'] = msg
                q = msg.pose.pose.position
                for i, w in enumerate(waypoints):
                    got['closest'][i] = min(got['closest'][i], math.hypot(q.x - w[0], q.y - w[1]))

        def on_point(msg):
            with lock:
                got['points'].append(msg)

        def on_markers(msg):
            with lock:
                got['labels'] |= {m.text for m in msg.markers if m.ns == 'waypoints' and m.text}

        subs = [rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag),
                rospy.Subscriber('/move_base_simple/goal', PoseStamped, on_goal),
                rospy.Subscriber('/omni_control/goal', PoseStamped, on_running),
                rospy.Subscriber('/sim/ground_truth', Odometry, on_truth),
                rospy.Subscriber('/clicked_point', PointStamped, on_point),
                rospy.Subscriber('/omni_control/path_markers', MarkerArray, on_markers)]

        main = self.main_window()
        # rviz is up once its displays have subscribed; then let it render a few frames.
        self.wait_for('rviz to subscribe', lambda: self.rviz_subscribed('/omni_control/workspace_marker')
                      and self.rviz_subscribed('/omni_vision/debug_image'), 120)
        self.wait_for('a fresh camera pose in the follower', lambda: got['fresh_pose'], 120)
        time.sleep(3.0)
        gx, gy, gw, gh = self.render_window(main)
        size = (gw, gh)

        # The projection, checked on the picture: the marker's edges x = -0.7 and x = 0.7 on
        # the row of y = 2.05, between grid lines (the allowed area is the whole workspace for
        # the seed camera).
        row = int(round(gy + view.to_pixel(0.0, 2.05, size)[1]))
        expect = [gx + view.to_pixel(x, 2.05, size)[0] for x in (-0.7, 0.7)]
        found = []
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            found = self.orange_columns(self.screenshot(), row)
            if len(found) >= 2:
                break
            time.sleep(1.0)
        self.assertGreaterEqual(len(found), 2, f'allowed-area marker not seen on row {row}: {found}')
        for e in expect:
            self.assertLess(min(abs(f - e) for f in found), 3.0, f'marker edge at {e:.1f} px not in {found}')
        print(f'[rviz click] render window {gw}x{gh} at ({gx}, {gy}); marker edges expected at '
              f'{expect[0]:.1f}, {expect[1]:.1f} px, drawn at {found}', flush=True)

        for n, waypoint in enumerate(waypoints, start=1):
            wu, wv = (int(round(c)) for c in view.to_pixel(*waypoint, size))
            for attempt in range(3):
                self.xdo('mousemove', '--sync', gx + wu, gy + wv)
                time.sleep(0.3)
                self.xdo('click', '1')
                time.sleep(0.5)
                self.x('xdotool', 'windowfocus', main)
                self.xdo('key', 'c')  # rviz: Publish Point (one click, then back to Interact)
                time.sleep(0.5)
                self.xdo('click', '1')
                deadline = time.monotonic() + 10
                while time.monotonic() < deadline and len(got['points']) < n:
                    time.sleep(0.1)
                if len(got['points']) >= n:
                    break
                rospy.logwarn('rviz click %d: no point on /clicked_point; trying again', attempt + 1)
            self.assertEqual(len(got['points']), n, 'rviz sent no point for waypoint %d after 3 clicks' % n)
            point = got['points'][n - 1]
            self.assertEqual(point.header.frame_id, 'world')
            self.assertLess(math.hypot(point.point.x - waypoint[0], point.point.y - waypoint[1]), 0.03)
            self.wait_for('the follower to show waypoint %d' % n, lambda: str(n) in got['labels'], 10)
            print(f'[rviz click] waypoint {n} intended ({waypoint[0]:.4f}, {waypoint[1]:.4f}); received '
                  f'({point.point.x:.4f}, {point.point.y:.4f})', flush=True)

        u, v = (int(round(c)) for c in view.to_pixel(*target, size))
        clicked = view.to_world(u, v, size)
        sx, sy = gx + u, gy + v
        goal = None
        for attempt in range(3):
            self.xdo('mousemove', '--sync', sx, sy)
            time.sleep(0.3)
            self.xdo('click', '1')  # the render panel takes the keyboard (no drag: the view stays)
            time.sleep(0.5)
            self.x('xdotool', 'windowfocus', main)
            self.xdo('key', 'g')  # rviz: 2D Nav Goal
            time.sleep(0.5)
            self.xdo('mousedown', '1')
            time.sleep(0.3)
            for k in range(1, 5):  # towards screen right: yaw 0 for Angle 0
                self.xdo('mousemove', sx + 10 * k, sy)
                time.sleep(0.1)
            self.xdo('mouseup', '1')
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline and not got['goals']:
                time.sleep(0.1)
            with lock:
                if got['goals']:
                    goal = got['goals'][0]
                    break
            rospy.logwarn('rviz click %d: no goal on /move_base_simple/goal; trying again', attempt + 1)
        self.assertIsNotNone(goal, 'rviz sent no goal after 3 clicks')
        p = goal.pose.position
        yaw_expected = math.atan2(view.right[1], view.right[0])
        print(f'[rviz click] intended ({target[0]:.4f}, {target[1]:.4f}); pixel ({u}, {v}) of {gw}x{gh} '
              f'is ({clicked[0]:.4f}, {clicked[1]:.4f}); received ({p.x:.4f}, {p.y:.4f}) '
              f'yaw {math.degrees(yaw_of(goal.pose.orientation)):.2f} deg in {goal.header.frame_id}', flush=True)
        self.assertEqual(goal.header.frame_id, 'world')
        self.assertLess(math.hypot(p.x - target[0], p.y - target[1]), 0.03)
        self.assertLess(math.hypot(p.x - clicked[0], p.y - clicked[1]), 1.5 / view.scale)
        self.assertLess(abs(math.remainder(yaw_of(goal.pose.orientation) - yaw_expected, 2 * math.pi)), 0.05)

        # The follower runs it and reports the result.
        self.wait_for('the follower to start the goal', lambda: got['running'] is not None, 30)
        with lock:
            running = got['running'].pose.position
        self.assertLess(math.hypot(running.x - p.x, running.y - p.y), 1e-6)
        self.wait_for('the goal to end', lambda: got['outcome'] and not got['outcome'].startswith('none'), 180)
        with lock:
            outcome = got['outcome']
        self.assertTrue(outcome.startswith('succeeded'), outcome)
        with lock:
            t_done = got['truth'].header.stamp.to_sec()
        self.wait_for('0.5 s of simulated time at rest',
                      lambda: got['truth'].header.stamp.to_sec() >= t_done + 0.5, 30)
        with lock:
            q = got['truth'].pose.pose.position
        error = math.hypot(q.x - p.x, q.y - p.y)
        print(f'[rviz click] follower: {outcome}; ground truth ({q.x:.4f}, {q.y:.4f}), '
              f'{error * 1e3:.2f} mm from the received goal', flush=True)
        self.assertLess(error, 0.005)
        for n, waypoint in enumerate(waypoints, start=1):
            p = got['points'][n - 1].point
            with lock:
                truth_track = got['closest'][n - 1]
            # Against the point received; the intended one is within the click's 3 cm.
            print(f'[rviz click] the robot passed {truth_track * 1e3:.2f} mm from waypoint {n} as intended',
                  flush=True)
            self.assertLess(truth_track, math.hypot(p.x - waypoint[0], p.y - waypoint[1]) + 0.005)
        for s in subs:
            s.unregister()


if __name__ == '__main__':
    rostest.rosrun('omni_vision', 'test_rviz_click_goal', RvizClickGoal)
