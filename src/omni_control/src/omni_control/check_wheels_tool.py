"""rosrun omni_control check_wheels --on-blocks | --camera [--json].

--on-blocks: turns each lifted wheel on its own through /omni_control/test_wheel and reports
runaway and not_moving wheels. --camera: on the floor under the camera, drives slow body
motions by /cmd_vel, then pushes with each wheel on its own both ways (/omni_control/test_wheel,
the other drives cut), measures each on /omni_vision/pose at rest before and after, and finds
from them (identify_wiring) which joint's station drives which wheel and which way it pushes:
mirrored units and swapped cables (wheel_check)."""
import argparse
import math
import sys
import time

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
    timeout = wheel_check.test_timeout(args.angle, args.speed)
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


def camera(args):
    import os
    import subprocess
    import tempfile
    import threading

    import rospy
    import roslib.packages
    from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
    lock = threading.Lock()
    fixes = []

    def on_pose(m):
        p = m.pose.pose
        with lock:
            fixes.append((m.header.stamp.to_sec(), p.position.x, p.position.y,
                          2.0 * math.atan2(p.orientation.z, p.orientation.w)))

    sub = rospy.Subscriber('/omni_vision/pose', PoseWithCovarianceStamped, on_pose, queue_size=50)
    pub = rospy.Publisher('/cmd_vel', Twist, queue_size=5)
    rate = rospy.Rate(50)

    def rest_pose(seconds=0.5):
        """The mean pose over `seconds` of fixes with the robot standing."""
        start = rospy.get_time()
        rospy.sleep(seconds)
        with lock:
            got = [f for f in fixes if f[0] >= start]
        if len(got) < 3:
            raise RuntimeError('no camera fixes: is the robot in view (%d fixes in %.1f s)?' % (len(got), seconds))
        yaw = math.atan2(sum(math.sin(f[3]) for f in got), sum(math.cos(f[3]) for f in got))
        return (sum(f[1] for f in got) / len(got), sum(f[2] for f in got) / len(got), yaw)

    def drive(motion, seconds):
        t = Twist()
        t.linear.x, t.linear.y, t.angular.z = (v / seconds for v in motion)
        end = rospy.get_time() + seconds
        while rospy.get_time() < end and not rospy.is_shutdown():
            pub.publish(t)
            rate.sleep()
        for _ in range(10):  # at rest: zero commands, then the base's timeout holds it
            pub.publish(Twist())
            rate.sleep()

    # The base's subscriber connects in wall time, whatever the simulation's speed.
    deadline = time.monotonic() + 10.0
    while pub.get_num_connections() == 0:
        if time.monotonic() > deadline or rospy.is_shutdown():
            raise RuntimeError('nothing subscribes to /cmd_vel: is the base controller running?')
        time.sleep(0.05)
    lines = []
    for motion in wheel_check.BODY_MOTIONS:
        seconds = max(abs(motion[2]) / 0.3, math.hypot(motion[0], motion[1]) / 0.05)
        before = rest_pose()
        drive(motion, seconds)
        after = rest_pose(0.8)
        seen = wheel_check.displacement(before, after)
        sys.stderr.write('commanded (%+.3f, %+.3f, %+.3f), seen (%+.3f, %+.3f, %+.3f)\n' % (motion + seen))
        lines.append(' '.join('%.6f' % v for v in motion + seen))
    # Body motions cannot tell a swap of the x pair's cables from one of the y pair's; a wheel
    # pushing on its own can. Each push is undone by one the other way.
    rospy.wait_for_service('/omni_control/test_wheel', timeout=30.0)
    from omni_msgs.srv import TestWheel
    test = rospy.ServiceProxy('/omni_control/test_wheel', TestWheel)
    timeout = wheel_check.test_timeout(wheel_check.PUSH_ANGLE, wheel_check.PUSH_SPEED)
    for j, joint in enumerate(JOINTS):
        for angle in (wheel_check.PUSH_ANGLE, -wheel_check.PUSH_ANGLE):
            before = rest_pose()
            res = call_test(rospy, test, joint=joint, speed=wheel_check.PUSH_SPEED, angle=angle, timeout=timeout)
            if res.outcome != 'ok':
                raise RuntimeError('the push of %s ended %s (%s): run check_wheels --on-blocks first'
                                   % (joint, res.outcome, res.message))
            seen = wheel_check.displacement(before, rest_pose(0.8))
            sys.stderr.write('pushed %s %+.2f rad, seen (%+.3f, %+.3f, %+.3f)\n' % ((joint, res.turned) + seen))
            lines.append('push %d %.6f ' % (j, res.turned) + ' '.join('%.6f' % v for v in seen))
    sub.unregister()
    binary = roslib.packages.find_node('omni_control', 'identify_wiring')
    if not binary:
        raise RuntimeError('identify_wiring not found (is omni_control built?)')
    with tempfile.NamedTemporaryFile('w', suffix='.urdf', delete=False) as f:
        f.write(rospy.get_param('/robot_description'))
        urdf = f.name
    try:
        out = subprocess.run([binary[0], urdf], input='\n'.join(lines),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=30)
    finally:
        os.unlink(urdf)
    if out.returncode != 0:
        raise RuntimeError(out.stderr.strip())
    fields = dict((line.split()[0], line.split()[1:]) for line in out.stdout.splitlines() if line.strip())
    sys.stderr.write('wiring: stations %s, signs %s, misfit %s m^2 (next %s)\n' % (
        ' '.join(fields['station_of']), ' '.join(fields['sign']), fields['cost'][0], fields['runner_up'][0]))
    return wheel_check.camera_findings(JOINTS, [int(v) for v in fields['station_of']],
                                       [int(v) for v in fields['sign']], fields['confident'][0] == '1')


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    import rospy
    rospy.init_node('check_wheels', anonymous=True)
    try:
        findings = camera(args) if args.camera else on_blocks(args)
    except (rospy.ROSException, rospy.ServiceException, RuntimeError) as e:
        sys.stderr.write('check_wheels: %s\n' % e)
        return 2
    print(wheel_check.report(findings, args.json))
    return wheel_check.exit_code(findings)
