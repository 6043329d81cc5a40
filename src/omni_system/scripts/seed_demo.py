#!/usr/bin/env python3
"""The monitor of `make demo`: the paper's seed experiment on the whole simulated system.

It lives in omni_system (the system-level package) rather than in omni_control because it
watches every part at once: the simulator's ground truth, the camera's fixes, the fusion, the
follower. It is a lockstep client of the simulator (`/sim/sync`) only to hold simulated time at
its start until the rosbag recorder is connected, then it lets the simulation run freely and
only listens, so it does not slow the run it measures.

It prints progress (distance to the goal, the follower's phase) every `progress_period`
simulated seconds, then the final position and yaw error against /sim/ground_truth, the
largest distance from the start -> goal line and the real-time factor; writes a PNG plot and a
rosbag into `output_dir` and `result.txt` there (`status: reached` or `status: failed: ...`),
and exits 0 when the goal was reached.
"""
import os
import signal
import subprocess
import sys
import time

import rosgraph
import rospkg
import rospy

from omni_system.run_record import RunRecord, plot_run
from omni_system.sim_client import SimClient

# Recorded by default: everything needed to replay and re-analyse the run, not raw images
# (320x240x3 at 30 fps would be 7 MB per simulated second). `bag_images` adds them.
BAG_TOPICS = ['/sim/ground_truth', '/odom', '/cmd_vel', '/teleop/cmd_vel', '/joint_states',
              '/omni_vision/pose', '/omni_control/pose', '/omni_control/planned_path',
              '/omni_control/actual_path', '/move_base/status', '/move_base/feedback', '/move_base/result',
              '/diagnostics', '/tf', '/tf_static', '/camera/camera_info', '/rosout']
IMAGE_TOPICS = ['/camera/image_raw']


def say(text):
    print('seed demo: ' + text, flush=True)


def subscribed(node, topic):
    try:
        _, subs, _ = rosgraph.Master('/seed_demo').getSystemState()
    except Exception:  # noqa: BLE001 (the master is going away)
        return False
    return any(t == topic and node in nodes for t, nodes in subs)


