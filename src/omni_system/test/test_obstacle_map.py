#!/usr/bin/env python3
"""rostest: the obstacle map (/omni_vision/obstacles) against the simulator's truth.

Judged by omni_system.obstacle_eval (its docstring has the definitions). The robot stands at
sim.launch's start (0, 1.2), in view; the floor is learned at start.
- layouts: for each seed, a layout of 1-6 obstacles is spawned. Within 0.2 s of simulated time
  of the spawn, >= 80 % of each obstacle's footprint cells are not free; 0.7 s after it no free
  footprint cell lies more than one cell inside an edge (over all the layouts the free ones are
  <= 0.5 % of the footprint cells), and >= 97 % of the visible floor (outside a 2-cell band
  round the footprints) is free. Removed, each obstacle's footprint is >= 95 % free within
  0.5 s. With the last layout standing, a light
  change to 0.7 and to 1.3 creates no occupied cell: none farther than one cell from every cell
  occupied in the maps of the 1.5 s before (an obstacle's edge cell flips with the camera's noise
  now and then, and the light moves that edge by a grey level; that is not a new obstacle).
- launch: sim.launch obstacles:= places its file once the floor is learned; the first map 0.2 s
  after that has each of them >= 80 % not free.
- drive: the seed goal (0.4, 2.0) from the start; in every map the robot's own cells (its hull,
  from the ground truth at the map's stamp) are never occupied.
"""
import bisect
import math
import threading
import unittest

import numpy as np
import rospy
import rostest
import yaml
from actionlib_msgs.msg import GoalStatus
from nav_msgs.msg import OccupancyGrid, Odometry
from omni_msgs.srv import RemoveObstacle, SpawnObstacle, SpawnObstacleRequest
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import Float64
from visualization_msgs.msg import MarkerArray

from omni_system import obstacle_eval as ev
from omni_system.sim_client import make_goal, move_base_client

APPEAR_S, SETTLE_S, VANISH_S = 0.2, 0.7, 0.5
LIT = 0.35 + 0.65 * 0.857  # the simulated light on a horizontal face (sim_camera_renderer)


