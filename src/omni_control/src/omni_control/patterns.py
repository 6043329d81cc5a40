"""The paper's manual patterns (figs. 5-9) and a few more, as paths of waypoints in world.

Pure geometry, no ROS: every pattern is a list of (x, y, yaw) waypoints, yaw being the
heading wanted there (unwrapped, so a full turn reads as one). The first waypoint is where
the pattern starts. A pattern is drawn in the body frame at the fixed heading and centred on
the centre: a line runs along the body's x, sideways along its y, a square's sides along both.

Curves are polylines with a waypoint every `spacing` metres: each turn between segments is
then far below the follower's 10 deg corner angle, so the curve is followed without stopping.
"""
import math

NAMES = ('line', 'sideways', 'diagonal', 'spin', 'circle', 'square', 'figure8', 'circle_spin')

# name -> (size m, speed m/s): the table; speed 0 = the follower's configured limit.
DEFAULTS = {
    'line': (0.8, 0.4),
    'sideways': (0.8, 0.4),
    'diagonal': (0.8, 0.4),
    'spin': (0.0, 0.0),
    'circle': (0.4, 0.3),
    'circle_spin': (0.4, 0.25),
    'square': (0.5, 0.4),
    'figure8': (1.0, 0.3),
}
CENTRE = (0.0, 2.0)
# 2.5 cm: on a 0.4 m circle a turn of 3.6 deg per waypoint, a chord 0.2 mm inside the arc.
SPACING = 0.025
FIGURE8_ASPECT = 0.6  # height / width
# Half the follower's corner angle: a curve's waypoints never make a corner.
MAX_TURN = math.radians(5.0)
# A turn in place is split in three: each step is under 180 deg, so the short way round
# (how headings are interpolated) is the way meant.
SPIN_STEPS = 3
# The follower's trajectory limits (omni_control/config/follower.yaml), for the duration
# bound of a path sent at "the configured limit" (speed 0) and of a turn in place.
LINEAR_SPEED = 0.38
ANGULAR_SPEED = 1.35


def _body_to_world(points, centre, heading):
    c, s = math.cos(heading), math.sin(heading)
    return [(centre[0] + c * bx - s * by, centre[1] + s * bx + c * by) for bx, by in points]


def _with_yaw(points, yaw):
    return [(x, y, yaw) for x, y in points]


def line_along(direction, size, centre, heading):
    """A straight line of length `size` through the centre along `direction` (rad in the body)."""
    ux, uy = math.cos(direction), math.sin(direction)
    half = 0.5 * size
    return _with_yaw(_body_to_world([(-half * ux, -half * uy), (half * ux, half * uy)], centre, heading), heading)


def circle(radius, centre, heading, spacing=SPACING, spin=False):
    """Counter-clockwise from the body's -y side of the centre (there it drives along +x);
    with `spin` the heading turns +360 deg with the angle travelled."""
    n = max(8, int(math.ceil(2.0 * math.pi * radius / spacing)))
    body = []
    for k in range(n + 1):
        a = -0.5 * math.pi + 2.0 * math.pi * k / n
        body.append((radius * math.cos(a), radius * math.sin(a)))
    points = _body_to_world(body, centre, heading)
    return [(x, y, heading + (2.0 * math.pi * k / n if spin else 0.0)) for k, (x, y) in enumerate(points)]


def square(side, centre, heading):
    """Counter-clockwise from the corner at body (-side/2, -side/2), back to it: only the
    corners, which the follower stops at."""
    h = 0.5 * side
    return _with_yaw(_body_to_world([(-h, -h), (h, -h), (h, h), (-h, h), (-h, -h)], centre, heading), heading)


def figure8(width, centre, heading, spacing=SPACING, max_turn=MAX_TURN):
    """The Lissajous figure 8 (Gerono's lemniscate), x = w/2 sin u, y = h/2 sin 2u with
    h = 0.6 w, from the centre (its crossing) forward-left. Its lobes tighten to a radius of
    0.09 w at the top and bottom, so waypoints are closer there: each segment is at most
    `spacing` long and turns at most `max_turn`."""
    height = FIGURE8_ASPECT * width
    fine = 8000
    curve = [(0.5 * width * math.sin(u), 0.5 * height * math.sin(2.0 * u))
             for u in (2.0 * math.pi * i / fine for i in range(fine + 1))]
    # A measure that grows by one per `spacing` of length or per `max_turn` of turning,
    # whichever is faster; waypoints go at equal steps of it.
    measure = [0.0]
    direction = None
    for a, b in zip(curve, curve[1:]):
        d = math.atan2(b[1] - a[1], b[0] - a[0])
        turn = 0.0 if direction is None else abs(math.remainder(d - direction, 2.0 * math.pi))
        direction = d
        measure.append(measure[-1] + max(math.hypot(b[0] - a[0], b[1] - a[1]) / spacing, turn / max_turn))
    # Even, so that a waypoint falls on the crossing half way (the lobes are alike).
    n = max(8, 2 * int(math.ceil(measure[-1] / 2.0)))
    body, j = [], 0
    for k in range(n + 1):
        target = measure[-1] * k / n
        while j < fine - 1 and measure[j + 1] < target:
            j += 1
        w = (target - measure[j]) / (measure[j + 1] - measure[j])
        body.append((curve[j][0] + w * (curve[j + 1][0] - curve[j][0]),
                     curve[j][1] + w * (curve[j + 1][1] - curve[j][1])))
    return _with_yaw(_body_to_world(body, centre, heading), heading)


