#!/usr/bin/env python3
"""make soak: one simulated hour of the whole system at sim_speed 0, sending goals round a
circuit through the /move_base action, and checking that nothing grows.

Every 5 % of the run it samples each node's resident memory (/proc/<pid>/status, pid from
the node's XML-RPC getPid), the simulator's real-time factor, the control loop's busy p99
and the tracker's max processing time from /diagnostics, and after every goal the pose
fusion's arrival - stamp of its last fix (the camera pipeline's latency, simulated time). It
passes when every goal succeeds and, between the first and the last quarter, memory grows by
less than 5 % + 4 MB per node, the real-time factor stays above 70 % of its early value, the
loop's busy p99 below 2x and the median latency within a frame period (wide bounds: this is a
2-core VM where other work comes and goes).
"""
import argparse
import math
import statistics
import sys
import threading
import time
import xmlrpc.client

import actionlib
import rosgraph
import rosnode
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal

CIRCUIT = [(0.40, 2.00, 0.0), (-0.40, 1.60, 1.57), (0.30, 2.60, -1.57), (0.00, 1.20, 0.0)]


def make_goal(x, y, yaw):
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = 'world'
    g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
    g.target_pose.pose.orientation.z = math.sin(yaw / 2.0)
    g.target_pose.pose.orientation.w = math.cos(yaw / 2.0)
    return g


