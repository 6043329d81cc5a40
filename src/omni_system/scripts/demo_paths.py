#!/usr/bin/env python3
"""The monitor of `make demo-paths`: the paper's manual patterns (forward, sideways, diagonal,
turn on the spot, circle; its figs. 5-9) and a square, a figure 8 and a circle while turning,
as closed-loop paths under the camera, through /omni_control/follow_path.

Each pattern is driven as `rosrun omni_control pattern NAME` does (to its start, then the
pattern, with the issue's sizes and speeds). The monitor is a lockstep client of the
simulator, so every ground-truth sample is recorded at any speed. For each it prints the
distance from the planned path (RMS, max past the first 0.1 m), the yaw error, the final
error and the time against its bound, with the table's verdicts where the issue sets
targets; and writes NAME.png (reference vs ground truth, errors over time) and NAME.csv (the
ground truth and the plan) into `output_dir`, and summary.txt. Exits 0 when every pattern's
action succeeded.
"""
import math
import os
import sys

import actionlib
import rospkg
import rospy
from omni_msgs.msg import FollowPathAction

from omni_system import path_record

ORDER = ['line', 'sideways', 'diagonal', 'spin', 'circle', 'square', 'figure8', 'circle_spin']


def say(text):
    print('demo paths: ' + text, flush=True)


def main():
    rospy.init_node('demo_paths')
    out = os.path.abspath(rospy.get_param('~output_dir', '') or os.path.join(rospkg.get_ros_home(), 'demo_paths'))
    names = str(rospy.get_param('~patterns', '')).replace(',', ' ').split() or ORDER
    unknown = [n for n in names if n not in ORDER]
    if unknown:
        say('FAILED: unknown pattern(s) %s: the names are %s' % (', '.join(unknown), ', '.join(ORDER)))
        return 2
    os.makedirs(out, exist_ok=True)
    record = path_record.PathRecord()
    stepper = path_record.Stepper(record)
    stepper.start()
    action = actionlib.SimpleActionClient('/omni_control/follow_path', FollowPathAction)
    if not action.wait_for_server(rospy.Duration(30.0)):
        say('FAILED: no /omni_control/follow_path action server')
        stepper.stop()
        return 1
    lines, failed = [], []
    for name in names:
        say('--- %s ---' % name)
        stats, outcome, failure = path_record.run_pattern(action, record, name, say=say)
        if stepper.error:
            failure = 'the lockstep stepping failed: %s' % stepper.error
        if stats is None:
            say('%s: FAILED: %s' % (name, failure))
            failed.append(name)
            lines.append('%-11s FAILED: %s' % (name, failure))
            continue
        if failure:
            failed.append(name)
        line = path_record.summary(stats)
        say(line)
        for text in path_record.report(path_record.check(stats)):
            say('    ' + text)
        title = '%s: distance from the path RMS %.2f mm, max %.2f mm; yaw RMS %.3f deg; final %.2f mm; ' \
                '%.2f s of %.2f s' % (name, stats.rms * 1e3, stats.max * 1e3, math.degrees(stats.yaw_rms),
                                     stats.final_position * 1e3, stats.duration, stats.bound)
        path_record.plot(stats, os.path.join(out, name + '.png'), title)
        path_record.write_csv(stats, os.path.join(out, name + '.csv'))
        lines.append(line + ('' if not failure else '  FAILED: ' + failure))
    stepper.stop()
    with open(os.path.join(out, 'summary.txt'), 'w') as f:
        f.write('\n'.join(lines) + '\n')
    say('summary (ground truth against the planned path; plots in %s):' % out)
    for line in lines:
        print('  ' + line, flush=True)
    if failed:
        say('FAILED: %s' % ', '.join(failed))
        return 1
    say('done')
    return 0


if __name__ == '__main__':
    sys.exit(main())
