"""The wiring check's findings (no ROS): from the single-wheel tests' outcomes to
{joint, finding, detail, fix}, and the exit code and the printed report of check_wheels."""
import json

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
