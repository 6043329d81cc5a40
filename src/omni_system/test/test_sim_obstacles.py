#!/usr/bin/env python3
"""rostest: obstacles in the simulated world (sim.launch, robot at (0, 1.2), sim_speed 2).

- The launch's file (omni_sim/config/obstacles_example.yaml) is placed at obstacles_at 0.5 s
  and shown on the latched /sim/obstacles.
- /sim/spawn_obstacle places, moves (same name) and refuses an overlap with the robot, naming
  it; /sim/remove_obstacle removes and refuses an unknown name.
- A path (follow_path, unplanned) through a box: the robot's tyres (0.165 m from its centre) stop at the box's face,
  /sim/collisions counts one onset, and the follower gives up (ABORTED: too far behind).
- /sim/light 0.7 dims the camera's image to 0.7 of its mean (within 2 grey levels).
- A box between the camera and the markers: after the next frames the tracker publishes no
  pose (a pose it did publish is within 5 mm of the truth).
"""
import threading
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry, Path
from omni_msgs.msg import FollowPathAction, FollowPathGoal
from omni_msgs.srv import RemoveObstacle, SpawnObstacle, SpawnObstacleRequest
from sensor_msgs.msg import Image
from std_msgs.msg import Float64, UInt32
from visualization_msgs.msg import Marker, MarkerArray

from omni_system.sim_client import make_goal

TYRE_REACH = 0.165  # m: wheel hub 0.15 m out, tyre 0.03 m wide (omni.urdf)


def request(name, x, y, size_x=0.2, size_y=0.2, height=0.3, shape='box', rgb=(), vx=0.0, vy=0.0, yaw=0.0):
    return SpawnObstacleRequest(name=name, shape=shape, x=x, y=y, yaw=yaw, size_x=size_x, size_y=size_y,
                                height=height, rgb=list(rgb), vx=vx, vy=vy)


