"""Judging an obstacle map (nav_msgs/OccupancyGrid, 100 / 0 / -1) against the simulator's truth.

Definitions (the obstacle sensing's targets):
- a cell an obstacle stands on is one whose centre lies inside its footprint;
- visible floor is a cell whose centre the true camera sees (inside the image) along a ray that
  no obstacle and not the robot blocks;
- the robot's own cells are those whose centre lies inside its hull (a vertical cylinder of the
  robot's outer radius).

Metrics of one map:
- footprint_free: the share of footprint cells that are free, and footprint_free_deep: the count of
  free footprint cells more than one cell inside the footprint's edge;
- visible_free: the share of visible-floor cells, outside a band of 2 cells round each footprint,
  that are free;
- robot_occupied: the count of the robot's own cells that are occupied.

Layouts: seeded random obstacles (sides 0.08-0.35 m, heights 0.05-0.6 m) that keep clear of the
robot and of one another, in colours whose mean differs from the floor's by at least 15 in
CIELAB Delta E (greys and colours near the markers' included).
"""
import math
import random

import cv2
import numpy as np

ROBOT_RADIUS = 0.165  # m: the tyres' reach (omni.urdf)
ROBOT_HEIGHT = 0.22   # m: the marker balls' tops
MIN_DELTA_E = 15.0
FREE, OCCUPIED, UNKNOWN = 0, 100, -1


class Obstacle:
    def __init__(self, name, shape, x, y, yaw, size_x, size_y, height, rgb):
        self.name, self.shape = name, shape
        self.x, self.y, self.yaw = x, y, yaw
        self.size_x, self.size_y, self.height = size_x, (size_x if shape == 'cylinder' else size_y), height
        self.rgb = tuple(rgb)

    def covers(self, px, py):
        """Whether floor points (arrays px, py) are inside the footprint."""
        dx, dy = px - self.x, py - self.y
        if self.shape == 'cylinder':
            return dx * dx + dy * dy <= 0.25 * self.size_x ** 2
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        return (np.abs(lx) <= 0.5 * self.size_x) & (np.abs(ly) <= 0.5 * self.size_y)

    def blocks(self, origin, points):
        """Whether the segments from `origin` (3,) to `points` (N, 3) pass through the solid."""
        d = points - origin
        if self.shape == 'cylinder':
            return _segment_hits_cylinder(origin, d, self.x, self.y, 0.5 * self.size_x, 0.0, self.height)
        return _segment_hits_box(origin, d, self)

    def request(self):
        return dict(name=self.name, shape=self.shape, x=self.x, y=self.y, yaw=self.yaw, size_x=self.size_x,
                    size_y=self.size_y, height=self.height, rgb=list(self.rgb), vx=0.0, vy=0.0)


def _segment_hits_cylinder(o, d, cx, cy, r, z0, z1, t_max=1.0 - 1e-6):
    ox, oy = o[0] - cx, o[1] - cy
    a = d[:, 0] ** 2 + d[:, 1] ** 2
    b = ox * d[:, 0] + oy * d[:, 1]
    c = ox * ox + oy * oy - r * r
    disc = b * b - a * c
    hit = np.zeros(len(d), bool)
    ok = (disc >= 0) & (a > 0)
    sq = np.sqrt(np.where(ok, disc, 0.0))
    for t in ((-b - sq) / np.where(a > 0, a, 1.0), (-b + sq) / np.where(a > 0, a, 1.0)):
        z = o[2] + t * d[:, 2]
        hit |= ok & (t > 0) & (t < t_max) & (z >= z0) & (z <= z1)
    # Through the top: the segment starts above it.
    t = (z1 - o[2]) / np.where(d[:, 2] != 0, d[:, 2], 1e-30)
    x, y = ox + t * d[:, 0], oy + t * d[:, 1]
    hit |= (t > 0) & (t < t_max) & (x * x + y * y <= r * r)
    return hit


