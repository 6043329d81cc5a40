# Obstacles for sim.launch obstacles:=FILE: a list, each a vertical box or cylinder on the floor.
# name and shape (box | cylinder); x, y, yaw (m, rad, in world); size_x, size_y (m; a cylinder's
# diameter is size_x), height (m); rgb (0-1; default grey); vx, vy (m/s, at most 0.2; default 0).
- {name: crate, shape: box, x: 0.45, y: 2.3, yaw: 0.3, size_x: 0.25, size_y: 0.18, height: 0.30, rgb: [0.75, 0.45, 0.2]}
- {name: bin, shape: cylinder, x: -0.4, y: 2.6, size_x: 0.22, height: 0.45, rgb: [0.35, 0.35, 0.38]}
- {name: stool, shape: box, x: -0.35, y: 1.7, size_x: 0.16, height: 0.12, rgb: [0.85, 0.85, 0.8]}
