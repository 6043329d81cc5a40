#!/usr/bin/env python3
"""omni_system.obstacle_eval on made-up maps whose errors are known: a perfect map scores
perfectly, free cells deep in a footprint are found, floor hidden behind a tall box is not
counted as visible, the robot's own occupied cells are counted, and layouts keep their
colour, size and clearance rules. No ROS graph needed."""
import math
import sys
import unittest

import numpy as np
from nav_msgs.msg import OccupancyGrid

from omni_system import obstacle_eval as ev

CAMERA = ev.TrueCamera(1.83, math.radians(45.47), [343.0, 0, 160.0, 0, 343.0, 120.0, 0, 0, 1], 320, 240)
FLOOR_RGB = (0.5, 0.45, 0.4)


def grid_of(values, res=0.02, x0=-1.0, y0=0.8):
    g = OccupancyGrid()
    g.info.resolution = res
    g.info.height, g.info.width = values.shape
    g.info.origin.position.x, g.info.origin.position.y = x0, y0
    g.info.origin.orientation.w = 1.0
    g.data = values.astype(np.int8).ravel().tolist()
    return g


def truth_map(obstacles, robot_xy, shape=(120, 100)):
    """Occupied on the footprints, unknown where hidden, free elsewhere in view."""
    g = grid_of(np.zeros(shape, np.int16))
    xs, ys = ev.cell_centres(g.info)
    values = np.zeros(shape, np.int16)
    pts = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1)
    hidden = np.zeros(xs.size, bool)
    for ob in obstacles:
        hidden |= ob.blocks(CAMERA.centre, pts)
    values[hidden.reshape(shape)] = ev.UNKNOWN
    values[~CAMERA.in_image(pts).reshape(shape)] = ev.UNKNOWN
    for ob in obstacles:
        values[ob.covers(xs, ys)] = ev.OCCUPIED
    return grid_of(values)