class Demo:
    def __init__(self):
        g = lambda name, default: rospy.get_param('~' + name, default)  # noqa: E731
        self.start = (float(g('start_x', 0.0)), float(g('start_y', 1.2)), float(g('start_yaw', 0.0)))
        self.goal = (float(g('goal_x', 0.4)), float(g('goal_y', 2.0)), float(g('goal_yaw', 0.0)))
        # Not beside the launch file: installed, that is share/, which may be read-only.
        self.output_dir = os.path.abspath(g('output_dir', '') or os.path.join(rospkg.get_ros_home(), 'omni_demo'))
        self.bag = bool(g('bag', True))
        self.bag_images = bool(g('bag_images', False))
        self.timeout = float(g('timeout', 20.0))          # simulated s from the start to the goal
        self.wall_timeout = float(g('wall_timeout', 300.0))
        self.settle = float(g('settle', 0.5))             # simulated s at rest after SUCCEEDED
        self.progress_period = float(g('progress_period', 0.25))
        self.hold = float(g('hold', 0.0))                 # wall s to keep rviz open at the end
        self.sim_speed = g('sim_speed', '?')
        os.makedirs(self.output_dir, exist_ok=True)
        self.png = os.path.join(self.output_dir, 'seed_run.png')
        self.bag_path = os.path.join(self.output_dir, 'seed_run.bag')
        self.result_path = os.path.join(self.output_dir, 'result.txt')
        for stale in (self.png, self.bag_path, self.bag_path + '.active', self.result_path):
            if os.path.exists(stale):
                os.unlink(stale)
        self.recorder = None
        self.t_end = None

    def start_bag(self):
        topics = BAG_TOPICS + (IMAGE_TOPICS if self.bag_images else [])
        self.recorder = subprocess.Popen(['rosbag', 'record', '--quiet', '-O', self.bag_path,
                                          '__name:=seed_demo_bag'] + topics,
                                         stdout=subprocess.DEVNULL, start_new_session=True)
        wall_end = time.monotonic() + 30.0
        while not subscribed('/seed_demo_bag', '/sim/ground_truth'):
            if time.monotonic() > wall_end or self.recorder.poll() is not None:
                raise RuntimeError('rosbag record did not start')
            time.sleep(0.05)
        time.sleep(1.0)  # registered; give its connections to the publishers time to form

    def stop_bag(self):
        if self.recorder is None:
            return None
        if self.recorder.poll() is None:
            os.killpg(self.recorder.pid, signal.SIGINT)  # rosbag closes the bag on SIGINT
            try:
                self.recorder.wait(30.0)
            except subprocess.TimeoutExpired:
                os.killpg(self.recorder.pid, signal.SIGKILL)
                self.recorder.wait()
        return self.bag_path if os.path.exists(self.bag_path) else None

    def run(self):
        rec = RunRecord(self.start, self.goal)
        self.rec = rec
        if self.bag:
            self.start_bag()
        client = SimClient()
        client.register(until=0.01)
        client.release()
        wall_start, sim_start = time.monotonic(), rospy.get_time()
        say('running: start (%.2f, %.2f, %.0f deg) -> goal (%.2f, %.2f, %.0f deg) under camera feedback, '
            'sim_speed %s' % (self.start[0], self.start[1], self.start[2] * 57.29578, self.goal[0], self.goal[1],
                              self.goal[2] * 57.29578, self.sim_speed))
        next_print = 0.0
        failure = None
        t_reached = None
        while not rospy.is_shutdown():
            time.sleep(0.01)
            now = rospy.get_time()
            if time.monotonic() - wall_start > self.wall_timeout:
                failure = 'the simulation stalled: %.1f s of simulated time in %.0f s of wall time' % (
                    now, self.wall_timeout)
                break
            last = rec.latest_truth()
            if last is None:
                continue
            with rec.lock:
                outcome = rec.outcome
            if now >= next_print:
                next_print = now + self.progress_period
                d = ((last[1] - self.goal[0]) ** 2 + (last[2] - self.goal[1]) ** 2) ** 0.5
                off, _ = rec.max_line_distance()
                say('t = %5.2f s  distance to goal %6.1f mm  speed %3.0f mm/s  max off the line %4.1f mm  phase: %s'
                    % (last[0], d * 1e3, last[4] * 1e3, off * 1e3, rec.phase(now)))
            if outcome and outcome[0] == 'succeeded' and t_reached is None:
                t_reached = outcome[2]
                say('follower: %s' % outcome[1])
            elif outcome and outcome[0] != 'succeeded':
                failure = 'the follower ended the goal: %s' % outcome[1]
                break
            if t_reached is not None and last[0] >= t_reached + self.settle:
                break
            window = rec.trajectory_window()
            if t_reached is None and now > self.timeout + (window[0] if window else 0.0):
                failure = 'goal not reached %.0f s of simulated time after its start (phase: %s)' % (
                    self.timeout, rec.phase(now))
                break
        self.t_end = rospy.get_time()
        wall_used, sim_used = time.monotonic() - wall_start, self.t_end - sim_start
        if rospy.is_shutdown() and failure is None and t_reached is None:
            failure = 'shut down before the goal was reached'
        return self.report(rec, failure, t_reached, sim_used, wall_used)

    def report(self, rec, failure, t_reached, sim_used, wall_used):
        pos_err, yaw_err, last = rec.final_error()
        off, worst = rec.max_line_distance()
        window = rec.trajectory_window()
        lines = []
        if last is not None:
            lines.append('final position (ground truth) (%.4f, %.4f) m, yaw %.3f deg' % (
                last[1], last[2], last[3] * 57.29578))
            lines.append('final error vs the goal: %.2f mm, yaw %.3f deg' % (pos_err * 1e3, abs(yaw_err) * 57.29578))
        if worst is not None:
            lines.append('largest distance from the start -> goal line: %.2f mm (at %.3f, %.3f)' % (
                off * 1e3, worst[1], worst[2]))
        if window and t_reached is not None:
            lines.append('time to goal: %.2f s of simulated time (the planned trajectory: %.2f s)' % (
                t_reached - window[0], window[1] - window[0]))
        if wall_used > 0:
            lines.append('real-time factor over the run: %.1fx (%.2f s simulated in %.2f s wall, sim_speed %s)' % (
                sim_used / wall_used, sim_used, wall_used, self.sim_speed))
        for line in lines:
            say(line)
        bag = self.stop_bag() if self.bag else None
        try:
            title = ('seed run: (%.2f, %.2f) -> (%.2f, %.2f), camera 1.83 m / 45.47 deg, 320x240, PID on the camera - '
                     % (self.start[0], self.start[1], self.goal[0], self.goal[1]))
            title += ('final %.1f mm / %.2f deg, max %.1f mm off the line' % (
                pos_err * 1e3, abs(yaw_err) * 57.29578, off * 1e3) if failure is None else 'FAILED: ' + failure)
            plot_run(rec, self.png, title, t_end=self.t_end)
            say('plot: %s' % self.png)
        except Exception as e:  # noqa: BLE001 (a plot problem must not hide the result)
            say('plot failed: %s' % e)
        if bag:
            say('rosbag: %s' % bag)
        status = 'reached' if failure is None else 'failed: ' + failure
        with open(self.result_path, 'w') as f:
            f.write('status: %s\n' % status)
            for line in lines:
                f.write(line + '\n')
            f.write('plot: %s\n' % self.png)
            if bag:
                f.write('rosbag: %s\n' % bag)
        say('result: %s' % self.result_path)
        if failure is None:
            say('PASS: goal reached')
        else:
            say('FAIL: ' + failure)
        if self.hold > 0 and not rospy.is_shutdown():
            say('rviz stays open for %.0f s (Ctrl-C to quit now)' % self.hold)
            wall_end = time.monotonic() + self.hold
            while time.monotonic() < wall_end and not rospy.is_shutdown():
                time.sleep(0.1)
        return 0 if failure is None else 1


def end_launch():
    """Shuts down the roslaunch that started this monitor, as Ctrl-C would. The monitor is a
    required node (if it crashes the run ends), so simply exiting at the end of a run would end
    it with roslaunch's "REQUIRED process has died" alarm. Only when the parent is roslaunch."""
    parent = os.getppid()
    try:
        with open('/proc/%d/cmdline' % parent, 'rb') as f:
            argv = f.read().split(b'\0')
    except OSError:
        return False
    if not any(os.path.basename(a) == b'roslaunch' for a in argv[:2]):
        return False
    os.kill(parent, signal.SIGINT)
    return True


def main():
    rospy.init_node('seed_demo')
    demo = Demo()
    try:
        code = demo.run()
    except Exception as e:  # noqa: BLE001
        say('FAIL: %s' % e)
        with open(demo.result_path, 'w') as f:
            f.write('status: failed: %s\n' % e)
        demo.stop_bag()
        code = 2
    # The result is in result.txt (tools/demo.sh reads it); wait for roslaunch's own SIGINT.
    if not rospy.is_shutdown() and end_launch():
        wall_end = time.monotonic() + 30.0
        while not rospy.is_shutdown() and time.monotonic() < wall_end:
            time.sleep(0.05)
    sys.exit(code)


if __name__ == '__main__':
    main()
