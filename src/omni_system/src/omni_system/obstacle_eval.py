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

Navigation truth: what an obstacle blocks for a planner that treats hidden floor as an obstacle
(blocked_polygon: the footprint and the floor its top hides from the true camera), grown by the
robot's footprint radius and the safety margin; the robot's centre reaches the workspace cells
(2 cm) connected to its own round what is blocked (reachable_cells). unknown_floor_cost compares
that with footprints alone.
"""
import math
import random

import cv2
import numpy as np

ROBOT_RADIUS = 0.165  # m: the tyres' reach (omni.urdf)
FOOTPRINT_RADIUS, SAFETY_MARGIN = 0.1724, 0.05  # m: the planner's inflation (robot_footprint, follower.yaml)
WORKSPACE = ((-0.7, 0.7), (1.0, 3.0))  # m: x and y ranges of the goal workspace in world
SEED_CAMERA = (0.0, 0.0, 1.83)  # m: the true camera's centre in world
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


def free_footprint_cells(grid, obstacles):
    """The free cells obstacles stand on, as (name, x, y, deep): for telling where a map fails."""
    info = grid.info
    values = np.asarray(grid.data, np.int16).reshape(info.height, info.width)
    xs, ys = cell_centres(info)
    out = []
    for ob in obstacles:
        foot = ob.covers(xs, ys)
        inner = cv2.erode(foot.astype(np.uint8), np.ones((3, 3), np.uint8), borderValue=0).astype(bool)
        for i, j in np.argwhere(foot & (values == FREE)):
            out.append((ob.name, float(xs[i, j]), float(ys[i, j]), bool(inner[i, j])))
    return out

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


def blocked_polygon(ob, camera_centre):
    """What an obstacle takes from the floor for the true camera: its footprint and the floor its
    top hides (the convex hull of the footprint and of its top's corners cast onto the floor)."""
    corners = footprint_polygon(ob)
    h = camera_centre[2]
    k = h / (h - ob.height)
    cast = [(camera_centre[0] + (x - camera_centre[0]) * k, camera_centre[1] + (y - camera_centre[1]) * k)
            for x, y in corners]
    return convex_hull(corners + cast)


def convex_hull(points):
    pts = sorted(set((float(x), float(y)) for x, y in points))
    if len(pts) < 3:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def grow(polygon, r, sides=48):
    """The convex polygon grown by r: a circumscribed polygon round each vertex, hulled (at most
    r (1 / cos(pi / sides) - 1) too large: 0.2 % at 48 sides)."""
    rr = r / math.cos(math.pi / sides)
    return convex_hull([(x + rr * math.cos(2 * math.pi * (k + 0.5) / sides), y + rr * math.sin(2 * math.pi * (k + 0.5) / sides))
                        for x, y in polygon for k in range(sides)])


def _crosses(a, b, poly, eps=1e-9):
    """Whether segment a-b passes through the interior of convex counter-clockwise `poly`."""
    t0, t1 = 0.0, 1.0
    d = (b[0] - a[0], b[1] - a[1])
    for i in range(len(poly)):
        p, q = poly[i], poly[(i + 1) % len(poly)]
        n = (q[1] - p[1], -(q[0] - p[0]))  # outward normal of a counter-clockwise edge
        num = n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1])
        den = n[0] * d[0] + n[1] * d[1]
        if abs(den) < 1e-15:
            if num < eps:
                return False
            continue
        t = num / den
        if den > 0:
            t1 = min(t1, t)
        else:
            t0 = max(t0, t)
        if t0 >= t1 - eps:
            return False
    return t1 - t0 > eps


def shortest_path(start, goal, polygons):
    """The exact shortest path length from start to goal round convex `polygons` (a visibility
    graph over their vertices)."""
    nodes = [tuple(start), tuple(goal)] + [v for p in polygons for v in p]
    n = len(nodes)
    dist = [math.inf] * n
    dist[0] = 0.0
    done = [False] * n
    for _ in range(n):
        u = min((i for i in range(n) if not done[i]), key=lambda i: dist[i], default=None)
        if u is None or dist[u] == math.inf:
            break
        done[u] = True
        if u == 1:
            return dist[1]
        for v in range(n):
            if done[v]:
                continue
            a, b = nodes[u], nodes[v]
            if any(_crosses(a, b, p) for p in polygons):
                continue
            dist[v] = min(dist[v], dist[u] + math.hypot(b[0] - a[0], b[1] - a[1]))
    return dist[1]


