#!/usr/bin/env python3
"""The monitor of `make demo-obstacle`: the seed run with a box midway on the seed line.

It waits for the obstacle map, sends the seed goal (0.40, 2.00) to /move_base and, when the
follower refuses it (the box's inflated footprint and hidden floor reach it), sends the nearest
free pose the refusal names, as a user would. It records the ground truth and the plan, then
prints the final errors and time as `make demo` does, the length driven against the exact
shortest path at the same inflation (truth: the box's footprint and the floor it hides from the
true camera, grown by the footprint radius and the safety margin), and the smallest clearance
between the robot's footprint and the box. Writes a plot and result.txt into output_dir.
"""
import math
import os
import re
import threading

import actionlib
import rospy
import yaml
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from std_msgs.msg import UInt32

from omni_system import obstacle_eval as ev
from omni_system.sim_client import make_goal


def say(text):
    print('obstacle demo: ' + text, flush=True)


def main():
    rospy.init_node('obstacle_demo')
    g = lambda name, default: rospy.get_param('~' + name, default)  # noqa: E731
    goal = (float(g('goal_x', 0.4)), float(g('goal_y', 2.0)), float(g('goal_yaw', 0.0)))
    out_dir = os.path.abspath(g('output_dir', '') or os.path.join(os.getcwd(), 'output', 'demo_obstacle'))
    footprint = float(g('footprint_radius', 0.1724))
    margin = float(rospy.get_param('/follower/navigation/safety_margin', 0.05))
    with open(g('obstacles', '')) as f:
        boxes = [ev.Obstacle(o['name'], o.get('shape', 'box'), o['x'], o['y'], o.get('yaw', 0.0), o['size_x'],
                             o.get('size_y', o['size_x']), o['height'], o.get('rgb', (0.5, 0.5, 0.5)))
                 for o in yaml.safe_load(f)]
    os.makedirs(out_dir, exist_ok=True)
    lock = threading.Lock()
    truth, plans, collisions = [], [], [0]

    def on_truth(m):
        p = m.pose.pose.position
        with lock:
            truth.append((m.header.stamp.to_sec(), p.x, p.y, 2 * math.atan2(m.pose.pose.orientation.z, m.pose.pose.orientation.w)))

    def on_plan(m):
        with lock:
            plans.append([(q.pose.position.x, q.pose.position.y) for q in m.poses])

    def on_collisions(m):
        with lock:
            collisions[0] = m.data

    rospy.Subscriber('/sim/ground_truth', Odometry, on_truth, queue_size=500)
    rospy.Subscriber('/omni_control/global_plan', Path, on_plan, queue_size=10)
    rospy.Subscriber('/sim/collisions', UInt32, on_collisions, queue_size=10)
    client = actionlib.SimpleActionClient('/move_base', MoveBaseAction)
    client.wait_for_server()
    rospy.wait_for_message('/omni_vision/obstacles', OccupancyGrid)
    # The launch's box is placed once the floor is learned; a few maps later it is in.
    while not rospy.is_shutdown() and rospy.get_time() < float(rospy.get_param('/control_loop/obstacles_at', 2.0)) + 0.5:
        rospy.sleep(0.05)
    result = 'failed: no result'
    target = goal
    client.send_goal(make_goal(*goal))
    client.wait_for_result(rospy.Duration(30.0))
    text = client.get_goal_status_text()
    if client.get_state() == GoalStatus.REJECTED:
        say('the seed goal (%.2f, %.2f) is refused: %s' % (goal[0], goal[1], text))
        m = re.search(r'nearest free pose is \(([-0-9.]+), ([-0-9.]+), yaw ([-0-9.]+)\)', text)
        if not m:
            result = 'failed: refused without a nearest free pose: ' + text
            target = None
        else:
            target = (float(m.group(1)), float(m.group(2)), goal[2])
            say('driving to the nearest free pose (%.3f, %.3f) instead' % target[:2])
    if target is not None:
        with lock:
            t_start = truth[-1][0] if truth else rospy.get_time()
        if target is not goal:
            client.send_goal(make_goal(*target))
            client.wait_for_result(rospy.Duration(40.0))
        t_end = rospy.get_time()
        rospy.sleep(0.5)
        with lock:
            track = [s for s in truth if s[0] >= t_start]
            final = truth[-1]
            plan = plans[-1] if plans else []
        state = client.get_state()
        err = math.hypot(final[1] - target[0], final[2] - target[1])
        yaw_err = abs(math.remainder(final[3] - target[2], 2 * math.pi))
        moving = [s for s in track if s[0] <= t_end]
        driven = sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(moving, moving[1:]))
        camera = (0.0, 0.0, float(rospy.get_param('/sim_camera/true_camera_height', 1.83)))
        grown = [ev.grow(ev.blocked_polygon(b, camera), footprint + margin) for b in boxes]
        shortest = ev.shortest_path(track[0][1:3], target[:2], grown)
        clearance = min(min(ev_distance_to_box(s[1], s[2], b) for b in boxes) for s in track) - footprint
        t_reach = next((s[0] for s in track if math.hypot(s[1] - target[0], s[2] - target[1]) < 0.005), t_end)
        say('%s: %s' % (GoalStatus.to_string(state) if hasattr(GoalStatus, 'to_string') else state, client.get_goal_status_text()))
        say('ended %.1f mm and %.2f deg from (%.3f, %.3f); %.2f s from the start to within 5 mm'
            % (1e3 * err, math.degrees(yaw_err), target[0], target[1], t_reach - track[0][0]))
        say('driven %.3f m against the shortest %.3f m at the same inflation (%.3f x); smallest clearance %.1f mm; '
            'contacts %d' % (driven, shortest, driven / shortest, 1e3 * clearance, collisions[0]))
        ok = state == GoalStatus.SUCCEEDED and err <= 0.005 and collisions[0] == 0
        result = 'reached' if ok else 'failed: %s, %.1f mm off, %d contacts' % (client.get_goal_status_text(), 1e3 * err,
                                                                              collisions[0])
        plot(os.path.join(out_dir, 'demo_obstacle.png'), track, plan, boxes, grown, goal, target, driven, shortest,
             clearance)
    with open(os.path.join(out_dir, 'result.txt'), 'w') as f:
        f.write('status: %s\n' % result)
    say('status: ' + result)
    rospy.signal_shutdown('done')


