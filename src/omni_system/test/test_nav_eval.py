#!/usr/bin/env python3
"""rostest: goals planned round seeded random layouts, judged against the truth.

Each layout starts from the same pose, START (the robot drives back there on the empty floor
first), so a layout means the same alone as in any run. It holds 2-6 boxes and cylinders (sides
0.08-0.35 m, heights 0.05-0.6 m) clear of the robot. "Reachable" and "shortest" come from the
truth: blocked are the true footprints and the floor they hide from the true camera, grown by the
footprint radius and the safety margin (omni_system.obstacle_eval.nav_layout); the goal is drawn
uniformly over the workspace's free floor reachable from the start, at least 0.3 m away (the exact
visibility-graph distance is finite); a layout where less than 25 % of the workspace is reachable
is drawn again. Judged: the goal reached (SUCCEEDED, within 5 mm and 1 deg of it), no contact
while the robot moves, the smallest clearance between the robot's footprint and any obstacle
>= 0.02 m, and the length driven <= 1.10 x the shortest. Prints one line per layout and the
totals.
"""
import math
import threading
import unittest

import numpy as np
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from omni_msgs.srv import RemoveObstacle, SpawnObstacle, SpawnObstacleRequest
from std_msgs.msg import UInt32
from visualization_msgs.msg import MarkerArray

from omni_system import obstacle_eval as ev
from omni_system.sim_client import make_goal, move_base_client, yaw_of

FOOTPRINT = ev.FOOTPRINT_RADIUS
STOP_WINDOW = 0.4
# sim.launch's start pose: every layout is drawn from it and starts there.
START = (0.0, 1.2, 0.0)


def clearance(x, y, ob):
    c, s = math.cos(ob.yaw), math.sin(ob.yaw)
    dx, dy = x - ob.x, y - ob.y
    if ob.shape == 'cylinder':
        return math.hypot(dx, dy) - 0.5 * ob.size_x - FOOTPRINT
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    return math.hypot(max(abs(lx) - 0.5 * ob.size_x, 0.0), max(abs(ly) - 0.5 * ob.size_y, 0.0)) - FOOTPRINT