class ObstacleMap(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_obstacle_map')
        cls.lock = threading.Lock()
        cls.grids = []      # (stamp, grid)
        cls.truth = []      # (stamp, x, y)
        cls.marker_stamps = []
        cls.image = None
        rospy.Subscriber('/omni_vision/obstacles', OccupancyGrid, cls.on_grid, queue_size=50)
        rospy.Subscriber('/sim/ground_truth', Odometry, cls.on_truth, queue_size=200)
        rospy.Subscriber('/sim/obstacles', MarkerArray, cls.on_markers, queue_size=20)
        rospy.Subscriber('/camera/image_raw', Image, cls.on_image, queue_size=1)
        cls.light_pub = rospy.Publisher('/sim/light', Float64, queue_size=1, latch=True)
        info = rospy.wait_for_message('/camera/camera_info', CameraInfo, timeout=60)
        cls.camera = ev.TrueCamera(rospy.get_param('/sim_camera/true_camera_height', 1.83),
                                   math.radians(rospy.get_param('/sim_camera/true_camera_tilt_deg', 45.47)),
                                   info.K, info.width, info.height)
        rospy.wait_for_service('/sim/spawn_obstacle', 60)
        cls.spawn = rospy.ServiceProxy('/sim/spawn_obstacle', SpawnObstacle)
        cls.remove = rospy.ServiceProxy('/sim/remove_obstacle', RemoveObstacle)

    @classmethod
    def on_grid(cls, msg):
        with cls.lock:
            cls.grids.append((msg.header.stamp.to_sec(), msg))
            del cls.grids[:-400]

    @classmethod
    def on_truth(cls, msg):
        p = msg.pose.pose.position
        with cls.lock:
            cls.truth.append((msg.header.stamp.to_sec(), p.x, p.y))
            del cls.truth[:-5000]

    @classmethod
    def on_markers(cls, msg):
        with cls.lock:
            cls.marker_stamps.append(msg.markers[0].header.stamp.to_sec() if msg.markers else 0.0)

    @classmethod
    def on_image(cls, msg):
        with cls.lock:
            cls.image = msg

    def wait(self, predicate, timeout, what):
        end = rospy.get_time() + timeout
        while not rospy.is_shutdown() and rospy.get_time() < end:
            with self.lock:
                if predicate():
                    return
            rospy.sleep(0.02)
        self.fail('timed out waiting for ' + what)

    def grid_at(self, t):
        """The first map stamped at or after t (waits for it)."""
        self.wait(lambda: self.grids and self.grids[-1][0] >= t, 10.0, 'a map stamped %.3f s' % t)
        with self.lock:
            stamps = [s for s, _ in self.grids]
            return self.grids[bisect.bisect_left(stamps, t)]

    def robot_at(self, t):
        with self.lock:
            stamps = [s for s, _, _ in self.truth]
            i = min(max(0, bisect.bisect_left(stamps, t)), len(stamps) - 1)
            return self.truth[i][1], self.truth[i][2]

    def floor_rgb(self):
        self.wait(lambda: self.image is not None, 20.0, 'an image')
        with self.lock:
            a = np.frombuffer(self.image.data, np.uint8).reshape(self.image.height, self.image.width, 3)
        bgr = a[: a.shape[0] // 2].reshape(-1, 3).mean(axis=0) / (255.0 * LIT)
        return tuple(float(min(1.0, c)) for c in bgr[::-1])

    def place(self, obstacles):
        """Spawns them; returns the simulated time of the spawn (the markers' stamp)."""
        with self.lock:
            n = len(self.marker_stamps)
        for ob in obstacles:
            res = self.spawn(SpawnObstacleRequest(**ob.request()))
            self.assertTrue(res.success, res.message)
        self.wait(lambda: len(self.marker_stamps) >= n + len(obstacles), 10.0, 'the markers')
        with self.lock:
            return self.marker_stamps[n]

    def take_away(self, obstacles):
        with self.lock:
            n = len(self.marker_stamps)
        for ob in obstacles:
            self.assertTrue(self.remove(name=ob.name).success)
        self.wait(lambda: len(self.marker_stamps) >= n + len(obstacles), 10.0, 'the markers')
        with self.lock:
            return self.marker_stamps[-1]

    def test_obstacle_map(self):
        self.wait(lambda: len(self.grids) > 3, 60.0, 'the first maps')
        case = rospy.get_param('~case')
        getattr(self, 'case_' + case)()

    def case_layouts(self):
        # "A-B" (a range, both included) or "A,B,...".
        text = str(rospy.get_param('~seeds'))
        if '-' in text:
            first, last = (int(v) for v in text.split('-'))
            seeds = list(range(first, last + 1))
        else:
            seeds = [int(v) for v in text.split(',')]
        floor = self.floor_rgb()
        robot = self.robot_at(rospy.get_time())
        layout = []
        totals = {'obstacles': 0, 'footprint': 0, 'free': 0, 'deep': 0, 'visible': [], 'appear': [], 'vanish': []}
        for seed in seeds:
            layout = ev.random_layout(seed, robot, floor)
            t0 = self.place(layout)
            _, g = self.grid_at(t0 + APPEAR_S)
            for ob in layout:
                totals['appear'].append(ev.footprint_not_free(g, ob))
                self.assertGreaterEqual(ev.footprint_not_free(g, ob), 0.8, 'seed %d: %s not in the map %.1f s after '
                                        'its spawn' % (seed, ob.name, APPEAR_S))
            stamp, g = self.grid_at(t0 + SETTLE_S)
            m = ev.evaluate(g, layout, self.robot_at(stamp), self.camera)
            print('seed %d (%d obstacles): %s' % (seed, len(layout), m), flush=True)
            totals['obstacles'] += len(layout)
            totals['footprint'] += m['footprint_cells']
            totals['free'] += round(m['footprint_free'] * m['footprint_cells'])
            totals['deep'] += m['footprint_free_deep']
            totals['visible'].append(m['visible_free'])
            free = ev.free_footprint_cells(g, layout)
            if free:
                obs = {o.name: o for o in layout}
                print('  free footprint cells: ' + ', '.join(
                    '%s (%.2f, %.2f)%s' % (n, x, y, ' deep' if d else '') for n, x, y, d in free), flush=True)
                for name in sorted(set(n for n, _, _, _ in free)):
                    o = obs[name]
                    print('  %s: %s at (%.3f, %.3f) yaw %.2f, %.3f x %.3f x %.3f m, rgb (%.2f, %.2f, %.2f), '
                          'Delta E %.1f from the floor' % (name, o.shape, o.x, o.y, o.yaw, o.size_x, o.size_y,
                                                            o.height, o.rgb[0], o.rgb[1], o.rgb[2],
                                                            ev.delta_e(o.rgb, floor)), flush=True)
            self.assertEqual(m['footprint_free_deep'], 0, 'seed %d' % seed)
            self.assertGreaterEqual(m['visible_free'], 0.97, 'seed %d' % seed)
            if seed != seeds[-1]:
                t1 = self.take_away(layout)
                _, g = self.grid_at(t1 + VANISH_S)
                for ob in layout:
                    cells = ev.footprint_not_free(g, ob)
                    totals['vanish'].append(cells)
                    self.assertLessEqual(cells, 0.05, 'seed %d: %s still in the map %.1f s after its removal'
                                         % (seed, ob.name, VANISH_S))
        print('total: %d layouts, %d obstacles; footprint cells %d, free %d (%.2f %%), more than a cell inside %d; '
              'visible floor free %.2f %% at worst, %.2f %% mean; %.1f s after a spawn, footprint not free >= %.0f %%; '
              '%.1f s after a removal, not free <= %.0f %%'
              % (len(seeds), totals['obstacles'], totals['footprint'], totals['free'],
                 100.0 * totals['free'] / max(1, totals['footprint']), totals['deep'], 100 * min(totals['visible']),
                 100 * np.mean(totals['visible']), APPEAR_S, 100 * min(totals['appear']), VANISH_S,
                 100 * max(totals['vanish'] or [0.0])), flush=True)
        # Footprint cells free: at most 0.5 % of them over the layouts (one layout of few cells may
        # hold more), and none more than a cell inside an edge (asserted per layout).
        self.assertLessEqual(totals['free'], 0.005 * totals['footprint'])
        # The light: no occupied cell that was not there before the change, in any of the maps of
        # the 1.5 s before it (the camera's noise flips a pixel at an edge now and then).
        t = rospy.get_time()
        self.grid_at(t + 1.5)
        with self.lock:
            grids = [g for s, g in self.grids if t <= s <= t + 1.5]
        before = ev.near_cells(grids[-1], set().union(*[ev.occupied_cells(g) for g in grids]))
        for light in (0.7, 1.3):
            self.light_pub.publish(Float64(light))
            t_change = rospy.get_time()
            self.grid_at(t_change + 1.5)
            with self.lock:
                after = [g for s, g in self.grids if s > t_change]
            for g in after:
                new = ev.occupied_cells(g) - before
                xs, ys = ev.cell_centres(g.info)
                where = ['(%.2f, %.2f)' % (xs.ravel()[i], ys.ravel()[i]) for i in sorted(new)][:10]
                self.assertEqual(len(new), 0, 'light %.1f: %d new occupied cells at %s (stamp %.3f, change at %.3f)'
                                 % (light, len(new), ', '.join(where), g.header.stamp.to_sec(), t_change))
        self.light_pub.publish(Float64(1.0))

    def case_launch(self):
        with open(rospy.get_param('~obstacles')) as f:
            layout = [ev.Obstacle(o['name'], o.get('shape', 'box'), o['x'], o['y'], o.get('yaw', 0.0), o['size_x'],
                                  o.get('size_y', o['size_x']), o['height'], o.get('rgb', (0.5, 0.5, 0.5)))
                      for o in yaml.safe_load(f)]
        at = rospy.get_param('/control_loop/obstacles_at')
        _, g = self.grid_at(at + APPEAR_S)
        for ob in layout:
            self.assertGreaterEqual(ev.footprint_not_free(g, ob), 0.8, ob.name)

    def case_drive(self):
        client = move_base_client()
        start = rospy.get_time()
        client.send_goal(make_goal(0.4, 2.0))
        client.wait_for_result(rospy.Duration(30.0))
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        with self.lock:
            grids = [(s, g) for s, g in self.grids if s >= start]
        self.assertGreater(len(grids), 20)
        worst = 0
        for s, g in grids:
            m = ev.evaluate(g, [], self.robot_at(s), self.camera)
            worst = max(worst, m['robot_occupied'])
        print('drive: %d maps, robot cells occupied at most %d' % (len(grids), worst), flush=True)
        self.assertEqual(worst, 0)


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_obstacle_map', ObstacleMap)
