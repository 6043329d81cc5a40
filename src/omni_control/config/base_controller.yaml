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

# Runaway stop: a wheel turning against its command, or beyond it, and getting worse for
# `cycles` control cycles in a row cuts every drive (a motor or an encoder reversed on its own
# makes the driver's speed loop positive feedback: a zero command does not stop it).
runaway:
  min_command: 0.3        # rad/s: a smaller command counts as holding the wheel
  against_speed: 0.3      # rad/s against the command (a reversal's lag stays below, and shrinks)
  over_speed: 2.0         # rad/s beyond the command (a push or a stop's lag does not keep growing)
  cycles: 2               # 4 ms at 500 Hz
# The single-wheel test (/omni_control/test_wheel) of the wiring check, on a lifted robot.
wheel_test:
  max_speed: 1.0          # rad/s
  max_angle: 3.14159265   # rad: half a turn
  max_timeout: 10.0       # s
  settle: 0.3             # s at zero after turning, before the result
  release: 0.05           # s with the drive off after settling: clears a blocked wheel's stored push
  moving_fraction: 0.2    # of the angle: less is not moving; less than 1 - this is slow