class NavEval(unittest.TestCase):
    def test_layouts(self):
        rospy.init_node('test_nav_eval')
        text = str(rospy.get_param('~seeds'))
        if '-' in text:
            a, b = (int(v) for v in text.split('-'))
            seeds = list(range(a, b + 1))
        else:
            seeds = [int(v) for v in text.split(',')]
        lock = threading.RLock()
        state = {'truth': None, 'collisions': None, 'moving_contacts': 0, 'last_moving': -1.0, 'markers': 0,
                 'maps': 0}

        def on_truth(m):
            with lock:
                state['truth'] = m
                if state.get('track') is not None:
                    p = m.pose.pose.position
                    state['track'].append((p.x, p.y))

        def on_collisions(m):
            with lock:
                if state['collisions'] is not None and m.data > state['collisions'] and \
                        rospy.get_time() - state['last_moving'] <= STOP_WINDOW:
                    state['moving_contacts'] += m.data - state['collisions']
                state['collisions'] = m.data

        def on_cmd(m):
            if abs(m.linear.x) + abs(m.linear.y) + abs(m.angular.z) > 1e-9:
                with lock:
                    state['last_moving'] = rospy.get_time()

        def on_markers(m):
            with lock:
                state['markers'] += 1

        def on_map(m):
            with lock:
                state['maps'] += 1

        rospy.Subscriber('/sim/ground_truth', Odometry, on_truth, queue_size=200)
        rospy.Subscriber('/sim/collisions', UInt32, on_collisions, queue_size=10)
        rospy.Subscriber('/cmd_vel', Twist, on_cmd, queue_size=100)
        rospy.Subscriber('/sim/obstacles', MarkerArray, on_markers, queue_size=10)
        rospy.Subscriber('/omni_vision/obstacles', OccupancyGrid, on_map, queue_size=2)
        rospy.wait_for_service('/sim/spawn_obstacle', 60)
        spawn = rospy.ServiceProxy('/sim/spawn_obstacle', SpawnObstacle)
        remove = rospy.ServiceProxy('/sim/remove_obstacle', RemoveObstacle)
        client = move_base_client()

        def wait(pred, timeout, what):
            end = rospy.get_time() + timeout
            while not rospy.is_shutdown() and rospy.get_time() < end:
                with lock:
                    if pred():
                        return
                rospy.sleep(0.02)
            self.fail('timed out waiting for ' + what)

        wait(lambda: state['truth'] is not None and state['maps'] > 5, 60.0, 'the first maps')
        rows, failures = [], []
        for seed in seeds:
            with lock:
                q = state['truth'].pose.pose
            if math.hypot(q.position.x - START[0], q.position.y - START[1]) > 0.005 or \
                    abs(math.remainder(yaw_of(q.orientation) - START[2], 2 * math.pi)) > math.radians(1.0):
                client.send_goal(make_goal(*START))
                client.wait_for_result(rospy.Duration(60.0))
                self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED,
                                 'back to the start before layout %d: %s' % (seed, client.get_goal_status_text()))
                rospy.sleep(0.3)
            with lock:
                p = state['truth'].pose.pose.position
            layout, grown, share, goal, _ = ev.nav_layout(seed, START[:2])
            # Measured from where the robot stands, within 5 mm of the start.
            shortest = ev.shortest_path((p.x, p.y), goal, grown)
            for o in layout:
                res = spawn(SpawnObstacleRequest(**o.request()))
                self.assertTrue(res.success, res.message)
            with lock:
                n_maps = state['maps']
            wait(lambda: state['maps'] >= n_maps + 10, 20.0, 'maps of the layout')
            with lock:
                contacts_before = state['moving_contacts']
                state['track'] = []
            client.send_goal(make_goal(goal[0], goal[1]))
            client.wait_for_result(rospy.Duration(60.0))
            status, text = client.get_state(), client.get_goal_status_text()
            rospy.sleep(0.3)
            with lock:
                track = list(state['track'])
                state['track'] = None
                contacts = state['moving_contacts'] - contacts_before
                q = state['truth'].pose.pose
            err = math.hypot(q.position.x - goal[0], q.position.y - goal[1])
            yaw_err = abs(math.degrees(math.remainder(yaw_of(q.orientation), 2 * math.pi)))
            driven = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(track, track[1:]))
            least = min((clearance(x, y, o) for x, y in track for o in layout), default=math.inf)
            ok = status == GoalStatus.SUCCEEDED and err <= 0.005 and yaw_err <= 1.0 and contacts == 0 and \
                least >= 0.02 and driven <= 1.10 * shortest
            row = (seed, len(layout), share, status == GoalStatus.SUCCEEDED, err, driven / max(shortest, 1e-9), least,
                   contacts)
            rows.append(row)
            print('layout %d: %d obstacles, %.0f %% reachable; goal (%.2f, %.2f): %s; %.1f mm, %.2f deg off; driven %.3f m, '
                  'shortest %.3f m (%.3f x); clearance %.1f mm; contacts %d%s'
                  % (seed, len(layout), 100 * share, goal[0], goal[1], GoalStatus.to_string(status) if hasattr(
                      GoalStatus, 'to_string') else status, 1e3 * err, yaw_err, driven, shortest, driven / max(shortest, 1e-9),
                     1e3 * least, contacts, '' if ok else ' FAILED: ' + text), flush=True)
            if not ok:
                failures.append(seed)
            for o in layout:
                remove(name=o.name)
            with lock:
                n_maps = state['maps']
            wait(lambda: state['maps'] >= n_maps + 20, 20.0, 'maps without the layout')
        succeeded = [r for r in rows if r[3]]
        print('total: %d layouts, %d reached (%.0f %%); length ratio %.3f mean, %.3f at worst; clearance %.1f mm at '
              'least; contacts while moving %d'
              % (len(rows), len(succeeded), 100.0 * len(succeeded) / max(1, len(rows)),
                 np.mean([r[5] for r in succeeded]) if succeeded else float('nan'),
                 max([r[5] for r in succeeded], default=float('nan')),
                 1e3 * min([r[6] for r in rows], default=float('nan')), sum(r[7] for r in rows)), flush=True)
        self.assertEqual(failures, [])


if __name__ == '__main__':
    rostest.rosrun('omni_system', 'test_nav_eval', NavEval)
