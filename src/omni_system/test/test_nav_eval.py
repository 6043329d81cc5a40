#!/usr/bin/env python3
"""rostest: goals planned round seeded random layouts, judged against the truth.

Each layout: 2-6 boxes and cylinders (sides 0.08-0.35 m, heights 0.05-0.6 m) clear of the
robot, spawned where the robot stands. "Reachable" and "shortest" come from the truth: blocked
are the true footprints and the floor they hide from the true camera, grown by the footprint
radius and the safety margin (omni_system.obstacle_eval.blocked_polygon, grow); the goal is drawn
uniformly over the workspace's free floor reachable from the robot, at least 0.3 m away (the
exact visibility-graph distance is finite); a layout where less than 25 % of the workspace is
reachable is drawn again. Judged: the goal reached (SUCCEEDED, within 5 mm and 1 deg of it),
no contact while the robot moves, the smallest clearance between the robot's footprint and any
obstacle >= 0.02 m, and the length driven <= 1.10 x the shortest. Prints one line per layout and
the totals.
"""
import math
import random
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

FOOTPRINT, MARGIN = 0.1724, 0.05
WORKSPACE = ((-0.7, 0.7), (1.0, 3.0))
STOP_WINDOW = 0.4


RES = 0.02
CELLS = (int(round((WORKSPACE[0][1] - WORKSPACE[0][0]) / RES)), int(round((WORKSPACE[1][1] - WORKSPACE[1][0]) / RES)))


def reachable_cells(robot, grown):
    """Cell centres of the workspace (2 cm) the robot's centre reaches from `robot` round `grown`."""
    nx, ny = CELLS
    xs = WORKSPACE[0][0] + (np.arange(nx) + 0.5) * RES
    ys = WORKSPACE[1][0] + (np.arange(ny) + 0.5) * RES
    free = np.ones((nx, ny), bool)
    for g in grown:
        for i, x in enumerate(xs):
            col = [inside(g, (x, y)) for y in ys]
            free[i] &= ~np.array(col)
    start = (min(nx - 1, max(0, int((robot[0] - WORKSPACE[0][0]) / RES))),
             min(ny - 1, max(0, int((robot[1] - WORKSPACE[1][0]) / RES))))
    seen = np.zeros_like(free)
    stack = [start]
    seen[start] = True
    out = []
    while stack:
        i, j = stack.pop()
        if free[i, j]:
            out.append((float(xs[i]), float(ys[j])))
        for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            a, b = i + di, j + dj
            if 0 <= a < nx and 0 <= b < ny and not seen[a, b] and free[a, b]:
                seen[a, b] = True
                stack.append((a, b))
    return out


def inside(poly, p):
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        if (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) < 0:
            return False
    return True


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
        camera = (0.0, 0.0, 1.83)
        rows, failures = [], []
        for seed in seeds:
            with lock:
                p = state['truth'].pose.pose.position
            robot = (p.x, p.y)
            rng = random.Random(1000 + seed)
            for attempt in range(50):
                layout = ev.random_layout(seed * 100 + attempt, robot, (0.5, 0.45, 0.4), count=rng.randint(2, 6))
                grown = [ev.grow(ev.blocked_polygon(o, camera), FOOTPRINT + MARGIN, sides=24) for o in layout]
                reachable = reachable_cells(robot, grown)
                share = len(reachable) / float(CELLS[0] * CELLS[1])
                if share < 0.25:
                    continue
                cells = [c for c in reachable if math.hypot(c[0] - robot[0], c[1] - robot[1]) >= 0.3]
                if not cells:
                    continue
                goal = rng.choice(cells)
                shortest = ev.shortest_path(robot, goal, grown)
                if shortest < math.inf:
                    break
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
            print('layout %d: %d obstacles, %.0f %% reachable; goal (%.2f, %.2f): %s; %.1f mm off; driven %.3f m, '
                  'shortest %.3f m (%.3f x); clearance %.1f mm; contacts %d%s'
                  % (seed, len(layout), 100 * share, goal[0], goal[1], GoalStatus.to_string(status) if hasattr(
                      GoalStatus, 'to_string') else status, 1e3 * err, driven, shortest, driven / max(shortest, 1e-9),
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
