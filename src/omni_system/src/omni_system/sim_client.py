"""Test helpers for the simulated base: a lockstep /cmd_vel client and the ideal motion.

SimClient drives the simulator in lockstep (omni_msgs/SimSync): it tells the simulator how
far it may run, reacts at exact simulated times, and so gets the same run at any sim_speed.
It reads time from /clock itself, so it works with or without use_sim_time.
"""
import math
import threading
import time

import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseGoal
from nav_msgs.msg import Odometry
from omni_msgs.msg import SimSync
from rosgraph_msgs.msg import Clock

# The base controller's defaults (omni_control/config/base_controller.yaml).
LIMITS = {'linear': (0.4, 0.8, 1.2), 'angular': (1.5, 3.0, 4.5)}  # max v, accel, decel
STOP_DECEL = {'linear': 2.5, 'angular': 9.0}  # a zero target on every axis (a stop, a timeout)
CMD_TIMEOUT = 0.25
LOOP_PERIOD = 0.002

# actionlib GoalStatus values by name, for failure messages.
GOAL_STATUS_NAMES = {v: k for k, v in GoalStatus.__dict__.items() if isinstance(v, int) and k.isupper()}


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def pose_of(odom):
    p = odom.pose.pose
    return p.position.x, p.position.y, yaw_of(p.orientation)


def make_goal(x, y, yaw=0.0, frame='world'):
    """A move_base goal at (x, y, yaw) in `frame`."""
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = frame
    g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
    g.target_pose.pose.orientation.z, g.target_pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return g


class TruthRelay:
    """Holds the newest /sim/ground_truth and relays it to `topic` (nav_msgs/Odometry) at 50 Hz
    of simulated time, as the fusion would give the follower its pose, while `relaying`.
    (The truth comes at up to 500 Hz: too much for a python relay.)"""

    def __init__(self, topic='/test/pose'):
        self.lock = threading.Lock()
        self.truth = None
        self.relaying = True
        self._pub = rospy.Publisher(topic, Odometry, queue_size=50, tcp_nodelay=True)
        rospy.Subscriber('/sim/ground_truth', Odometry, self._on_truth, queue_size=50, tcp_nodelay=True)

    def _on_truth(self, msg):
        with self.lock:
            self.truth = msg
            relay = self.relaying
        if relay and round(msg.header.stamp.to_sec() * 500) % 10 == 0:
            self._pub.publish(msg)

    def set_relaying(self, on):
        with self.lock:
            self.relaying = on

    def wait_first(self, wall_timeout=30.0):
        end = time.monotonic() + wall_timeout
        while self.latest() is None:
            assert time.monotonic() < end, 'no /sim/ground_truth'
            time.sleep(0.05)

    def latest(self):
        with self.lock:
            return self.truth

    def pose(self):
        """(x, y, yaw) of the newest sample."""
        p = self.latest().pose.pose
        return p.position.x, p.position.y, yaw_of(p.orientation)

    def speed(self):
        """Planar speed of the newest sample (m/s)."""
        v = self.latest().twist.twist
        return math.hypot(v.linear.x, v.linear.y)


def move_base_client(timeout=30.0):
    """A SimpleActionClient of /move_base, connected; AssertionError naming the action if the
    server did not come within `timeout` seconds."""
    import actionlib
    from move_base_msgs.msg import MoveBaseAction
    action = actionlib.SimpleActionClient('/move_base', MoveBaseAction)
    assert action.wait_for_server(rospy.Duration(timeout)), 'no /move_base action server'
    return action


def wait_while_active(action, wall_timeout=60.0):
    """Waits, by wall time (simulated time may run at any speed), for an ACTIVE goal of a
    SimpleActionClient to end, or for wall_timeout; returns its (state, status text)."""
    from actionlib_msgs.msg import GoalStatus
    wall_end = time.monotonic() + wall_timeout
    while action.get_state() == GoalStatus.ACTIVE and time.monotonic() < wall_end:
        time.sleep(0.01)
    return action.get_state(), action.get_goal_status_text()


def relative(start, end):
    """`end` in the frame of `start` (x, y, yaw)."""
    dx, dy = end[0] - start[0], end[1] - start[1]
    c, s = math.cos(start[2]), math.sin(start[2])
    return c * dx + s * dy, -s * dx + c * dy, math.remainder(end[2] - start[2], 2 * math.pi)


def limit_axis(current, target, limits, dt):
    vmax, accel, decel = limits
    target = max(-vmax, min(vmax, target))
    slowing = current != 0.0 and (target * current < 0.0 or abs(target) < abs(current))
    rate = decel if slowing else accel
    nxt = current + max(-rate * dt, min(rate * dt, target - current))
    if slowing and nxt * current < 0.0:
        nxt = 0.0
    return nxt


