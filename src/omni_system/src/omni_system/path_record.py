"""Path runs on the simulated system, and their analysis against /sim/ground_truth.

PathRecord listens to the simulator's ground truth and the follower's planned paths (each
start publishes the trajectory's dense samples, stamped with their times). analyse() takes
one pattern's plan and the ground truth over it and works out what issue 17's table judges:
the distance from the path (RMS; max with the first 0.1 m of the path exempt, for the start
from rest), the yaw error, the final position and yaw error against the last waypoint, the
time taken against 1.15 x (length / speed) + 1.5 s, and for stopped corners how close the
robot came to each. Stepper holds the simulator in lockstep with the record so that no
sample is lost at any speed. Shared by `make demo-paths` (scripts/demo_paths.py) and the
path rostests, so both measure the same way.
"""
import bisect
import math
import threading
import time

import numpy as np
import rospy
from nav_msgs.msg import Odometry, Path

from omni_system.run_record import wrap
from omni_system.sim_client import SimClient, yaw_of

EXEMPT = 0.1            # m of path from the start not judged by the max
FINAL_POSITION = 0.005  # m from the last waypoint
FINAL_YAW_DEG = 1.0
# Issue 17's table, through the simulated camera (320x240, 30 fps, carpet): metres, degrees.
TABLE = {
    'circle': {'rms': 0.003, 'max': 0.006, 'yaw_rms_deg': 1.0},
    'circle_spin': {'rms': 0.003, 'max': 0.008, 'yaw_rms_deg': 1.5},
    'square': {'max': 0.006, 'corner': 0.005, 'yaw_rms_deg': 1.0},
    'figure8': {'rms': 0.004, 'max': 0.010, 'yaw_rms_deg': 1.0},
    'sideways': {'max': 0.004, 'yaw_rms_deg': 1.0},
    'diagonal': {'max': 0.004, 'yaw_rms_deg': 1.0},
}
# A plan is searched for the nearest point only this far either side of a sample's time, so
# that where a path crosses itself (the figure 8) the robot is held to the branch it is on.
# The follower aborts 0.1 m behind, 0.25 s at 0.4 m/s.
SEARCH_WINDOW = 2.0
# Plan samples (20 ms apart) closer than this are a turn in place or a standstill: there the
# nearest point says nothing of the heading wanted, the time does. 0.1 mm in 20 ms is 5 mm/s.
MIN_STEP = 1e-4
MAGNIFY = 50  # the plot's exaggeration of the distance from the path


class PathRecord:
    """Subscribes on construction; every accessor is thread-safe."""

    def __init__(self):
        self.lock = threading.Lock()
        self.truth = []  # (t, x, y, yaw)
        self.plans = []  # each [(t, x, y, yaw), ...], in the order received
        self._subs = [
            rospy.Subscriber('/sim/ground_truth', Odometry, self._on_truth, queue_size=20000, tcp_nodelay=True),
            rospy.Subscriber('/omni_control/planned_path', Path, self._on_plan, queue_size=10),
        ]

    def close(self):
        for s in self._subs:
            s.unregister()

    def _on_truth(self, msg):
        p = msg.pose.pose
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), p.position.x, p.position.y, yaw_of(p.orientation)))

    def _on_plan(self, msg):
        plan = [(ps.header.stamp.to_sec(), ps.pose.position.x, ps.pose.position.y, yaw_of(ps.pose.orientation))
                for ps in msg.poses]
        with self.lock:
            self.plans.append(plan)

    def latest_time(self):
        with self.lock:
            return self.truth[-1][0] if self.truth else None

    def plan_count(self):
        with self.lock:
            return len(self.plans)

    def plan_after(self, count, wall_timeout=10.0):
        """The first plan received after `count` plans, waiting for it by wall time; or None."""
        end = time.monotonic() + wall_timeout
        while time.monotonic() < end:
            with self.lock:
                if len(self.plans) > count:
                    return list(self.plans[count])
            time.sleep(0.01)
        return None

    def truth_between(self, t0, t1):
        with self.lock:
            return [s for s in self.truth if t0 <= s[0] <= t1]


class Stepper:
    """Runs the simulator in lockstep steps, each only once the record holds its ground truth,
    on a thread of its own; stop() lets the simulator run freely again. The node must be one of
    control_loop/sync_clients."""

    def __init__(self, record, step=0.05):
        self.record, self.step = record, step
        self.client = SimClient()
        self._stop = threading.Event()
        self.error = None
        self._thread = None

    def start(self, timeout=60.0):
        t = self.client.register(until=0.01, timeout=timeout)
        self._thread = threading.Thread(target=self._run, args=(t,), daemon=True)
        self._thread.start()

    def _run(self, t):
        try:
            while not self._stop.is_set() and not rospy.is_shutdown():
                t = self.client.idle(t, self.step, step=self.step)
                wall_end = time.monotonic() + 30.0
                while (self.record.latest_time() or -1.0) < t - 1e-6:
                    if time.monotonic() > wall_end:
                        raise RuntimeError('the record has no ground truth of %.3f s' % t)
                    time.sleep(0.001)
        except Exception as err:  # noqa: BLE001 (reported by whoever waits on the run)
            self.error = err

    def stop(self):
        self._stop.set()
        if self._thread:
            self._thread.join(10.0)
        self.client.release()


