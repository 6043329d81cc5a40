#!/usr/bin/env python3
"""rostest: navigation round the obstacles the camera maps (sim.launch; the robot starts at (0, 1.2)).

Contacts are counted on /sim/collisions; "moving" means a non-zero /cmd_vel within the last
stopping time (0.4 s).
1. Refusals, and nothing moves (ground truth within 1 mm): a goal inside a box is REJECTED
   naming the nearest free pose; a goal on floor a tall box hides is REJECTED as unknown floor;
   a goal behind a wall across the workspace is REJECTED with "no path".
2. A cylinder walking across the way at 0.2 m/s: the goal is reached with no contact while the
   robot moves.
3. A cylinder walking head-on at the robot at 0.2 m/s while it drives: no contact while the
   robot moves, and the robot never moves towards it once it is within 0.05 m of the footprint;
   the goal is reached after it has passed.
4. A box dropped on the way, its near edge 0.5 m or more ahead of the robot's footprint: a new
   plan within 0.2 s of simulated time of the drop (/omni_control/global_plan), the goal
   reached within 5 mm, no contact.
5. The map stops (the obstacle sensing unloaded): the robot stops within map_timeout (0.5 s)
   plus its braking, and the goal is aborted naming the stale map.
"""
import math
import threading
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from nodelet.srv import NodeletUnload
from omni_msgs.srv import RemoveObstacle, SpawnObstacle, SpawnObstacleRequest
from std_msgs.msg import UInt32
from visualization_msgs.msg import MarkerArray

from omni_system.sim_client import make_goal, move_base_client

FOOTPRINT = 0.1724  # m, the URDF's outer radius (the tyres' corners)
STOP_WINDOW = 0.4   # s after a non-zero command that the robot counts as moving


def request(name, x, y, sx, sy, height, shape='box', vx=0.0, vy=0.0):
    return SpawnObstacleRequest(name=name, shape=shape, x=x, y=y, yaw=0.0, size_x=sx, size_y=sy, height=height,
                                rgb=[0.8, 0.3, 0.2], vx=vx, vy=vy)


