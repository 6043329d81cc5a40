# One obstacle of the simulated world: a vertical box or cylinder standing on the floor.
# It is at (x, y, yaw) at time `since` and moves at (vx, vy): at time t it is at
# (x + vx (t - since), y + vy (t - since)).
string name
string shape      # box | cylinder
float64 x
float64 y
float64 yaw
float64 size_x    # m; a cylinder's diameter
float64 size_y
float64 height
float64[3] rgb
float64 vx
float64 vy
time since