class SimObstacles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_sim_obstacles')
        cls.lock = threading.Lock()
        cls.markers = None
        cls.collisions = None
        cls.truth = None
        cls.poses = []
        cls.image_means = []
        rospy.Subscriber('/sim/obstacles', MarkerArray, cls.on_markers, queue_size=10)
        rospy.Subscriber('/sim/collisions', UInt32, cls.on_collisions, queue_size=10)
        rospy.Subscriber('/sim/ground_truth', Odometry, cls.on_truth, queue_size=10)
        rospy.Subscriber('/omni_vision/pose', PoseWithCovarianceStamped, cls.on_pose, queue_size=100)
        rospy.Subscriber('/camera/image_raw', Image, cls.on_image, queue_size=5)
        cls.light_pub = rospy.Publisher('/sim/light', Float64, queue_size=1, latch=True)
        rospy.wait_for_service('/sim/spawn_obstacle', 30)
        cls.spawn = rospy.ServiceProxy('/sim/spawn_obstacle', SpawnObstacle)
        cls.remove = rospy.ServiceProxy('/sim/remove_obstacle', RemoveObstacle)

    @classmethod
    def on_markers(cls, msg):
        with cls.lock:
            cls.markers = {m.text: m for m in msg.markers if m.ns == 'obstacle_names'}, \
                {m.id: m for m in msg.markers if m.ns == 'obstacles'}

    @classmethod
    def on_collisions(cls, msg):
        with cls.lock:
            cls.collisions = msg.data

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth = msg

    @classmethod
    def on_pose(cls, msg):
        with cls.lock:
            cls.poses.append((rospy.Time.now().to_sec(), msg.header.stamp.to_sec(), msg.pose.pose.position.x,
                              msg.pose.pose.position.y))

    @classmethod
    def on_image(cls, msg):
        a = np.frombuffer(msg.data, np.uint8)
        with cls.lock:
            cls.image_means.append((msg.header.stamp.to_sec(), float(a.mean())))

    def wait(self, predicate, timeout, what):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            with self.lock:
                if predicate():
                    return
            rospy.sleep(0.05)
        self.fail('timed out waiting for ' + what)

    def names(self):
        return set(self.markers[0].keys()) if self.markers else set()

    def robot(self):
        p = self.truth.pose.pose.position
        return p.x, p.y

    def test_1_launch_file_spawn_move_remove(self):
        self.wait(lambda: {'crate', 'bin', 'stool'} <= self.names(), 20.0, "the launch's obstacles")
        with self.lock:
            crate = self.markers[1][list(self.markers[0]).index('crate')]
        self.assertEqual(crate.type, Marker.CUBE)
        self.assertAlmostEqual(crate.pose.position.x, 0.45, places=6)
        self.assertAlmostEqual(crate.scale.z, 0.30, places=6)

        res = self.spawn(request('block', 0.0, 1.3))
        self.assertFalse(res.success)
        self.assertIn('overlap the robot', res.message)
        res = self.spawn(request('block', 0.0, 1.3, shape='pyramid'))
        self.assertFalse(res.success)
        self.assertIn('pyramid', res.message)
        res = self.spawn(request('block', 0.5, 1.8, vx=0.3))
        self.assertFalse(res.success)
        self.assertIn('speed', res.message)

        self.assertTrue(self.spawn(request('block', 0.5, 1.8)).success)
        self.wait(lambda: 'block' in self.names(), 5.0, 'the new obstacle')
        res = self.spawn(request('block', -0.5, 2.0, size_x=0.3, height=0.5, rgb=(0.1, 0.8, 0.2)))
        self.assertTrue(res.success, res.message)
        self.assertIn('moved', res.message)
        self.wait(lambda: abs(self.markers[0]['block'].pose.position.x + 0.5) < 1e-6, 5.0, 'the moved obstacle')
        self.assertTrue(self.remove(name='block').success)
        self.wait(lambda: 'block' not in self.names(), 5.0, 'the removal')
        res = self.remove(name='block')
        self.assertFalse(res.success)
        self.assertIn("no obstacle 'block'", res.message)

    def test_2_push_into_a_box_counts_one_collision(self):
        self.wait(lambda: self.collisions is not None and self.truth is not None, 10.0, '/sim/collisions')
        self.assertEqual(self.collisions, 0)
        x0, y0 = self.robot()
        self.assertTrue(self.spawn(request('wall', x0 + 0.45, y0, size_x=0.2, size_y=0.4)).success)
        face = x0 + 0.35
        # Through the path action unplanned: a planned goal would go round the wall, or be
        # refused once the map shows it.
        client = actionlib.SimpleActionClient('/omni_control/follow_path', FollowPathAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        path = Path()
        path.header.frame_id = 'world'
        path.poses = [make_goal(x0 + 0.6, y0).target_pose]
        client.send_goal(FollowPathGoal(path=path, max_speed=0.0, plan=False))
        client.wait_for_result(rospy.Duration(20.0))
        self.assertEqual(client.get_state(), GoalStatus.ABORTED, client.get_goal_status_text())
        with self.lock:
            x, _ = self.robot()
            count = self.collisions
        self.assertEqual(count, 1)
        self.assertLessEqual(x, face - TYRE_REACH + 0.005)
        self.assertGreaterEqual(x, face - TYRE_REACH - 0.03)
        self.assertTrue(self.remove(name='wall').success)

    def test_3_light_changes_at_run_time(self):
        self.wait(lambda: len(self.image_means) > 3, 10.0, 'images')
        with self.lock:
            before = self.image_means[-1][1]
            t_set = self.image_means[-1][0]
        self.light_pub.publish(Float64(0.7))
        self.wait(lambda: self.image_means[-1][0] > t_set + 0.5, 10.0, 'images after the light change')
        with self.lock:
            after = self.image_means[-1][1]
        self.assertAlmostEqual(after, 0.7 * before, delta=2.0)
        self.light_pub.publish(Float64(1.0))

    def test_4_an_obstacle_hiding_the_markers_leaves_no_pose(self):
        self.wait(lambda: self.poses and self.truth is not None, 10.0, 'tracked poses')
        with self.lock:
            x0, y0 = self.robot()
        # On the line of sight to the markers (0.2 m up), 80 % of the way from the camera
        # (0, 0, 1.83): at y0 * 0.8 and 0.53 m up; a box 0.6 m tall, 0.3 m wide, clear of the tyres.
        res = self.spawn(request('screen', x0, 0.8 * y0 + 0.05 * (1 - 0.8), size_x=0.3, size_y=0.1, height=0.6))
        self.assertTrue(res.success, res.message)
        t_spawn = rospy.Time.now().to_sec()
        rospy.sleep(2.0)
        with self.lock:
            late = [p for p in self.poses if p[0] > t_spawn + 0.5]
            x, y = self.robot()
            all_after = [p for p in self.poses if p[0] > t_spawn]
        self.assertEqual(late, [], 'the tracker still reports a pose behind the screen')
        for p in all_after:
            self.assertLess(np.hypot(p[2] - x, p[3] - y), 0.005)
        self.assertTrue(self.remove(name='screen').success)
        self.wait(lambda: self.poses[-1][0] > rospy.Time.now().to_sec() - 0.5, 10.0, 'poses again')


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_sim_obstacles', SimObstacles)
