#!/usr/bin/env python3
"""What blocking unknown floor costs: over the navigation evaluation's seeded layouts (make
nav-eval's, seen from the seed start), the share of the floor the robot could reach if only the
obstacles' footprints blocked it that it cannot reach because the planner also blocks the floor
the obstacles hide from the camera. Both are inflated alike (footprint radius + safety margin).
Truth only; no ROS graph.

  unknown_floor_cost.py [--layouts N] [--start X,Y]
"""
import argparse

import numpy as np

from omni_system import obstacle_eval as ev


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--layouts', type=int, default=50)
    ap.add_argument('--start', default='0,1.2', help='the robot in world, m (default: the seed start)')
    args = ap.parse_args()
    robot = tuple(float(v) for v in args.start.split(','))
    costs = np.array([ev.unknown_floor_cost(ev.nav_layout(seed, robot)[0], robot) for seed in range(args.layouts)])
    print('unknown floor blocked: %d layouts; reachable free floor lost %.1f %% mean, %.1f %% median, %.1f %% at '
          'worst; none lost in %d of them' % (len(costs), 100 * costs.mean(), 100 * np.median(costs),
                                              100 * costs.max(), int((costs < 1e-9).sum())))


if __name__ == '__main__':
    main()