class PathStats:
    """What analyse() measured (metres, radians, seconds; the series for the plot)."""

    def __init__(self, **fields):
        self.__dict__.update(fields)


def _nearest(plan_xy, plan_s, plan_yaw, lo, hi, p):
    """Nearest point to p on the plan's polyline between samples lo and hi: (distance, arc
    length there, yaw there or None where the plan turns in place, the point)."""
    a = plan_xy[lo:hi - 1]
    d = plan_xy[lo + 1:hi] - a
    len2 = np.einsum('ij,ij->i', d, d)
    rel = p - a
    u = np.where(len2 > 1e-18, np.clip(np.einsum('ij,ij->i', rel, d) / np.maximum(len2, 1e-18), 0.0, 1.0), 0.0)
    foot = a + u[:, None] * d
    dist = np.hypot(*(foot - p).T)
    k = int(np.argmin(dist))
    i = lo + k
    s = plan_s[i] + u[k] * (plan_s[i + 1] - plan_s[i])
    yaw = plan_yaw[i] + u[k] * (plan_yaw[i + 1] - plan_yaw[i]) if len2[k] > MIN_STEP ** 2 else None
    return float(dist[k]), float(s), yaw, foot[k]


def reference_at(plan, t):
    """The planned (x, y, yaw) at time t; held at the ends."""
    times = [p[0] for p in plan]
    i = bisect.bisect_left(times, t)
    if i <= 0:
        return plan[0][1:]
    if i >= len(plan):
        return plan[-1][1:]
    a, b = plan[i - 1], plan[i]
    w = (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
    return a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]), a[3] + w * wrap(b[3] - a[3])


def analyse(name, points, speed, plan, truth, t_end, result_duration=None, bound=None, corners=()):
    """The errors of one pattern run. points: the pattern's waypoints (x, y, yaw); plan: its
    planned path [(t, x, y, yaw)]; truth: the ground truth [(t, x, y, yaw)] from the plan's
    start to t_end, the result's arrival. The distance from the path is to the planned
    trajectory's polyline, its heading error at the nearest point of it (at the reference of
    that time where the plan turns in place)."""
    if len(plan) < 2:
        plan = plan * 2
    t0 = plan[0][0]
    plan_xy = np.array([(p[1], p[2]) for p in plan])
    plan_t = np.array([p[0] for p in plan])
    plan_yaw = np.unwrap(np.array([p[3] for p in plan]))
    steps = np.hypot(*np.diff(plan_xy, axis=0).T)
    plan_s = np.concatenate(([0.0], np.cumsum(steps)))
    length = float(plan_s[-1])
    timed = bool(np.all(np.diff(plan_t) >= 0.0)) and plan_t[-1] > plan_t[0]

    samples = [s for s in truth if t0 <= s[0] <= t_end]
    ts, dists, yaw_errs, tracking, along, feet = [], [], [], [], [], []
    for t, x, y, yaw in samples:
        if timed:
            lo = max(0, int(np.searchsorted(plan_t, t - SEARCH_WINDOW)) - 1)
            hi = min(len(plan), int(np.searchsorted(plan_t, t + SEARCH_WINDOW)) + 1)
        else:
            lo, hi = 0, len(plan)
        hi = max(hi, lo + 2)
        d, s, ref_yaw, foot = _nearest(plan_xy, plan_s, plan_yaw, lo, hi, np.array((x, y)))
        feet.append(foot)
        ref = reference_at(plan, t)
        if ref_yaw is None:
            ref_yaw = ref[2]
        ts.append(t)
        dists.append(d)
        along.append(s)
        yaw_errs.append(wrap(yaw - ref_yaw))
        tracking.append(math.hypot(ref[0] - x, ref[1] - y))
    dists, yaw_errs, along = np.array(dists), np.array(yaw_errs), np.array(along)
    # On a path no longer than the exemption (a turn in place) nothing would be judged.
    judged = along >= EXEMPT if length > EXEMPT else np.ones(len(along), dtype=bool)
    if len(dists) and judged.any():
        k = int(np.argmax(np.where(judged, dists, -1.0)))
        max_dist, worst = float(dists[k]), samples[k]
    else:
        max_dist, worst = float('nan'), None
    last = samples[-1] if samples else None
    goal = points[-1]
    final_pos = math.hypot(last[1] - goal[0], last[2] - goal[1]) if last else float('nan')
    final_yaw = wrap(last[3] - goal[2]) if last else float('nan')
    corner_misses = []
    for c in corners:
        near = min((math.hypot(s[1] - c[0], s[2] - c[1]) for s in samples), default=float('nan'))
        corner_misses.append((c, near))
    measured = (t_end - t0) if samples else float('nan')
    # The path's time: until the robot is within the table's end tolerances of its last
    # waypoint for good (the follower's own, tighter ones and its settle_time come later).
    arrival = float('nan')
    for s in reversed(samples):
        if math.hypot(s[1] - goal[0], s[2] - goal[1]) > FINAL_POSITION or \
                abs(math.degrees(wrap(s[3] - goal[2]))) > FINAL_YAW_DEG:
            break
        arrival = s[0] - t0
    return PathStats(
        name=name, speed=speed, points=points, plan=plan, truth=samples, t0=t0, t_end=t_end,
        pattern_length=sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(points, points[1:])),
        plan_length=length,
        rms=float(np.sqrt(np.mean(dists ** 2))) if len(dists) else float('nan'),
        max=max_dist, worst=worst,
        max_all=float(dists.max()) if len(dists) else float('nan'),
        yaw_rms=float(np.sqrt(np.mean(yaw_errs ** 2))) if len(yaw_errs) else float('nan'),
        yaw_max=float(np.abs(yaw_errs).max()) if len(yaw_errs) else float('nan'),
        final_position=final_pos, final_yaw=final_yaw,
        duration=arrival, result_duration=result_duration, measured_duration=measured,
        plan_duration=plan[-1][0] - t0,
        bound=bound, corners=corner_misses,
        series={'t': np.array(ts) - t0, 'distance': dists, 'tracking': np.array(tracking), 'yaw': yaw_errs,
                'nearest': np.array(feet).reshape(-1, 2)})