class ObstacleEval(unittest.TestCase):
    def setUp(self):
        self.box = ev.Obstacle('box', 'box', 0.2, 2.0, 0.3, 0.3, 0.2, 0.4, (0.8, 0.1, 0.1))
        self.can = ev.Obstacle('can', 'cylinder', -0.4, 1.6, 0.0, 0.2, 0.0, 0.1, (0.2, 0.2, 0.2))
        self.robot = (0.0, 1.2)

    def test_a_perfect_map_scores_perfectly(self):
        g = truth_map([self.box, self.can], self.robot)
        m = ev.evaluate(g, [self.box, self.can], self.robot, CAMERA)
        self.assertGreater(m['footprint_cells'], 200)
        self.assertEqual(m['footprint_free'], 0.0)
        self.assertEqual(m['footprint_free_deep'], 0)
        self.assertEqual(m['visible_free'], 1.0)
        self.assertGreater(m['visible_cells'], 5000)
        self.assertEqual(m['robot_occupied'], 0)

    def test_free_cells_inside_a_footprint_are_found_and_edge_ones_told_apart(self):
        g = truth_map([self.box], self.robot)
        values = np.asarray(g.data, np.int16).reshape(g.info.height, g.info.width)
        xs, ys = ev.cell_centres(g.info)
        inside = self.box.covers(xs, ys)
        centre = np.unravel_index(np.argmin((xs - 0.2) ** 2 + (ys - 2.0) ** 2), xs.shape)
        values[centre] = ev.FREE
        m = ev.evaluate(grid_of(values), [self.box], self.robot, CAMERA)
        self.assertEqual(m['footprint_free_deep'], 1)
        self.assertAlmostEqual(m['footprint_free'], 1.0 / inside.sum())
        # An edge cell (a neighbour outside) is free but not deep.
        values[centre] = ev.OCCUPIED
        edge = np.argwhere(inside & ~np.roll(inside, 1, axis=1))[0]
        values[tuple(edge)] = ev.FREE
        m = ev.evaluate(grid_of(values), [self.box], self.robot, CAMERA)
        self.assertEqual(m['footprint_free_deep'], 0)
        self.assertGreater(m['footprint_free'], 0.0)

    def test_floor_behind_a_tall_box_is_not_visible_floor(self):
        g = truth_map([self.box], self.robot)
        hidden = (np.asarray(g.data, np.int16) == ev.UNKNOWN).sum()
        # A 0.4 m box seen from 1.83 m hides about 0.4 / (1.83 - 0.4) of its distance behind it.
        self.assertGreater(hidden, 100)
        m = ev.evaluate(g, [self.box], self.robot, CAMERA)
        self.assertEqual(m['visible_free'], 1.0)  # the hidden cells did not count against it
        # Marking visible floor unknown does count.
        values = np.asarray(g.data, np.int16).reshape(g.info.height, g.info.width)
        xs, ys = ev.cell_centres(g.info)
        values[(np.abs(xs + 0.3) < 0.1) & (np.abs(ys - 2.4) < 0.1)] = ev.UNKNOWN
        m = ev.evaluate(grid_of(values), [self.box], self.robot, CAMERA)
        self.assertLess(m['visible_free'], 1.0)

    def test_the_robot_occupying_its_own_cells_is_counted(self):
        g = truth_map([], self.robot)
        values = np.asarray(g.data, np.int16).reshape(g.info.height, g.info.width)
        xs, ys = ev.cell_centres(g.info)
        values[(xs - 0.0) ** 2 + (ys - 1.2) ** 2 < 0.05 ** 2] = ev.OCCUPIED
        m = ev.evaluate(grid_of(values), [], self.robot, CAMERA)
        self.assertGreater(m['robot_occupied'], 10)

    def test_near_cells_grow_by_whole_cells(self):
        g = grid_of(np.zeros((10, 10), np.int16))
        self.assertEqual(ev.near_cells(g, {55}), {44, 45, 46, 54, 55, 56, 64, 65, 66})
        self.assertEqual(len(ev.near_cells(g, {0}, steps=2)), 9)

    def test_layouts_keep_their_rules(self):
        for seed in range(30):
            layout = ev.random_layout(seed, self.robot, FLOOR_RGB)
            self.assertTrue(1 <= len(layout) <= 6)
            for ob in layout:
                self.assertTrue(0.08 <= ob.size_x <= 0.35 and 0.08 <= ob.size_y <= 0.35)
                self.assertTrue(0.05 <= ob.height <= 0.6)
                self.assertGreaterEqual(ev.delta_e(ob.rgb, FLOOR_RGB), ev.MIN_DELTA_E)
                self.assertGreater(math.hypot(ob.x - self.robot[0], ob.y - self.robot[1]), ev.ROBOT_RADIUS + 0.1)
        self.assertEqual([o.request() for o in ev.random_layout(7, self.robot, FLOOR_RGB)],
                         [o.request() for o in ev.random_layout(7, self.robot, FLOOR_RGB)])
        self.assertAlmostEqual(ev.delta_e((0.5, 0.5, 0.5), (0.5, 0.5, 0.5)), 0.0)


    def test_reachability_round_blocked_floor(self):
        cells, total = ev.reachable_cells(self.robot, [])
        self.assertEqual(total, 70 * 100)  # the 1.4 x 2.0 m workspace at 2 cm
        self.assertEqual(len(cells), total)
        # A wall across the whole workspace at y = 2.0 leaves the robot the cells below it.
        wall = [(-1.0, 1.95), (1.0, 1.95), (1.0, 2.05), (-1.0, 2.05)]
        cells, _ = ev.reachable_cells(self.robot, [wall])
        self.assertEqual(len(cells), 70 * 47)
        self.assertTrue(all(y < 1.95 for _, y in cells))

    def test_unknown_floor_cost(self):
        self.assertEqual(ev.unknown_floor_cost([], self.robot), 0.0)
        # A box 1 mm high hides next to nothing.
        flat = ev.Obstacle('flat', 'box', 0.2, 2.0, 0.3, 0.3, 0.2, 0.001, (0.8, 0.1, 0.1))
        self.assertLess(ev.unknown_floor_cost([flat], self.robot), 0.002)
        # A 0.4 m box standing alone costs exactly the floor its inflated shadow adds to its
        # inflated footprint: nothing beyond it is cut off.
        r = ev.FOOTPRINT_RADIUS + ev.SAFETY_MARGIN
        xs, ys = ev.workspace_cells()
        shadow = ev.inside_polygon(ev.grow(ev.blocked_polygon(self.box, ev.SEED_CAMERA), r, sides=24), xs, ys) & \
            ~ev.inside_polygon(ev.grow(ev.footprint_polygon(self.box), r, sides=24), xs, ys)
        truly, _ = ev.reachable_cells(self.robot, [ev.grow(ev.footprint_polygon(self.box), r, sides=24)])
        self.assertGreater(shadow.sum(), 300)
        self.assertAlmostEqual(ev.unknown_floor_cost([self.box], self.robot), shadow.sum() / float(len(truly)))
        # In the navigation layout 2 the shadows close gaps the robot could drive through, and cut
        # off more floor than they cover.
        layout = ev.nav_layout(2, self.robot)[0]
        blocked = np.zeros(xs.shape, bool)
        for g in ev.navigation_blocked(layout):
            blocked |= ev.inside_polygon(g, xs, ys)
        for o in layout:
            blocked &= ~ev.inside_polygon(ev.grow(ev.footprint_polygon(o), r, sides=24), xs, ys)
        truly, _ = ev.reachable_cells(self.robot, [ev.grow(ev.footprint_polygon(o), r, sides=24) for o in layout])
        seen, _ = ev.reachable_cells(self.robot, ev.navigation_blocked(layout))
        self.assertGreater(len(truly) - len(seen), 1.2 * blocked.sum())
        self.assertAlmostEqual(ev.unknown_floor_cost(layout, self.robot), 1.0 - len(seen) / float(len(truly)))


if __name__ == '__main__':
    if any(arg.startswith('--gtest_output=xml:') for arg in sys.argv):
        import rosunit
        rosunit.unitrun('omni_system', 'test_obstacle_eval', ObstacleEval)
    else:
        unittest.main()
