"""The wiring check's findings (no ROS): from the single-wheel tests' outcomes, and from the
wiring the camera's view of body motions gives (identify_wiring), to {joint, finding, detail,
fix}; the body motions and their displacements; the exit code and the printed report of
check_wheels."""
import json
import math

FINDINGS = ('runaway', 'not_moving', 'mirrored', 'swapped')

# A runaway is wiring: the unit's motor or its encoder is reversed on its own, so the driver's
# own loop is positive feedback. No configuration change (direction, a swap of entries) can
# make that loop stable: only the wires can.
RUNAWAY_FIX = ('rewire {joint}: swap its motor leads (M+/M-) or its encoder channels (A/B), '
               'not both; a cunet.yaml direction change cannot fix it')
NOT_MOVING_FIX = ('check {joint}: its motor cable and connector, the belt and the pulley set screws, '
                  'and that the wheel turns freely by hand; then run the check again')


def finding(joint, kind, detail, fix):
    if kind not in FINDINGS:
        raise ValueError('finding %r; allowed: %s' % (kind, ', '.join(FINDINGS)))
    return {'joint': joint, 'finding': kind, 'detail': detail, 'fix': fix}


def on_blocks_findings(results):
    """`results`: (joint, outcome, message) per wheel tested, outcome as the test service gives
    it. A slow wheel is not_moving too (it did not make the angle). An aborted or refused test
    raises RuntimeError: the check did not run, and must not pass."""
    out = []
    for joint, outcome, message in results:
        if outcome == 'ok':
            continue
        if outcome == 'runaway':
            out.append(finding(joint, 'runaway', message, RUNAWAY_FIX.format(joint=joint)))
        elif outcome in ('not_moving', 'slow'):
            out.append(finding(joint, 'not_moving', message, NOT_MOVING_FIX.format(joint=joint)))
        else:
            raise RuntimeError('%s: the test did not run (%s): %s' % (joint, outcome, message))
    return out


# Slow body motions for the check under the camera: (dx, dy, dyaw) in the body frame at the
# start, m and rad: a few centimetres each way along x and y, a turn each way, and moves that
# drive x, y and the turn at once (two cables swapped between the x and y wheels otherwise
# explain the pure motions as well as another wiring does).
BODY_MOTIONS = ((0.04, 0.0, 0.0), (-0.04, 0.0, 0.0), (0.0, 0.04, 0.0), (0.0, -0.04, 0.0), (0.0, 0.0, 0.3),
                (0.0, 0.0, -0.3), (0.03, 0.03, 0.2), (0.03, -0.03, -0.2))

# Each wheel's push on its own under the camera (the single-wheel test, bench current, the other
# drives cut): rad and rad/s. Three quarters of a wheel's half turn moves the simulated base about
# 5 cm and turns it about 0.18 rad.
PUSH_ANGLE = 1.5
PUSH_SPEED = 1.0


def test_timeout(angle, speed):
    """s the single-wheel test may take: twice what the turn needs at the speed, plus the
    driver's response, at most the service's 10 s."""
    return min(10.0, 2.0 * abs(angle) / speed + 1.0)


def displacement(start, end):
    """(x, y, yaw) of `end` in the body frame of `start`, both (x, y, yaw) in world."""
    c, s = math.cos(start[2]), math.sin(start[2])
    dx, dy = end[0] - start[0], end[1] - start[1]
    return (c * dx + s * dy, -s * dx + c * dy, math.remainder(end[2] - start[2], 2.0 * math.pi))


def camera_findings(joints, station_of, sign, confident):
    """The findings of a wiring: station_of[p] is the joint whose command turns the wheel at
    joint p's place, sign[p] -1 when that wheel pushes backwards. Swapped cables are fixed by
    exchanging the two joints' entries in cunet.yaml, a mirrored unit by its direction. Raises
    RuntimeError when the motions could not tell the wirings apart."""
    if not confident:
        raise RuntimeError('the motions could not tell the best wiring from the next (slip, or the camera '
                           'losing the robot); run it again, and if it repeats, trace the cables by hand')
    out = []
    for p, q in enumerate(station_of):
        if q != p and p < q and station_of[q] == p:
            for a, b in ((p, q), (q, p)):
                out.append(finding(joints[a], 'swapped', "its wheel is driven by %s's station" % joints[b],
                                   'exchange the entries of %s and %s in cunet.yaml (their station addresses), '
                                   'or their cables' % (joints[p], joints[q])))
        elif q != p and station_of[q] != p:
            out.append(finding(joints[p], 'swapped', "its wheel is driven by %s's station" % joints[q],
                               'the stations are permuted beyond a pair: give %s the station entry of %s '
                               'in cunet.yaml' % (joints[p], joints[q])))
    for p, s in enumerate(sign):
        if s < 0:
            out.append(finding(joints[p], 'mirrored', 'its wheel pushes backwards for a forward command, '
                               'its driver healthy (motor and encoder mounted mirrored together)',
                               'in cunet.yaml, set direction: -1 for %s (the other sign of what it has)'
                               % joints[p]))
    return out


def exit_code(findings):
    return 1 if findings else 0


def report(findings, as_json):
    if as_json:
        return json.dumps(findings, indent=2)
    if not findings:
        return 'all wheels healthy'
    lines = []
    for f in findings:
        lines.append('%s: %s: %s' % (f['joint'], f['finding'], f['detail']))
        lines.append('  fix: %s' % f['fix'])
    return '\n'.join(lines)