def check(stats):
    """The table's verdicts on a run: a list of (what, measured, limit, ok), in metres and degrees."""
    row = TABLE.get(stats.name, {})
    checks = []
    if 'rms' in row:
        checks.append(('distance RMS (m)', stats.rms, row['rms']))
    if 'max' in row:
        checks.append(('distance max past %.1f m (m)' % EXEMPT, stats.max, row['max']))
    if 'yaw_rms_deg' in row:
        checks.append(('yaw RMS (deg)', math.degrees(stats.yaw_rms), row['yaw_rms_deg']))
    for i, (corner, miss) in enumerate(stats.corners):
        checks.append(('corner %d (%.3f, %.3f) closest (m)' % (i + 1, corner[0], corner[1]), miss,
                       row.get('corner', FINAL_POSITION)))
    checks.append(('final position (m)', stats.final_position, FINAL_POSITION))
    checks.append(('final yaw (deg)', abs(math.degrees(stats.final_yaw)), FINAL_YAW_DEG))
    if stats.bound is not None:
        checks.append(('duration (s)', stats.duration, stats.bound))
    return [(what, value, limit, bool(value <= limit)) for what, value, limit in checks]


def report(verdicts):
    """The verdicts as lines for people, lengths in millimetres."""
    lines = []
    for what, value, limit, ok in verdicts:
        scale = 1e3 if what.endswith('(m)') else 1.0
        lines.append('%-44s %8.2f <= %6.2f  %s' % (what.replace('(m)', '(mm)'), value * scale, limit * scale,
                                                  'ok' if ok else 'OVER'))
    return lines


def summary(stats):
    """One line for people."""
    return ('%-11s distance RMS %5.2f mm, max %5.2f mm (past %.1f m; %.2f mm over all); yaw RMS %5.3f deg; '
            'final %5.2f mm %6.3f deg; %5.2f s (bound %5.2f s; the trajectory %5.2f s)' % (
                stats.name, stats.rms * 1e3, stats.max * 1e3, EXEMPT, stats.max_all * 1e3,
                math.degrees(stats.yaw_rms), stats.final_position * 1e3, abs(math.degrees(stats.final_yaw)),
                stats.duration, stats.bound if stats.bound is not None else float('nan'), stats.plan_duration))


