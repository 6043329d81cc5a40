# make demo-obstacle: the seed run with a box midway on the seed line (0, 1.2) -> (0.4, 2.0).
- {name: box, shape: box, x: 0.2, y: 1.6, yaw: 0.0, size_x: 0.25, size_y: 0.25, height: 0.15, rgb: [0.8, 0.35, 0.2]}