class Navigation(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_navigation')
        cls.lock = threading.RLock()
        cls.truth = None
        cls.track = None
        cls.collisions = None
        cls.contacts_moving = 0
        cls.last_moving = -1.0
        cls.plans = []
        cls.marker_stamps = []
        cls.maps = 0
        rospy.Subscriber('/sim/ground_truth', Odometry, cls.on_truth, queue_size=100)
        rospy.Subscriber('/sim/collisions', UInt32, cls.on_collisions, queue_size=10)
        rospy.Subscriber('/cmd_vel', Twist, cls.on_cmd, queue_size=100)
        rospy.Subscriber('/omni_control/global_plan', Path, cls.on_plan, queue_size=10)
        rospy.Subscriber('/sim/obstacles', MarkerArray, cls.on_markers, queue_size=10)
        rospy.Subscriber('/omni_vision/obstacles', OccupancyGrid, cls.on_map, queue_size=2)
        rospy.wait_for_service('/sim/spawn_obstacle', 60)
        cls.spawn = rospy.ServiceProxy('/sim/spawn_obstacle', SpawnObstacle)
        cls.remove = rospy.ServiceProxy('/sim/remove_obstacle', RemoveObstacle)
        cls.client = move_base_client()

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth = msg
            if cls.track is not None:
                p, v = msg.pose.pose, msg.twist.twist.linear
                yaw = 2.0 * math.atan2(p.orientation.z, p.orientation.w)
                # The twist is in base_link; the track in world.
                c, s = math.cos(yaw), math.sin(yaw)
                cls.track.append((msg.header.stamp.to_sec(), p.position.x, p.position.y, c * v.x - s * v.y,
                                  s * v.x + c * v.y))

    @classmethod
    def on_collisions(cls, msg):
        with cls.lock:
            if cls.collisions is not None and msg.data > cls.collisions and \
                    rospy.get_time() - cls.last_moving <= STOP_WINDOW:
                cls.contacts_moving += msg.data - cls.collisions
            cls.collisions = msg.data

    @classmethod
    def on_cmd(cls, msg):
        if abs(msg.linear.x) + abs(msg.linear.y) + abs(msg.angular.z) > 1e-9:
            with cls.lock:
                cls.last_moving = rospy.get_time()

    @classmethod
    def on_plan(cls, msg):
        with cls.lock:
            cls.plans.append(msg)

    @classmethod
    def on_markers(cls, msg):
        with cls.lock:
            cls.marker_stamps.append(msg.markers[0].header.stamp.to_sec() if msg.markers else 0.0)

    @classmethod
    def on_map(cls, msg):
        with cls.lock:
            cls.maps += 1

    def wait(self, predicate, timeout, what):
        end = rospy.get_time() + timeout
        while not rospy.is_shutdown() and rospy.get_time() < end:
            with self.lock:
                if predicate():
                    return
            rospy.sleep(0.02)
        self.fail('timed out waiting for ' + what)

    def robot(self):
        with self.lock:
            p = self.truth.pose.pose.position
        return p.x, p.y

    def place(self, *requests):
        with self.lock:
            n = len(self.marker_stamps)
        for r in requests:
            res = self.spawn(r)
            self.assertTrue(res.success, res.message)
        self.wait(lambda: len(self.marker_stamps) >= n + len(requests), 10.0, 'the markers')
        with self.lock:
            return self.marker_stamps[n]

    def clear(self, *names):
        for name in names:
            self.remove(name=name)

    def settle_map(self, seconds=0.5):
        with self.lock:
            n = self.maps
        self.wait(lambda: self.maps >= n + int(seconds * 15), 20.0, 'fresh maps')

    def refused(self, x, y, words):
        x0, y0 = self.robot()
        self.client.send_goal(make_goal(x, y))
        self.client.wait_for_result(rospy.Duration(10.0))
        state, text = self.client.get_state(), self.client.get_goal_status_text()
        self.assertEqual(state, GoalStatus.REJECTED, text)
        for w in words:
            self.assertIn(w, text)
        rospy.sleep(0.5)
        x1, y1 = self.robot()
        self.assertLess(math.hypot(x1 - x0, y1 - y0), 0.001)
        return text

    def reach(self, x, y, timeout=40.0):
        self.client.send_goal(make_goal(x, y))
        self.client.wait_for_result(rospy.Duration(timeout))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        rospy.sleep(0.3)
        x1, y1 = self.robot()
        self.assertLess(math.hypot(x1 - x, y1 - y), 0.005)

    def test_1_refusals(self):
        self.wait(lambda: self.truth is not None and self.maps > 5, 60.0, 'the first maps')
        x0, y0 = self.robot()
        self.place(request('crate', 0.3, 2.0, 0.2, 0.2, 0.3))
        self.settle_map()
        text = self.refused(0.3, 2.0, ['nearest free pose'])
        print('[navigation] in a box: ' + text, flush=True)
        # A 0.5 m tall box hides about 0.4 m of floor behind it.
        self.place(request('tower', -0.3, 1.9, 0.2, 0.2, 0.5))
        self.settle_map()
        text = self.refused(-0.35, 2.3, ['unknown'])
        print('[navigation] on hidden floor: ' + text, flush=True)
        self.clear('crate', 'tower')
        self.place(request('wall', 0.0, 2.3, 1.8, 0.08, 0.08))
        self.settle_map()
        text = self.refused(0.0, 2.8, ['no path'])
        print('[navigation] behind a wall: ' + text, flush=True)
        self.clear('wall')
        self.settle_map(1.5)

    def test_2_a_walking_cylinder_crosses_the_way(self):
        x0, y0 = self.robot()
        with self.lock:
            before = self.contacts_moving
        # It crosses x = x0 at y = 2.0 about 3 s from now.
        self.place(request('walker', x0 - 0.6, 2.0, 0.3, 0.3, 1.0, shape='cylinder', vx=0.2))
        self.reach(x0, 2.7, timeout=60.0)
        with self.lock:
            self.assertEqual(self.contacts_moving - before, 0)
        self.clear('walker')
        self.settle_map(1.5)

    def test_3_a_cylinder_walking_at_the_robot(self):
        self.reach(0.0, 2.7)
        with self.lock:
            before = self.contacts_moving
            type(self).track = []
        radius, speed = 0.1, 0.2
        self.client.send_goal(make_goal(0.0, 1.5))
        self.wait(lambda: self.robot()[1] < 2.6, 20.0, 'the robot under way')
        # Head-on: it walks up the robot's line towards it, 0.9 m away when it appears.
        y_spawn = self.robot()[1] - 0.9
        t_spawn = self.place(request('oncoming', 0.0, y_spawn, 2 * radius, 2 * radius, 0.3, shape='cylinder',
                                     vy=speed))
        self.client.wait_for_result(rospy.Duration(60.0))
        state, text = self.client.get_state(), self.client.get_goal_status_text()
        with self.lock:
            contacts = self.contacts_moving - before
            track, type(self).track = type(self).track, None
        # The robot's velocity towards the cylinder whenever its footprint is within 0.05 m of it.
        towards, closest = [], math.inf
        for t, x, y, vx, vy in track:
            if t < t_spawn:
                continue
            cx, cy = 0.0, y_spawn + speed * (t - t_spawn)
            d = math.hypot(cx - x, cy - y)
            gap = d - radius - FOOTPRINT
            closest = min(closest, gap)
            if gap < 0.05 and d > 1e-6:
                towards.append((vx * (cx - x) + vy * (cy - y)) / d)
        print('[navigation] oncoming cylinder: %s "%s"; closest gap %.1f mm; towards it within 5 cm at most %.3f m/s '
              '(%d samples); contacts while moving %d'
              % (GoalStatus.to_string(state) if hasattr(GoalStatus, 'to_string') else state, text, 1e3 * closest,
                 max(towards, default=0.0), len(towards), contacts), flush=True)
        self.assertEqual(contacts, 0)
        # Pushed by it the robot may move away at up to its speed; towards it, no faster than the
        # integration's noise (1 cm/s).
        self.assertLessEqual(max(towards, default=0.0), 0.01)
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        self.clear('oncoming')
        self.settle_map(1.5)

    def test_4_a_box_dropped_on_the_way(self):
        x0, y0 = self.robot()
        self.reach(0.0, 1.3)
        with self.lock:
            before = self.contacts_moving
            n_plans = len(self.plans)
        self.client.send_goal(make_goal(0.0, 2.8))
        self.wait(lambda: self.robot()[1] > 1.45, 20.0, 'the robot under way')
        _, y = self.robot()
        near_edge = y + FOOTPRINT + 0.55
        # Low, so that the floor it hides ends 0.3 m short of the goal.
        t_drop = self.place(request('drop', 0.0, near_edge + 0.1, 0.2, 0.2, 0.08))
        self.client.wait_for_result(rospy.Duration(40.0))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        with self.lock:
            later = [p.header.stamp.to_sec() for p in self.plans[n_plans:] if p.header.stamp.to_sec() >= t_drop]
            contacts = self.contacts_moving - before
        self.assertTrue(later, 'no new plan after the drop')
        print('[navigation] box dropped %.2f m ahead at %.3f s: new plan at %.3f s (%.0f ms)'
              % (near_edge - y - FOOTPRINT, t_drop, later[0], 1e3 * (later[0] - t_drop)), flush=True)
        self.assertLessEqual(later[0] - t_drop, 0.2)
        self.assertEqual(contacts, 0)
        x1, y1 = self.robot()
        self.assertLess(math.hypot(x1 - 0.0, y1 - 2.8), 0.005)
        self.clear('drop')
        self.settle_map(1.5)

    def test_5_a_stale_map_stops_the_robot(self):
        self.reach(0.0, 1.3)
        self.client.send_goal(make_goal(0.3, 2.6))
        self.wait(lambda: self.robot()[1] > 1.5, 20.0, 'the robot under way')
        unload = rospy.ServiceProxy('/camera_manager/unload_nodelet', NodeletUnload)
        t_stop = rospy.get_time()
        self.assertTrue(unload(name='/obstacle_sensor').success)
        self.client.wait_for_result(rospy.Duration(10.0))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED, self.client.get_goal_status_text())
        self.assertIn('obstacle map stale', self.client.get_goal_status_text())
        with self.lock:
            last = self.last_moving
        print('[navigation] map stopped at %.3f s; last non-zero command %.3f s later'
              % (t_stop, last - t_stop), flush=True)
        # map_timeout from the last map (up to a frame before the unload), then the base's stop.
        self.assertLess(last - t_stop, 0.5 + 0.1)


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_navigation', Navigation)
