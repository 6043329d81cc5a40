"""The record of one goal run of the simulated system, and its analysis.

RunRecord listens to the simulator's ground truth, the follower's planned path and
diagnostics and the poses the camera and the fusion give, and works out what the seed
experiment reports: distance to the goal, the follower's phase, the final position and yaw
error against the ground truth, the largest distance from the start -> goal line, and the
tracking error against the planned trajectory over time. Shared by the `make demo` monitor
(scripts/seed_demo.py) and the integration rostests, so both measure the same way.
"""
import bisect
import math
import threading

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry, Path

from omni_system.sim_client import yaw_of


def wrap(angle):
    return math.remainder(angle, 2.0 * math.pi)


def line_distance(p, a, b):
    """Perpendicular distance from point p to the line through a and b (2-D tuples): how far
    the robot is off its straight line. (A stop a little short of or past the goal is along the
    line, and counted as the final error, not here.)"""
    return abs(signed_offset(p, a, b)[0])


def signed_offset(p, a, b):
    """Signed distance of p from the line through a and b (+ to the left of a -> b), and the
    distance along it from a."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = math.hypot(dx, dy)
    ux, uy = dx / length, dy / length
    rx, ry = p[0] - a[0], p[1] - a[1]
    return ux * ry - uy * rx, ux * rx + uy * ry


class RunRecord:
    """Subscribes on construction; every accessor is thread-safe."""

    def __init__(self, start, goal):
        self.start = start  # (x, y, yaw) in world
        self.goal = goal
        self.lock = threading.Lock()
        self.truth = []      # (t, x, y, yaw, speed): /sim/ground_truth, 500 Hz
        self.fused = []      # (t, x, y, yaw): /omni_control/pose
        self.fixes = []      # (t, x, y, yaw): /omni_vision/pose
        self.planned = []    # (t, x, y, yaw): the newest /omni_control/planned_path
        self.plans = 0
        self.state = 'no follower diagnostics yet'
        self.outcome = None  # (kind 'succeeded' | 'aborted' | ..., text, stamp)
        self.outcomes_seen = set()
        # Ground truth at 500 Hz: a deep queue so that a slow moment does not drop samples.
        self._subs = [
            rospy.Subscriber('/sim/ground_truth', Odometry, self._on_truth, queue_size=20000, tcp_nodelay=True),
            rospy.Subscriber('/omni_control/pose', Odometry, self._on_fused, queue_size=2000),
            rospy.Subscriber('/omni_vision/pose', PoseWithCovarianceStamped, self._on_fix, queue_size=2000),
            rospy.Subscriber('/omni_control/planned_path', Path, self._on_plan, queue_size=10),
            rospy.Subscriber('/diagnostics', DiagnosticArray, self._on_diagnostics, queue_size=200),
        ]

    def close(self):
        for s in self._subs:
            s.unregister()

    # ---- inputs ----

    def _on_truth(self, msg):
        p = msg.pose.pose
        v = msg.twist.twist.linear
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), p.position.x, p.position.y, yaw_of(p.orientation),
                               math.hypot(v.x, v.y)))

    def _on_fused(self, msg):
        p = msg.pose.pose
        with self.lock:
            self.fused.append((msg.header.stamp.to_sec(), p.position.x, p.position.y, yaw_of(p.orientation)))

    def _on_fix(self, msg):
        p = msg.pose.pose
        with self.lock:
            self.fixes.append((msg.header.stamp.to_sec(), p.position.x, p.position.y, yaw_of(p.orientation)))

    def _on_plan(self, msg):
        poses = [(ps.header.stamp.to_sec(), ps.pose.position.x, ps.pose.position.y, yaw_of(ps.pose.orientation))
                 for ps in msg.poses]
        with self.lock:
            self.planned = poses
            self.plans += 1

    def _on_diagnostics(self, msg):
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if 'last outcome' not in values or 'state' not in values:
                continue  # not the follower's
            with self.lock:
                self.state = values['state']
                text = values['last outcome']
                kind = text.split(':', 1)[0].strip()
                if text != 'none yet' and text not in self.outcomes_seen:
                    self.outcomes_seen.add(text)
                    self.outcome = (kind, text, msg.header.stamp.to_sec())

    # ---- analysis ----

    def latest_truth(self):
        with self.lock:
            return self.truth[-1] if self.truth else None

    def trajectory_window(self):
        """(start, end) simulated time of the planned trajectory, or None."""
        with self.lock:
            if not self.planned:
                return None
            return self.planned[0][0], self.planned[-1][0]

    def reference_at(self, t):
        """The planned pose at time t (interpolated; held at the ends), or None."""
        with self.lock:
            plan = self.planned
        if not plan:
            return None
        times = [p[0] for p in plan]
        i = bisect.bisect_left(times, t)
        if i <= 0:
            return plan[0][1:]
        if i >= len(plan):
            return plan[-1][1:]
        a, b = plan[i - 1], plan[i]
        w = (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
        return (a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]), a[3] + w * wrap(b[3] - a[3]))

    def phase(self, now):
        """The follower's phase, as a driver would describe it."""
        with self.lock:
            outcome = self.outcome
            state = self.state
        window = self.trajectory_window()
        if outcome and outcome[0] != 'succeeded':
            return outcome[1]
        if outcome:
            return 'goal reached'
        if window is None:
            return 'waiting for the camera fix / the goal to start'
        if now < window[1]:
            return 'following the line (%s)' % state
        return 'settling at the goal (%s)' % state

    def line(self):
        return (self.start[0], self.start[1]), (self.goal[0], self.goal[1])

    def max_line_distance(self, t_from=None, t_to=None):
        a, b = self.line()
        with self.lock:
            samples = [s for s in self.truth if (t_from is None or s[0] >= t_from) and (t_to is None or s[0] <= t_to)]
        if not samples:
            return float('nan'), None
        worst = max(samples, key=lambda s: line_distance(s[1:3], a, b))
        return line_distance(worst[1:3], a, b), worst

    def final_error(self):
        """Position error (m) and yaw error (rad) of the newest ground truth against the goal."""
        last = self.latest_truth()
        if last is None:
            return float('nan'), float('nan'), None
        return math.hypot(last[1] - self.goal[0], last[2] - self.goal[1]), wrap(last[3] - self.goal[2]), last

    def series(self):
        """Copies of the recorded series for plotting."""
        with self.lock:
            return list(self.truth), list(self.fused), list(self.fixes), list(self.planned)


