"""rosrun omni_control check_wheels --on-blocks [--json]: turns each lifted wheel on its own
through /omni_control/test_wheel and reports runaway and not_moving wheels (wheel_check)."""
import argparse
import math
import sys

from omni_control import wheel_check

JOINTS = ['wheel_%d_joint' % i for i in range(4)]


def parse_args(argv):
    parser = argparse.ArgumentParser(prog='check_wheels', description=__doc__)
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument('--on-blocks', action='store_true',
                      help='the robot lifted: each wheel turned on its own (runaway, not_moving)')
    mode.add_argument('--camera', action='store_true',
                      help='the whole system on the floor, under the camera (mirrored, swapped)')
    parser.add_argument('--json', action='store_true', help='print the findings as a JSON list')
    parser.add_argument('--speed', type=float, default=1.0, help='rad/s, at most 1 (default 1)')
    parser.add_argument('--angle', type=float, default=math.pi, help='rad, at most pi (default: half a turn)')
    parser.add_argument('--joints', default=','.join(JOINTS), help='comma-separated joints to test')
    args = parser.parse_args(argv)
    if not 0.0 < args.speed <= 1.0:
        parser.error('--speed %g; allowed: (0, 1] rad/s' % args.speed)
    if not 0.0 < args.angle <= math.pi:
        parser.error('--angle %g; allowed: (0, pi] rad' % args.angle)
    return args


def call_test(rospy, test, **request):
    """One wheel test. A call whose connection broke is made again once the loop has finished
    the test it started (it refuses a new one while one runs), at most for 30 s."""
    deadline = rospy.get_rostime().to_sec() + 30.0
    broken = False
    while True:
        try:
            res = test(**request)
        except rospy.ServiceException:
            if broken:
                raise
            broken = True
            continue
        if not (broken and res.outcome == 'refused' and 'running' in res.message) or \
                rospy.get_rostime().to_sec() > deadline:
            return res
        rospy.sleep(0.2)


def on_blocks(args):
    import rospy
    from omni_msgs.srv import TestWheel
    rospy.wait_for_service('/omni_control/test_wheel', timeout=30.0)
    test = rospy.ServiceProxy('/omni_control/test_wheel', TestWheel)
    # Twice the time the turn needs at the speed, plus the driver's response.
    timeout = min(10.0, 2.0 * args.angle / args.speed + 1.0)
    results = []
    for joint in args.joints.split(','):
        res = call_test(rospy, test, joint=joint, speed=args.speed, angle=args.angle, timeout=timeout)
        # Progress on stderr: stdout carries only the report (JSON with --json).
        sys.stderr.write('%s: %s (%s)\n' % (joint, res.outcome, res.message))
        results.append((joint, res.outcome, res.message))
        if res.outcome == 'runaway':
            # The runaway stop holds until the wheels stand still; the next test re-arms it.
            rospy.sleep(0.5)
    return wheel_check.on_blocks_findings(results)


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    import rospy
    rospy.init_node('check_wheels', anonymous=True)
    if args.camera:
        sys.stderr.write('check_wheels --camera is not available yet: use --on-blocks\n')
        return 2
    try:
        findings = on_blocks(args)
    except (rospy.ROSException, rospy.ServiceException, RuntimeError) as e:
        sys.stderr.write('check_wheels: %s\n' % e)
        return 2
    print(wheel_check.report(findings, args.json))
    return wheel_check.exit_code(findings)
