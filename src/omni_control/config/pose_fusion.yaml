# Pose fusion (private parameters of omni_control/PoseFusion). Times are ROS time, seconds.
world_frame: world
odom_frame: odom
base_frame: base_link
# world -> odom until the first camera fix (the start pose, if odometry starts at zero there).
initial_x: 0.0
initial_y: 0.0
initial_yaw: 0.0
# A fix stamped later than now + max_future is refused (camera clock ahead?).
max_future: 0.05
# A fix stamped earlier than now - max_age is refused (clock behind, or a huge latency).
max_age: 1.0
# Odometry kept for looking up the pose at a fix's stamp; at least max_age.
history_length: 2.0
# How far odometry may be extrapolated past its newest sample (a fix that beat odometry in).
max_extrapolation: 0.05
# /omni_control/pose falls silent when the last accepted fix is older than this: 2.25 frame
# periods at 30 fps, so one frame may be lost (or a fix be 40 ms late) without a gap. The
# follower bridges short gaps (its pose_timeout) and stops on a longer silence: this plus
# pose_timeout is the time to notice a lost camera, 0.145 s or 58 mm at 0.4 m/s, which with
# the base's stop braking keeps a camera loss within 100 mm. Capture stamps a frame when it
# is read, so the stamp's age is the pipeline's, not the camera's exposure latency.
camera_timeout: 0.075       # s, at most 1
# Share of each fix's innovation taken, in (0, 1]; 1 takes each fix whole.
correction_gain: 1.0
# While an obstacle hides the heading ball, the tracker publishes the centre ball's position
# alone (/omni_vision/position); it is taken with the odometry's heading for at most this long
# after the last full fix (s, at most 10). The wheels' heading drifts by well under 0.1 deg a
# second on the carpet.
max_heading_age: 2.0
