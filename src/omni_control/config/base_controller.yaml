# Base controller and control loop (private parameters of the control-loop node).
# Defaults are the stack's published defaults (README).
hardware: loopback        # a hardware plugin: loopback (ideal wheels), cunet (the robot), bullet (omni_sim)
loop_rate: 500.0          # Hz
joint_states_rate: 50.0   # Hz, /joint_states
odom_rate: 50.0           # Hz, /odom and tf odom -> base_link
joints: [wheel_0_joint, wheel_1_joint, wheel_2_joint, wheel_3_joint]
odom_frame: odom
base_frame: base_link
publish_tf: true

linear:                   # per linear axis (x and y)
  max_velocity: 0.4       # m/s
  max_acceleration: 0.8   # m/s^2
  max_deceleration: 1.2   # m/s^2, slowing to a lower commanded speed
  # A stop (zero on every axis, or a command timed out): a deadman release, a lost camera,
  # a goal reached or cancelled. Harder than a slow-down: on a camera loss the time to notice
  # already costs 60 mm at 0.4 m/s, so braking gets the rest of the 100 mm (27 mm at 2.5).
  # At least max_deceleration. Carpet (0.9) grips to ~4 m/s^2 on the two wheels of an axis.
  stop_deceleration: 2.5  # m/s^2
angular:
  max_velocity: 1.5       # rad/s
  max_acceleration: 3.0   # rad/s^2
  max_deceleration: 4.5   # rad/s^2 (1.5 x acceleration, as for linear)
  stop_deceleration: 9.0  # rad/s^2 (2 x max_deceleration, as for linear)
max_wheel_speed: 14.0     # rad/s at the wheel joint; all wheels scale together beyond it
cmd_vel_timeout: 0.25     # s
sanity_factor: 10.0       # commands beyond factor x limit are refused, not clamped
inconsistency_warn: 0.05  # m/s of wheel-consistency residual before /diagnostics warns

pose_covariance_diagonal: [0.0001, 0.0001, 1000000.0, 1000000.0, 1000000.0, 0.001]
twist_covariance_diagonal: [0.0001, 0.0001, 1000000.0, 1000000.0, 1000000.0, 0.001]