def spin(centre, heading):
    """A full turn, counter-clockwise, in place at the centre."""
    return [(centre[0], centre[1], heading + 2.0 * math.pi * k / SPIN_STEPS) for k in range(SPIN_STEPS + 1)]


def waypoints(name, size=None, centre=CENTRE, heading=0.0, spacing=SPACING):
    """The waypoints (x, y, yaw) of pattern `name`; size None = its default; heading in rad."""
    if name not in DEFAULTS:
        raise ValueError('unknown pattern %r: one of %s' % (name, ', '.join(NAMES)))
    if size is None:
        size = DEFAULTS[name][0]
    if not (math.isfinite(size) and (size > 0.0 or name == 'spin')):
        raise ValueError('the size must be a positive number of metres, not %r' % size)
    if name == 'line':
        return line_along(0.0, size, centre, heading)
    if name == 'sideways':
        return line_along(0.5 * math.pi, size, centre, heading)
    if name == 'diagonal':
        return line_along(0.25 * math.pi, size, centre, heading)
    if name == 'spin':
        return spin(centre, heading)
    if name in ('circle', 'circle_spin'):
        return circle(size, centre, heading, spacing, spin=name == 'circle_spin')
    if name == 'square':
        return square(size, centre, heading)
    return figure8(size, centre, heading, spacing)


def path_length(points):
    return sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(points, points[1:]))


def turned(points):
    """Total heading change (rad) along the waypoints."""
    return sum(abs(b[2] - a[2]) for a, b in zip(points, points[1:]))


def turn_angles(points):
    """The change of direction of travel (rad, 0..pi) at each inner waypoint."""
    angles = []
    for a, b, c in zip(points, points[1:], points[2:]):
        d1 = math.atan2(b[1] - a[1], b[0] - a[0])
        d2 = math.atan2(c[1] - b[1], c[0] - b[0])
        angles.append(abs(math.remainder(d2 - d1, 2.0 * math.pi)))
    return angles


def corners(points, corner_angle=math.radians(10.0)):
    """The inner waypoints where the path turns sharper than corner_angle (the follower stops there)."""
    return [points[i + 1] for i, a in enumerate(turn_angles(points)) if a > corner_angle]


def duration_bound(points, speed, angular_speed=ANGULAR_SPEED):
    """The issue's bound on the time a pattern may take: 1.15 x (length / speed) + 1.5 s
    (speed 0: the configured limit). A turn in place (no length) takes its angle at the
    angular limit instead."""
    length = path_length(points)
    speed = speed or LINEAR_SPEED
    if length > 1e-9:
        return 1.15 * length / speed + 1.5
    return 1.15 * turned(points) / angular_speed + 1.5


def describe(name, size, speed, centre, heading):
    """One line for people: what the pattern is."""
    what = {'line': 'line %.2f m along the body x', 'sideways': 'line %.2f m along the body y',
            'diagonal': 'line %.2f m at 45 deg', 'spin': 'full turn in place%.0s',
            'circle': 'circle r %.2f m', 'circle_spin': 'circle r %.2f m turning 360 deg',
            'square': 'square %.2f m sides, corners stopped', 'figure8': 'figure 8 %.2f m wide'}[name]
    speed_text = 'the configured limit' if speed == 0.0 else '%.2f m/s' % speed
    return '%s: %s at %s, centred on (%.2f, %.2f), heading %.0f deg' % (
        name, what % size, speed_text, centre[0], centre[1], math.degrees(heading))


def to_path(points, frame='world'):
    """nav_msgs/Path of the waypoints, untimed (zero stamps: the follower's own timing)."""
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path
    path = Path()
    path.header.frame_id = frame
    for x, y, yaw in points:
        pose = PoseStamped()
        pose.header.frame_id = frame
        pose.pose.position.x, pose.pose.position.y = x, y
        pose.pose.orientation.z, pose.pose.orientation.w = math.sin(0.5 * yaw), math.cos(0.5 * yaw)
        path.poses.append(pose)
    return path