def footprint_polygon(ob, sides=32):
    """An obstacle's footprint as a counter-clockwise convex polygon."""
    c, s = math.cos(ob.yaw), math.sin(ob.yaw)
    hx, hy = 0.5 * ob.size_x, 0.5 * ob.size_y
    if ob.shape == 'cylinder':
        return [(ob.x + hx * math.cos(a), ob.y + hx * math.sin(a)) for a in np.linspace(0, 2 * math.pi, sides, False)]
    return [(ob.x + c * dx - s * dy, ob.y + s * dx + c * dy) for dx, dy in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]


def inside_polygon(poly, xs, ys):
    """Whether points (arrays xs, ys) lie inside the counter-clockwise convex `poly`."""
    ok = np.ones(np.broadcast(xs, ys).shape, bool)
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        ok &= (b[0] - a[0]) * (ys - a[1]) - (b[1] - a[1]) * (xs - a[0]) >= 0
    return ok


def workspace_cells(res=0.02, workspace=WORKSPACE):
    """The centres of the workspace's cells: arrays xs, ys of shape (nx, ny)."""
    nx = int(round((workspace[0][1] - workspace[0][0]) / res))
    ny = int(round((workspace[1][1] - workspace[1][0]) / res))
    xs = workspace[0][0] + (np.arange(nx) + 0.5) * res
    ys = workspace[1][0] + (np.arange(ny) + 0.5) * res
    return np.meshgrid(xs, ys, indexing='ij')


def reachable_cells(robot, grown, res=0.02, workspace=WORKSPACE):
    """The workspace cells (centres, as a list of (x, y)) the robot's centre reaches from `robot`
    (4-connected) round the convex polygons `grown`, and the count of all workspace cells."""
    xs, ys = workspace_cells(res, workspace)
    free = np.ones(xs.shape, bool)
    for g in grown:
        free &= ~inside_polygon(g, xs, ys)
    nx, ny = free.shape
    start = (min(nx - 1, max(0, int((robot[0] - workspace[0][0]) / res))),
             min(ny - 1, max(0, int((robot[1] - workspace[1][0]) / res))))
    # Depth-first from the robot's cell, in the order cells are taken (a seeded goal draw
    # depends on it).
    seen = np.zeros_like(free)
    stack = [start]
    seen[start] = True
    out = []
    while stack:
        i, j = stack.pop()
        if free[i, j]:
            out.append((float(xs[i, j]), float(ys[i, j])))
        for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= a < nx and 0 <= b < ny and not seen[a, b] and free[a, b]:
                seen[a, b] = True
                stack.append((a, b))
    return out, free.size


def navigation_blocked(layout, camera_centre=SEED_CAMERA, inflation=FOOTPRINT_RADIUS + SAFETY_MARGIN, sides=24):
    """What each obstacle blocks for the planner, grown by the inflation."""
    return [grow(blocked_polygon(o, camera_centre), inflation, sides=sides) for o in layout]


def unknown_floor_cost(layout, robot, camera_centre=SEED_CAMERA, inflation=FOOTPRINT_RADIUS + SAFETY_MARGIN):
    """The share of the floor the robot could reach if only the footprints blocked it (grown
    alike) that it cannot reach because the floor hidden from the camera is blocked too."""
    truly, _ = reachable_cells(robot, [grow(footprint_polygon(o), inflation, sides=24) for o in layout])
    seen, _ = reachable_cells(robot, navigation_blocked(layout, camera_centre, inflation))
    return 1.0 - len(seen) / float(len(truly)) if truly else 0.0


def nav_layout(seed, robot, floor_rgb=(0.5, 0.45, 0.4), min_share=0.25, min_goal_distance=0.3):
    """The navigation evaluation's layout `seed`: 2-6 obstacles with at least `min_share` of the
    workspace reachable from `robot`, and a goal drawn uniformly over the reachable cells at least
    `min_goal_distance` from it. Returns (layout, grown, share, goal, shortest)."""
    rng = random.Random(1000 + seed)
    for attempt in range(50):
        layout = random_layout(seed * 100 + attempt, robot, floor_rgb, count=rng.randint(2, 6))
        grown = navigation_blocked(layout)
        reachable, total = reachable_cells(robot, grown)
        share = len(reachable) / float(total)
        if share < min_share:
            continue
        cells = [c for c in reachable if math.hypot(c[0] - robot[0], c[1] - robot[1]) >= min_goal_distance]
        if not cells:
            continue
        goal = rng.choice(cells)
        shortest = shortest_path(robot, goal, grown)
        if shortest < math.inf:
            break
    return layout, grown, share, goal, shortest