def rss_mb(pid):
    with open('/proc/%d/status' % pid) as f:
        for line in f:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    return float('nan')


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--sim-seconds', type=float, default=3600.0)
    args = ap.parse_args()
    rospy.init_node('soak')
    diag = {}
    lock = threading.Lock()

    def on_diag(msg):
        with lock:
            for s in msg.status:
                diag[s.name] = dict((kv.key, kv.value) for kv in s.values)
    rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag)

    client = actionlib.SimpleActionClient('/move_base', MoveBaseAction)
    if not client.wait_for_server(rospy.Duration(60.0)):
        print('soak: no /move_base action server'); return 1
    master = rosgraph.Master('/soak')
    nodes = [n for n in rosnode.get_node_names() if n not in ('/rosout', '/soak')]
    pids = {}
    for n in nodes:
        try:
            code, _, pid = xmlrpc.client.ServerProxy(rosnode.get_api_uri(master, n)).getPid('/soak')
            if code == 1:
                pids[n] = pid
        except Exception:
            pass
    rospy.sleep(2.0)  # pose fresh

    samples = []  # (sim t, {node: rss}, rtf, busy_p99, tracker_max)
    delays = []   # the fusion's arrival - stamp of its last fix (s) after each goal: the pipeline's latency
    next_sample = 0.0
    t0_wall = time.monotonic()
    t0 = rospy.get_time()
    goals = ok = 0
    failures = []
    i = 0
    while not rospy.is_shutdown():
        t = rospy.get_time() - t0
        if t >= next_sample:
            with lock:
                loop = diag.get('control_loop: control_loop', {})
                tracker = next((v for k, v in diag.items() if 'tracker' in k), {})
            samples.append((t, {n: rss_mb(p) for n, p in pids.items()},
                            float(loop.get('real-time factor', 'nan')), float(loop.get('busy p99 (ms)', 'nan')),
                            float(tracker.get('max processing (ms)', 'nan'))))
            print('soak: %6.0f s simulated, %5.0f s wall, %d goals (%d ok), rtf %.1f' %
                  (t, time.monotonic() - t0_wall, goals, ok, samples[-1][2]), flush=True)
            next_sample += args.sim_seconds / 20.0
        if t >= args.sim_seconds:
            break
        with lock:
            key = 'arrival - stamp of the last fix (s)'  # the pose fusion's status
            delay = float(next((v[key] for v in diag.values() if key in v), 'nan'))
        if math.isfinite(delay):
            delays.append(delay)
        x, y, yaw = CIRCUIT[i % len(CIRCUIT)]
        i += 1
        client.send_goal(make_goal(x, y, yaw))
        goals += 1
        if not client.wait_for_result(rospy.Duration(30.0)):
            failures.append('goal %d (%.2f, %.2f) timed out' % (goals, x, y))
            client.cancel_goal()
        elif client.get_state() == actionlib.GoalStatus.SUCCEEDED:
            ok += 1
        else:
            failures.append('goal %d (%.2f, %.2f): %s' % (goals, x, y, client.get_goal_status_text()))

    if len(samples) < 8:
        print('soak: too few samples'); return 1
    q = max(1, len(samples) // 4)
    early, late = samples[1:1 + q], samples[-q:]  # skip the start-up sample
    problems = list(failures)
    print('\nsoak: %.0f s simulated in %.0f s wall; %d goals, %d succeeded' %
          (samples[-1][0], time.monotonic() - t0_wall, goals, ok))
    print('%-28s %10s %10s' % ('node', 'early MB', 'late MB'))
    for n in sorted(pids):
        e = max(s[1][n] for s in early)
        l = max(s[1][n] for s in late)
        print('%-28s %10.1f %10.1f' % (n, e, l))
        if l > e * 1.05 + 4.0:
            problems.append('%s grew from %.1f to %.1f MB' % (n, e, l))
    mean = lambda xs: sum(xs) / len(xs)
    rtf_e, rtf_l = mean([s[2] for s in early]), mean([s[2] for s in late])
    busy_e, busy_l = mean([s[3] for s in early]), mean([s[3] for s in late])
    trk_e, trk_l = early[-1][4], late[-1][4]
    print('real-time factor: early %.1f, late %.1f' % (rtf_e, rtf_l))
    print('control loop busy p99: early %.3f ms, late %.3f ms' % (busy_e, busy_l))
    print('tracker max processing: early %.2f ms, late %.2f ms' % (trk_e, trk_l))
    # Latency, camera image stamp -> fix in the fusion, in simulated time: one sample a goal.
    qd = max(1, len(delays) // 4)
    if len(delays) >= 8:
        lat_e, lat_l = statistics.median(delays[1:1 + qd]), statistics.median(delays[-qd:])
        print('camera -> fusion latency (simulated), median: early %.1f ms, late %.1f ms (%d samples)' %
              (lat_e * 1e3, lat_l * 1e3, len(delays)))
        # A frame period (33 ms) of slack: at full speed a few ms of wall time are tens of
        # simulated ms, and the VM's load comes and goes.
        if lat_l > lat_e + 1.0 / 30.0:
            problems.append('camera -> fusion latency rose from %.1f to %.1f ms' % (lat_e * 1e3, lat_l * 1e3))
    else:
        problems.append('too few latency samples (%d): no pose fusion diagnostics?' % len(delays))
    if rtf_l < 0.7 * rtf_e:
        problems.append('real-time factor fell from %.1f to %.1f' % (rtf_e, rtf_l))
    if busy_l > 2.0 * busy_e + 0.05:
        problems.append('control loop busy p99 rose from %.3f to %.3f ms' % (busy_e, busy_l))
    for p in problems[:20]:
        print('soak: FAIL: ' + p)
    # Where the simulator's wall time went: waiting for each lockstep client (not judged).
    with lock:
        loop = diag.get('control_loop: control_loop', {})
    prefix = 'wall time waited for '
    waited = dict((k[len(prefix):-4], float(v)) for k, v in loop.items() if k.startswith(prefix))
    total = sum(waited.values()) or float('nan')
    print('simulator waiting for lockstep clients: %.0f %% of its wall time at the end; of all its waiting, %s' % (
        100.0 * float(loop.get('share of wall time waiting for lockstep clients', 'nan')),
        ', '.join('%s %.0f s (%.0f %%)' % (n, w, 100.0 * w / total) for n, w in sorted(waited.items()))))
    print('soak: %s' % ('passed' if not problems else 'failed (%d problems)' % len(problems)))
    return 0 if not problems else 1


if __name__ == '__main__':
    sys.exit(main())