def plot(stats, png_path, title):
    """Writes the run's figure: the reference against the ground truth in world, and the
    errors over time (distance from the path, from the reference of the moment, heading)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, (ax_xy, ax_err) = plt.subplots(1, 2, figsize=(14, 5.8), gridspec_kw={'width_ratios': [1.0, 1.5]})
    fig.suptitle(title, fontsize=10)
    plan, truth = stats.plan, stats.truth
    ax_xy.plot([p[1] for p in plan], [p[2] for p in plan], 'b--', lw=1.5, label='planned (/omni_control/planned_path)')
    ax_xy.plot([s[1] for s in truth], [s[2] for s in truth], 'r-', lw=1.0, label='actual (/sim/ground_truth)')
    if truth:
        # Millimetres do not show on a metre-wide figure: the same, its distance from the path x50.
        near = stats.series['nearest']
        actual = np.array([(s[1], s[2]) for s in truth])
        magnified = near + MAGNIFY * (actual - near)
        ax_xy.plot(magnified[:, 0], magnified[:, 1], '-', color='orange', lw=0.8,
                   label='actual, its distance from the path x%d' % MAGNIFY)
    ax_xy.plot([p[0] for p in stats.points], [p[1] for p in stats.points], 'k.', ms=3, label='waypoints')
    ax_xy.plot(stats.points[0][0], stats.points[0][1], 'ko', ms=7)
    if stats.worst is not None:
        ax_xy.plot(stats.worst[1], stats.worst[2], 'mx', ms=10, mew=2,
                   label='largest distance, %.1f mm' % (stats.max * 1e3))
    ax_xy.set_aspect('equal')
    ax_xy.margins(0.15)
    ax_xy.set_xlabel('world x (m)')
    ax_xy.set_ylabel('world y (m)')
    ax_xy.set_title('path in world')
    ax_xy.grid(True, alpha=0.4)
    ax_xy.legend(fontsize=7, loc='best')

    series = stats.series
    ax_err.plot(series['t'], series['distance'] * 1e3, 'r-', lw=1.0, label='distance from the planned path (mm)')
    ax_err.plot(series['t'], series['tracking'] * 1e3, 'm-', lw=0.7, alpha=0.6,
                label='|planned(t) - ground truth(t)| (mm)')
    ax_err.plot(series['t'], np.degrees(series['yaw']), 'g-', lw=0.8, label='yaw error (deg)')
    row = TABLE.get(stats.name, {})
    if 'max' in row:
        ax_err.axhline(row['max'] * 1e3, color='r', ls=':', lw=1.0, label='table max (mm)')
    if 'rms' in row:
        ax_err.axhline(row['rms'] * 1e3, color='r', ls='-.', lw=0.8, label='table RMS (mm)')
    if plan:
        ax_err.axvspan(0.0, plan[-1][0] - stats.t0, color='b', alpha=0.06, label='planned trajectory')
    ax_err.set_xlabel('time from the pattern start (s, simulated)')
    ax_err.set_ylabel('mm / deg')
    ax_err.set_title('errors over time')
    ax_err.grid(True, alpha=0.3)
    ax_err.legend(fontsize=7, loc='upper right')
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)
    plt.close(fig)


def write_csv(stats, path):
    """The ground truth and the plan of a run, for re-analysis: one row per sample."""
    with open(path, 'w') as f:
        f.write('source,t,x,y,yaw\n')
        for src, rows in (('plan', stats.plan), ('truth', stats.truth)):
            for t, x, y, yaw in rows:
                f.write('%s,%.4f,%.6f,%.6f,%.6f\n' % (src, t, x, y, yaw))


def run_pattern(action, record, name, size=None, speed=None, centre=None, heading=0.0, say=print):
    """Drives pattern `name` as `rosrun omni_control pattern` does (to its start, then the
    pattern) through a connected follow_path client, and analyses the pattern part. Returns
    (stats or None, the pattern's Outcome or None, a failure text or None)."""
    from omni_control import pattern_tool, patterns
    size = patterns.DEFAULTS[name][0] if size is None else size
    speed = patterns.DEFAULTS[name][1] if speed is None else speed
    centre = patterns.CENTRE if centre is None else centre
    points = patterns.waypoints(name, size, centre, heading)
    bound = patterns.duration_bound(points, speed)
    marks = {}

    def before_pattern():
        marks['plans'] = record.plan_count()

    approach, outcome = pattern_tool.drive(action, points, speed, 'world', say, before_pattern)
    if outcome is None:
        return None, approach, 'the start was not reached: %s' % pattern_tool.format_result(approach, bound)
    say('  ' + pattern_tool.format_result(outcome, bound))
    plan = record.plan_after(marks['plans'])
    if plan is None:
        return None, outcome, 'no /omni_control/planned_path for the pattern'
    # The result leaves when the follower has settled; the record may still be catching up.
    wall_end = time.monotonic() + 10.0
    while (record.latest_time() or -1.0) < outcome.end_time and time.monotonic() < wall_end:
        time.sleep(0.005)
    truth = record.truth_between(plan[0][0], outcome.end_time)
    corners = points[:-1] if name == 'square' else ()
    duration = outcome.result.duration if outcome.result is not None else None
    stats = analyse(name, points, speed, plan, truth, outcome.end_time, duration, bound, corners)
    failure = None if outcome.succeeded else 'the action ended %s: %s' % (
        pattern_tool.state_name(outcome.state), outcome.text)
    return stats, outcome, failure
