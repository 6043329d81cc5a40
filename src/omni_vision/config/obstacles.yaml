# Obstacle sensing (private parameters of omni_vision/ObstacleSensor). The thresholds are
# also live through dynamic_reconfigure (cfg/ObstacleParams.cfg).
# Segmentation against the learned floor: an obstacle pixel differs from the floor's mean by
# more than max(min_diff, k_sigma x its learned noise), in gain-normalised B + G + R.
k_sigma: 4.0
min_diff: 20.0
open_px: 3
close_px: 5
gain_inlier: 0.08
# The footprint: occupied from an obstacle's near edge to max_obstacle_depth along the
# camera ray, hidden floor (unknown) beyond; max_obstacle_height bounds what one obstacle hides.
max_obstacle_height: 0.6   # m
max_obstacle_depth: 0.35   # m
# Free cells this many 8-neighbour steps from an occupied one are published as the edge margin
# (50, not free, below the usual occupied threshold): a cell whose centre is just inside an edge
# has a floor pixel that straddles it.
edge_cells: 1
# The map: cells of resolution over the camera's view of the floor, out to max_range.
resolution: 0.02   # m
max_range: 6.0     # m from the point below the camera
publish_every: 1   # publish the map every Nth frame (30 fps / 1)
# Floor learning: frames to learn from (at start without a model, and on learn_floor).
learn_frames: 30
# The robot's self-mask: its URDF hull grown by robot_margin; a pose older than pose_timeout
# is stale: the robot is then masked where it was last seen, grown by lost_margin.
robot_margin: 0.03  # m
pose_timeout: 0.5   # s
lost_margin: 0.1    # m
