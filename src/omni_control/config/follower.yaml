# Trajectory follower, goal inputs and command mux (private parameters of the follower).
rate: 50.0                  # Hz: control steps, on ROS time
world_frame: world
pose_topic: /omni_control/pose   # nav_msgs/Odometry of base_link in world (pose fusion)
# In simulation (use_sim_time) the follower is a lockstep client of the simulator, so a
# run is the same at any sim_speed.
lockstep: true
# Lockstep only: the simulated camera's lockstep client. Each of its frames between two steps
# gets a step of its own on the fix's fused pose; "" steps at `rate` only.
camera_sync_client: /sim_camera

# The trajectory runs at 95 % of the base controller's linear limits (base_controller.yaml:
# 0.4 m/s, 0.8 / 1.2 m/s^2 per axis) and 90 % of its angular ones (1.5 rad/s, 3 / 4.5 rad/s^2),
# leaving the rest of every axis to the feedback, so that the base's own limiter never clips a
# correction. At 100 % it does: a 0.5 m square at 0.4 m/s ends 8 mm off its path, against 4 mm.
trajectory:
  linear: {max_velocity: 0.38, max_acceleration: 0.76, max_deceleration: 1.14}
  angular: {max_velocity: 1.35, max_acceleration: 2.7, max_deceleration: 4.0}

# Paths (the follow_path action, the path topic, rviz waypoints; a goal is a path of one
# waypoint). Live-tunable too.
path:
  max_lateral_acceleration: 0.5   # m/s^2 on curves: 0.3 m/s round r 0.4 m takes 0.23
  max_jerk: 0.0                   # m/s^3 along the path; 0 = no jerk limit
  corner_angle: 0.17453292519943295  # rad (10 deg): a sharper turn between segments is a corner
  corner_tolerance: 0.0           # m: 0 stops at every corner; more cuts corners by at most that

# Paper eq. 2 per world axis (x and y share the linear gains). Kp = 3/s puts the loop's
# corner well below the 50 Hz pose rate and the base's ramps; Ki removes the creep offset.
linear:  {kp: 3.0, ki: 2.0, kd: 0.0, integral_limit: 0.05, output_limit: 0.15, derivative_filter: 0.04}
angular: {kp: 3.0, ki: 2.0, kd: 0.0, integral_limit: 0.2, output_limit: 0.6, derivative_filter: 0.04}
feedforward_lead: 0.02      # s: the reference velocity one control period ahead

xy_tolerance: 0.002         # m
yaw_tolerance: 0.004        # rad (0.23 deg)
settle_time: 0.2            # s within both tolerances
pose_timeout: 0.05          # s: an older pose is stale; stop and hold the goal. The fused pose
                            # comes with every odometry message (50 Hz) while the camera is fresh
                            # (the fusion's own camera_timeout), so 2.5 periods cover a dead fusion
                            # or a fix a frame late; on a camera loss the two timeouts add up.
                            # At most 1 s.
max_future: 0.05            # s a pose's stamp may be ahead of ROS time; a later one is refused
                            # (a clock ahead) and counts as no pose
lost_timeout: 2.0           # s of stale pose before the goal is aborted
max_tracking_error: 0.1     # m behind the reference before the goal is aborted (blocked)
settle_timeout: 10.0        # s after the trajectory's end before the goal is aborted

# The control loop's hardware health on /diagnostics: an ERROR (or STALE) aborts the running
# goal with "hardware fault: <message>", and goals are refused until it is OK again. "" = not watched.
hardware_status: "control_loop: hardware"

# Goals are accepted inside this polygon of world (x, y) vertices, less the margin.
# The default is the stack's published workspace, which the seed camera sees whole.
workspace: [-0.7, 1.0,  0.7, 1.0,  0.7, 3.0,  -0.7, 3.0]
workspace_margin: 0.0       # m

# Command mux: teleop outranks the follower.
teleop_topic: /teleop/cmd_vel
teleop_timeout: 0.5         # s
follower_timeout: 0.1       # s (the follower commands every control step)