def _segment_hits_box(o, d, ob):
    c, s = math.cos(ob.yaw), math.sin(ob.yaw)
    wx, wy = o[0] - ob.x, o[1] - ob.y
    p = np.array([c * wx + s * wy, -s * wx + c * wy, o[2]])
    q = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]], axis=1)
    lo = np.array([-0.5 * ob.size_x, -0.5 * ob.size_y, 0.0])
    hi = np.array([0.5 * ob.size_x, 0.5 * ob.size_y, ob.height])
    with np.errstate(divide='ignore', invalid='ignore'):
        ta = (lo - p) / q
        tb = (hi - p) / q
    t_near = np.where(q != 0, np.minimum(ta, tb), np.where((p >= lo) & (p <= hi), -np.inf, np.inf))
    t_far = np.where(q != 0, np.maximum(ta, tb), np.where((p >= lo) & (p <= hi), np.inf, -np.inf))
    t_in, t_out = t_near.max(axis=1), t_far.min(axis=1)
    return (t_in <= t_out) & (t_out > 0) & (t_in < 1.0 - 1e-6)


class TrueCamera:
    """The simulated camera: focal point (0, 0, h), tilted `tilt` (rad) from the downward vertical."""

    def __init__(self, height, tilt, K, width, height_px):
        self.centre = np.array([0.0, 0.0, height])
        s, c = math.sin(tilt), math.cos(tilt)
        # Rows: the optical frame's axes in world (x right, y down, z along the axis).
        self.R_ow = np.array([[1.0, 0.0, 0.0], [0.0, -c, -s], [0.0, s, -c]])
        self.K = np.asarray(K, float).reshape(3, 3)
        self.width, self.height_px = width, height_px

    def in_image(self, points):
        p = (points - self.centre) @ self.R_ow.T
        z = p[:, 2]
        with np.errstate(divide='ignore', invalid='ignore'):
            u = self.K[0, 0] * p[:, 0] / z + self.K[0, 2]
            v = self.K[1, 1] * p[:, 1] / z + self.K[1, 2]
        return (z > 0) & (u >= -0.5) & (u <= self.width - 0.5) & (v >= -0.5) & (v <= self.height_px - 0.5)


def cell_centres(info):
    """World x, y of every cell centre (rows = grid y), for a grid with no rotation."""
    res = info.resolution
    ix, iy = np.meshgrid(np.arange(info.width), np.arange(info.height))
    return info.origin.position.x + (ix + 0.5) * res, info.origin.position.y + (iy + 0.5) * res


def evaluate(grid, obstacles, robot_xy, camera):
    """The metrics (module docstring) of `grid` against `obstacles` with the robot at `robot_xy`."""
    info = grid.info
    values = np.asarray(grid.data, np.int16).reshape(info.height, info.width)
    xs, ys = cell_centres(info)
    res = info.resolution
    footprint = np.zeros(values.shape, bool)
    for ob in obstacles:
        footprint |= ob.covers(xs, ys)
    kernel = np.ones((3, 3), np.uint8)
    inner = cv2.erode(footprint.astype(np.uint8), kernel, borderValue=0).astype(bool)
    band = cv2.dilate(footprint.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    robot = (xs - robot_xy[0]) ** 2 + (ys - robot_xy[1]) ** 2 <= ROBOT_RADIUS ** 2

    points = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1)
    visible = camera.in_image(points)
    for ob in obstacles:
        visible &= ~ob.blocks(camera.centre, points)
    visible &= ~_segment_hits_cylinder(camera.centre, points - camera.centre, robot_xy[0], robot_xy[1],
                                       ROBOT_RADIUS, 0.0, ROBOT_HEIGHT)
    visible = visible.reshape(values.shape) & ~footprint & ~robot
    floor = visible & ~band
    n_foot = int(footprint.sum())
    return {
        'footprint_cells': n_foot,
        'footprint_free': float((values[footprint] == FREE).sum()) / max(1, n_foot),
        'footprint_free_deep': int((values[inner] == FREE).sum()),
        'footprint_not_free': float((values[footprint] != FREE).sum()) / max(1, n_foot),
        'visible_cells': int(floor.sum()),
        'visible_free': float((values[floor] == FREE).sum()) / max(1, int(floor.sum())),
        'robot_occupied': int((values[robot] == OCCUPIED).sum()),
        'resolution': res,
    }