def ev_distance_to_box(x, y, b):
    c, s = math.cos(b.yaw), math.sin(b.yaw)
    dx, dy = x - b.x, y - b.y
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    if b.shape == 'cylinder':
        return max(0.0, math.hypot(dx, dy) - 0.5 * b.size_x)
    return math.hypot(max(abs(lx) - 0.5 * b.size_x, 0.0), max(abs(ly) - 0.5 * b.size_y, 0.0))


def plot(path, track, plan, boxes, grown, goal, target, driven, shortest, clearance):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 8))
    for b, poly in zip(boxes, grown):
        ax.fill(*zip(*ev.blocked_polygon(b, (0, 0, 1.83))), color='0.35', label='box and the floor it hides')
        ax.fill(*zip(*poly), color='orange', alpha=0.25, label='grown by footprint + margin')
    if plan:
        ax.plot([p[0] for p in plan], [p[1] for p in plan], 'b--', lw=1.5, label='global plan')
    ax.plot([s[1] for s in track], [s[2] for s in track], 'r-', lw=1.2, label='ground truth')
    ax.plot(track[0][1], track[0][2], 'ko', ms=7, label='start')
    ax.plot(goal[0], goal[1], 'kx', ms=10, mew=2, label='seed goal (refused)' if target != goal else 'goal')
    if target != goal:
        ax.plot(target[0], target[1], 'g*', ms=14, label='nearest free pose (driven to)')
    ax.set_aspect('equal')
    ax.set_xlabel('x (m, world)')
    ax.set_ylabel('y (m, world)')
    ax.set_title('make demo-obstacle: driven %.3f m, shortest %.3f m (%.3f x), clearance %.1f mm'
                 % (driven, shortest, driven / shortest, 1e3 * clearance), fontsize=10)
    handles, labels = ax.get_legend_handles_labels()
    seen = {}
    for h, l in zip(handles, labels):
        seen.setdefault(l, h)
    ax.legend(seen.values(), seen.keys(), fontsize=8, loc='upper left')
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == '__main__':
    main()
