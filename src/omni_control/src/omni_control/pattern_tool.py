"""`rosrun omni_control pattern NAME ...`: a pattern through /omni_control/follow_path.

The robot is first brought to the pattern's start (a one-waypoint path) and left to settle
there, so that the pattern's own result measures the pattern and not the drive from wherever
the robot was. Then the pattern is sent, its feedback printed now and then, and its result.
drive() is what the tool does, for callers that watch the same run (the demo, the rostests).
"""
import argparse
import math
import sys

from omni_control import patterns

ACTION = '/omni_control/follow_path'
POSE_TOPIC = '/omni_control/pose'  # the fused pose the follower steers by


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog='pattern', description='Drive a pattern through the follow_path action and print its result.')
    parser.add_argument('name', choices=patterns.NAMES)
    parser.add_argument('--size', type=float, default=None,
                        help="m: a line's length, a circle's radius, a square's side, a figure 8's width")
    parser.add_argument('--speed', type=float, default=None, help='m/s along the path; 0 = the configured limit')
    parser.add_argument('--centre', default='%g,%g' % patterns.CENTRE, help='X,Y in world (m)')
    parser.add_argument('--heading', type=float, default=0.0, help='the fixed heading (deg)')
    parser.add_argument('--frame', default='world', help='frame of the centre and of the path sent')
    args = parser.parse_args(argv)
    try:
        x, y = (float(v) for v in args.centre.split(','))
    except ValueError:
        parser.error('--centre wants X,Y, not %r' % args.centre)
    args.centre = (x, y)
    size, speed = patterns.DEFAULTS[args.name]
    args.size = size if args.size is None else args.size
    args.speed = speed if args.speed is None else args.speed
    values = (x, y, args.size, args.speed, args.heading)
    if not all(math.isfinite(v) for v in values) or args.speed < 0.0 or (args.size <= 0.0 and args.name != 'spin'):
        parser.error('the size must be positive, the speed not negative, every value finite')
    return args


class Outcome:
    """How a pattern went: the action's state and text, and its result (None if none came)."""

    def __init__(self, state, text, result, start_time=None, end_time=None):
        self.state, self.text, self.result = state, text, result
        self.start_time, self.end_time = start_time, end_time  # ROS time, s

    @property
    def succeeded(self):
        from actionlib_msgs.msg import GoalStatus
        return self.state == GoalStatus.SUCCEEDED


def _send(client, points, speed, frame, timeout, on_feedback=None):
    import rospy
    from omni_msgs.msg import FollowPathGoal
    goal = FollowPathGoal(path=patterns.to_path(points, frame), max_speed=speed, plan=False)
    start = rospy.get_time()
    client.send_goal(goal, feedback_cb=on_feedback)
    if not client.wait_for_result(rospy.Duration(timeout)):
        client.cancel_goal()
        return Outcome(client.get_state(), 'no result within %.0f s' % timeout, None, start, rospy.get_time())
    return Outcome(client.get_state(), client.get_goal_status_text(), client.get_result(), start, rospy.get_time())


def drive(client, points, speed, frame='world', say=print, before_pattern=None, feedback_period=1.0):
    """Drives to points[0] and settles, then the rest. Returns (approach, pattern) Outcomes;
    pattern is None when the approach failed. before_pattern() is called just before the
    pattern is sent."""
    import rospy
    from nav_msgs.msg import Odometry
    # The follower refuses paths until it has a fresh pose: just after a start the camera's
    # first fix may not be in yet. The fusion publishes only while the camera is fresh.
    try:
        rospy.wait_for_message(POSE_TOPIC, Odometry, timeout=30.0)
    except rospy.ROSException:
        say('no %s within 30 s: the follower will refuse the path' % POSE_TOPIC)
    approach = _send(client, points[:1], 0.0, frame, 60.0)
    if not approach.succeeded:
        return approach, None
    rospy.sleep(0.3)  # at rest, so that the pattern starts from standstill
    if before_pattern:
        before_pattern()
    last = {'t': -1e9, 'decile': -1}

    def on_feedback(fb):
        now = rospy.get_time()
        decile = int(fb.progress * 10.0 + 1e-9)
        if decile != last['decile'] and now - last['t'] >= feedback_period:
            last['t'], last['decile'] = now, decile
            say('  %3.0f %%  tracking error %5.1f mm  to the end %6.3f m %6.1f deg' % (
                fb.progress * 100.0, fb.tracking_error * 1e3, fb.dist_to_goal, math.degrees(fb.angle_to_goal)))

    timeout = 3.0 * patterns.duration_bound(points, speed) + 30.0
    # The first waypoint is where the robot now is: the path's first segment starts there.
    pattern = _send(client, points[1:], speed, frame, timeout, on_feedback)
    return approach, pattern


def format_result(outcome, bound):
    if outcome.result is None:
        return 'result: %s (%s)' % (state_name(outcome.state), outcome.text)
    r = outcome.result
    return ('result: %s: RMS %.1f mm, max %.1f mm from the reference; final %.1f mm, %.2f deg; '
            '%.2f s (bound %.2f s)%s' % (state_name(outcome.state), r.rms_error * 1e3, r.max_error * 1e3,
                                         r.final_position_error * 1e3, math.degrees(abs(r.final_yaw_error)),
                                         r.duration, bound, (' - ' + r.message) if r.message else ''))


def state_name(state):
    from actionlib_msgs.msg import GoalStatus
    names = {v: k for k, v in GoalStatus.__dict__.items() if isinstance(v, int) and k.isupper()}
    return names.get(state, str(state))


def main(argv=None):
    import actionlib
    import rospy
    from omni_msgs.msg import FollowPathAction
    args = parse_args(rospy.myargv(sys.argv)[1:] if argv is None else argv)
    heading = math.radians(args.heading)
    points = patterns.waypoints(args.name, args.size, args.centre, heading)
    bound = patterns.duration_bound(points, args.speed)
    rospy.init_node('pattern', anonymous=True)
    print(patterns.describe(args.name, args.size, args.speed, args.centre, heading), flush=True)
    print('  %d waypoints, %.3f m, %.0f deg turned; at most %.2f s' % (
        len(points), patterns.path_length(points), math.degrees(patterns.turned(points)), bound), flush=True)
    client = actionlib.SimpleActionClient(ACTION, FollowPathAction)
    if not client.wait_for_server(rospy.Duration(30.0)):
        print('pattern: no %s action server' % ACTION, flush=True)
        return 2
    say = lambda text: print(text, flush=True)  # noqa: E731
    say('to the start (%.3f, %.3f, %.1f deg)' % (points[0][0], points[0][1], math.degrees(points[0][2])))
    approach, outcome = drive(client, points, args.speed, args.frame, say)
    if outcome is None:
        say('pattern: the start was not reached: %s' % format_result(approach, float('nan')))
        return 1
    say(format_result(outcome, bound))
    return 0 if outcome.succeeded else 1