def ideal_motion(commands, t_start, t_end):
    """Integrates the base controller's limited twist for a list of (stamp, vx, vy, wz)
    commands, cycle by cycle as the control loop applies them (a command stamped at t acts
    from the next cycle), with perfect wheels. Returns the (x, y, yaw) displacement in the
    start frame, and the path length and the angle turned."""
    x = y = th = 0.0
    v = [0.0, 0.0, 0.0]
    path = turned = 0.0
    k = 0
    last = None
    t = t_start
    while t < t_end - 1e-9:
        t += LOOP_PERIOD
        while k < len(commands) and commands[k][0] < t - 1e-9:
            last = commands[k]
            k += 1
        target = (0.0, 0.0, 0.0)
        if last is not None and t - last[0] <= CMD_TIMEOUT + 1e-9:
            target = last[1:]
        lin, ang = LIMITS['linear'], LIMITS['angular']
        if not any(target):  # a stop: the base brakes at stop_deceleration
            lin, ang = lin[:2] + (STOP_DECEL['linear'],), ang[:2] + (STOP_DECEL['angular'],)
        v = [limit_axis(v[0], target[0], lin, LOOP_PERIOD),
             limit_axis(v[1], target[1], lin, LOOP_PERIOD),
             limit_axis(v[2], target[2], ang, LOOP_PERIOD)]
        mid = th + 0.5 * v[2] * LOOP_PERIOD
        x += (math.cos(mid) * v[0] - math.sin(mid) * v[1]) * LOOP_PERIOD
        y += (math.sin(mid) * v[0] + math.cos(mid) * v[1]) * LOOP_PERIOD
        th += v[2] * LOOP_PERIOD
        path += math.hypot(v[0], v[1]) * LOOP_PERIOD
        turned += abs(v[2]) * LOOP_PERIOD
    return (x, y, math.remainder(th, 2 * math.pi)), path, turned


class SimClient:
    def __init__(self, command_rate=50.0):
        self.name = rospy.get_name()
        self.period = 1.0 / command_rate
        self.cond = threading.Condition()
        self.clock = 0.0
        self.ground_truth = None
        self.odom = None
        self.published = 0
        self.commands = []  # (stamp, vx, vy, wz) as sent
        self.cmd_pub = rospy.Publisher('/cmd_vel', Twist, queue_size=100, tcp_nodelay=True)
        self.sync_pub = rospy.Publisher('/sim/sync', SimSync, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber('/clock', Clock, self._on_clock, tcp_nodelay=True)
        rospy.Subscriber('/sim/ground_truth', Odometry, self._on_truth, tcp_nodelay=True)
        rospy.Subscriber('/odom', Odometry, self._on_odom, tcp_nodelay=True)

    def reset(self, timeout=10.0):
        """Forgets the previous simulator (for a test that starts one again): waits until
        its connections are gone, so that register() sees only the new one's."""
        wall_end = time.monotonic() + timeout
        while (self.sync_pub.get_num_connections() or self.cmd_pub.get_num_connections()) and \
                time.monotonic() < wall_end:
            time.sleep(0.02)
        with self.cond:
            self.clock = 0.0
            self.ground_truth = None
            self.odom = None
            self.published = 0
            self.commands = []

    def _on_clock(self, msg):
        with self.cond:
            self.clock = max(self.clock, msg.clock.to_sec())
            self.cond.notify_all()

    def _on_truth(self, msg):
        with self.cond:
            self.ground_truth = msg
            self.cond.notify_all()

    def _on_odom(self, msg):
        with self.cond:
            self.odom = msg

    def sync(self, until):
        # Whole microseconds, so that float sums like 4.0 + 30 * 0.02 name the cycle meant.
        until = round(until, 6)
        msg = SimSync(client=self.name, until=rospy.Time.from_sec(until), published=self.published)
        self.sync_pub.publish(msg)

    def register(self, until=1.0, timeout=30.0):
        """Connects and lets the simulator run to `until`, then waits there."""
        wall_end = time.monotonic() + timeout
        while self.sync_pub.get_num_connections() == 0 or self.cmd_pub.get_num_connections() == 0:
            if time.monotonic() > wall_end or rospy.is_shutdown():
                raise RuntimeError('no simulator listening on /sim/sync and /cmd_vel')
            time.sleep(0.02)
        # Resent until the simulator answers: a message sent while a connection is still
        # being set up can be lost.
        while True:
            self.sync(until)
            try:
                self.wait_until(until, 0.25)
                return until
            except RuntimeError:
                if time.monotonic() > wall_end or rospy.is_shutdown():
                    raise

    def wait_until(self, t, timeout=30.0):
        """Blocks until the simulator has published the clock and ground truth for time t."""
        wall_end = time.monotonic() + timeout
        with self.cond:
            while not rospy.is_shutdown():
                gt_t = self.ground_truth.header.stamp.to_sec() if self.ground_truth else -1.0
                if self.clock >= t - 1e-6 and gt_t >= t - 1e-6:  # stamps are whole ns
                    return
                remaining = wall_end - time.monotonic()
                if remaining <= 0:
                    raise RuntimeError(f'simulated time did not reach {t:.3f} (at {self.clock:.3f})')
                self.cond.wait(min(remaining, 0.1))

    def truth_pose(self):
        with self.cond:
            return pose_of(self.ground_truth)

    def odom_pose(self):
        with self.cond:
            return pose_of(self.odom)

    def drive(self, t, vx, vy, wz, seconds, on_step=None):
        """Commands a body twist at the command rate from simulated time t for `seconds`;
        returns the time after. on_step(t) is called at every command time."""
        end = t + seconds
        while t < end - 1e-9:
            self.wait_until(t)
            if on_step:
                on_step(t)
            cmd = Twist()
            cmd.linear.x, cmd.linear.y, cmd.angular.z = vx, vy, wz
            self.cmd_pub.publish(cmd)
            self.published += 1
            self.commands.append((t, vx, vy, wz))
            t += self.period
            self.sync(t)
        return t

    def idle(self, t, seconds, step=0.1, on_step=None):
        """Lets the simulation run without commands; returns the time after."""
        end = t + seconds
        while t < end - 1e-9:
            t = min(end, t + step)
            self.sync(t)
            self.wait_until(t)
            if on_step:
                on_step(t)
        return t

    def release(self):
        """Lets the simulator run freely from now on."""
        self.sync(1e9)