def interpolate(samples, t):
    """(x, y, yaw) of time-sorted (t, x, y, yaw, ...) samples at t; None outside them."""
    if not samples or t < samples[0][0] or t > samples[-1][0]:
        return None
    times = [s[0] for s in samples]
    i = bisect.bisect_left(times, t)
    if i == 0:
        return samples[0][1:4]
    a, b = samples[i - 1], samples[i]
    w = (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
    return (a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]), a[3] + w * wrap(b[3] - a[3]))


def plot_run(record, png_path, title, t_end=None):
    """Writes the run's figure: the path in world (planned against the ground truth and the
    camera's fixes), the ground truth's offset from the line along it, and the errors over
    time (to the planned reference, from the line, and of the fused pose)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    truth, fused, fixes, planned = record.series()
    if t_end is not None:  # the simulation may run on while the monitor writes its files
        truth = [s for s in truth if s[0] <= t_end]
        fused = [f for f in fused if f[0] <= t_end]
        fixes = [f for f in fixes if f[0] <= t_end]
    a, b = record.line()
    fig, (ax_path, ax_off, ax_err) = plt.subplots(1, 3, figsize=(17, 5.6),
                                                  gridspec_kw={'width_ratios': [1.0, 1.25, 1.6]})
    fig.suptitle(title, fontsize=11)

    # 1. The path in world.
    ax_path.plot([a[0], b[0]], [a[1], b[1]], color='0.75', lw=6, solid_capstyle='round',
                 label='start -> goal line')
    if planned:
        ax_path.plot([p[1] for p in planned], [p[2] for p in planned], 'b--', lw=1.5,
                     label='planned (/omni_control/planned_path)')
    if truth:
        ax_path.plot([s[1] for s in truth], [s[2] for s in truth], 'r-', lw=1.0,
                     label='actual (/sim/ground_truth)')
    if fixes:
        ax_path.plot([f[1] for f in fixes], [f[2] for f in fixes], '.', color='green', ms=3,
                     label='camera fixes (/omni_vision/pose)')
    ax_path.plot(*a, 'ko', ms=7)
    ax_path.plot(*b, 'k*', ms=12)
    ax_path.annotate('start (%.2f, %.2f)' % a, a, textcoords='offset points', xytext=(8, -4), fontsize=8)
    ax_path.annotate('goal (%.2f, %.2f)' % b, b, textcoords='offset points', xytext=(8, -4), fontsize=8)
    ax_path.set_aspect('equal')
    ax_path.set_xlim(-0.35, 0.75)
    ax_path.set_ylim(1.1, 2.1)
    ax_path.set_xlabel('world x (m)')
    ax_path.set_ylabel('world y (m)')
    ax_path.set_title('path in world')
    ax_path.grid(True, alpha=0.4)
    ax_path.legend(fontsize=7, loc='upper left')

    # 2. Offset from the line, along it (the line is 0.89 m long, the offset millimetres).
    if truth:
        off = [signed_offset(s[1:3], a, b) for s in truth]
        ax_off.plot([o[1] * 1e3 for o in off], [o[0] * 1e3 for o in off], 'r-', lw=1.0, label='actual (ground truth)')
    if planned:
        off = [signed_offset(p[1:3], a, b) for p in planned]
        ax_off.plot([o[1] * 1e3 for o in off], [o[0] * 1e3 for o in off], 'b--', lw=1.5, label='planned')
    if fixes:
        off = [signed_offset(f[1:3], a, b) for f in fixes]
        ax_off.plot([o[1] * 1e3 for o in off], [o[0] * 1e3 for o in off], '.', color='green', ms=3,
                    label='camera fixes')
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    ax_off.axvline(0.0, color='k', lw=0.6)
    ax_off.axvline(length * 1e3, color='k', lw=0.6)
    ax_off.set_xlabel('along the line from the start (mm)')
    ax_off.set_ylabel('offset from the line, + left (mm)')
    ax_off.set_title('offset from the start -> goal line')
    ax_off.grid(True, alpha=0.4)
    ax_off.legend(fontsize=7)

    # 3. Errors over time, from the trajectory's start.
    window = record.trajectory_window()
    t0 = window[0] if window else (truth[0][0] if truth else 0.0)
    if truth:
        step = max(1, len(truth) // 4000)
        ts, track, line_d, goal_d = [], [], [], []
        for s in truth[::step]:
            ref = record.reference_at(s[0]) if s[0] >= t0 else None
            ts.append(s[0] - t0)
            track.append(math.hypot(ref[0] - s[1], ref[1] - s[2]) * 1e3 if ref else float('nan'))
            line_d.append(line_distance(s[1:3], a, b) * 1e3)
            goal_d.append(math.hypot(s[1] - b[0], s[2] - b[1]) * 1e3)
        ax_err.plot(ts, track, 'm-', lw=1.0, label='tracking error: |planned(t) - ground truth(t)|')
        ax_err.plot(ts, line_d, 'r-', lw=1.0, label='distance from the line (ground truth)')
        ax_err.plot(ts, goal_d, 'k:', lw=1.0, label='distance to the goal (ground truth)')
    if fused and truth:
        fe_t, fe = [], []
        for f in fused[::max(1, len(fused) // 2000)]:
            gt = interpolate(truth, f[0])
            if gt is not None:
                fe_t.append(f[0] - t0)
                fe.append(math.hypot(f[1] - gt[0], f[2] - gt[1]) * 1e3)
        ax_err.plot(fe_t, fe, 'g-', lw=0.8, label='fused pose - ground truth (what the camera gets wrong)')
    if window:
        ax_err.axvspan(0.0, window[1] - t0, color='b', alpha=0.06, label='planned trajectory')
    ax_err.set_yscale('symlog', linthresh=1.0)
    ax_err.set_ylim(0.0, 2000.0)
    ax_err.set_xlabel('time from the trajectory start (s, simulated)')
    ax_err.set_ylabel('mm (linear below 1 mm, log above)')
    ax_err.set_title('errors over time')
    ax_err.grid(True, which='both', alpha=0.3)
    ax_err.legend(fontsize=7, loc='upper right')

    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    plt.close(fig)