def footprint_not_free(grid, obstacle):
    """The share of one obstacle's footprint cells that are not free (it 'appears' at >= 0.8)."""
    info = grid.info
    values = np.asarray(grid.data, np.int16).reshape(info.height, info.width)
    xs, ys = cell_centres(info)
    mask = obstacle.covers(xs, ys)
    return float((values[mask] != FREE).sum()) / max(1, int(mask.sum()))


def occupied_cells(grid):
    return set(np.flatnonzero(np.asarray(grid.data, np.int16) == OCCUPIED).tolist())


def near_cells(grid, cells, steps=1):
    """The cells (flat indices) within `steps` 8-neighbour steps of `cells`."""
    info = grid.info
    mask = np.zeros(info.width * info.height, np.uint8)
    mask[list(cells)] = 1
    grown = cv2.dilate(mask.reshape(info.height, info.width), np.ones((2 * steps + 1, 2 * steps + 1), np.uint8))
    return set(np.flatnonzero(grown.ravel()).tolist())


def lab_of(rgb01):
    px = np.array([[[rgb01[2], rgb01[1], rgb01[0]]]], np.float32)  # BGR
    return cv2.cvtColor(px, cv2.COLOR_BGR2Lab)[0, 0]


def delta_e(rgb_a, rgb_b):
    return float(np.linalg.norm(lab_of(rgb_a) - lab_of(rgb_b)))


MARKER_LIKE = [(0.05, 0.25, 0.9), (0.1, 0.75, 0.15)]  # near the blue and green balls


def random_colour(rng, floor_rgb):
    """A colour >= MIN_DELTA_E from the floor's mean: a grey, one near a marker's, or any hue."""
    for _ in range(1000):
        kind = rng.random()
        if kind < 0.3:
            g = rng.uniform(0.05, 0.95)
            rgb = (g, g, g)
        elif kind < 0.5:
            base = rng.choice(MARKER_LIKE)
            rgb = tuple(min(1.0, max(0.0, c + rng.uniform(-0.08, 0.08))) for c in base)
        else:
            rgb = tuple(rng.uniform(0.0, 1.0) for _ in range(3))
        if delta_e(rgb, floor_rgb) >= MIN_DELTA_E:
            return rgb
    raise RuntimeError('no colour found far enough from the floor')


def random_layout(seed, robot_xy, floor_rgb, area=((-0.6, 0.6), (1.5, 2.9)), count=None):
    """1-6 obstacles, clear of the robot (0.1 m) and of one another (0.05 m), seeded."""
    rng = random.Random(seed)
    n = count if count is not None else rng.randint(1, 6)
    placed = []
    tries = 0
    while len(placed) < n and tries < 5000:
        tries += 1
        shape = 'cylinder' if rng.random() < 0.4 else 'box'
        sx = rng.uniform(0.08, 0.35)
        sy = sx if shape == 'cylinder' else rng.uniform(0.08, 0.35)
        ob = Obstacle('ob%d' % len(placed), shape, rng.uniform(*area[0]), rng.uniform(*area[1]),
                      rng.uniform(-math.pi, math.pi), sx, sy, rng.uniform(0.05, 0.6), random_colour(rng, floor_rgb))
        reach = 0.5 * math.hypot(ob.size_x, ob.size_y)
        if math.hypot(ob.x - robot_xy[0], ob.y - robot_xy[1]) < ROBOT_RADIUS + reach + 0.1:
            continue
        if any(math.hypot(ob.x - o.x, ob.y - o.y) < reach + 0.5 * math.hypot(o.size_x, o.size_y) + 0.05
               for o in placed):
            continue
        placed.append(ob)
    return placed
