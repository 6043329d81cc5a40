# Joystick teleop (private parameters of teleop_node / the omni_control/Teleop nodelet).
# Names and meaning as in teleop_twist_joy; indices are those of sensor_msgs/Joy from joy_node
# (the layout of a common USB pad: left stick axes 0/1, right stick 2/3). -1 = none.
enable_button: 0            # hold to drive; release sends one zero command
enable_turbo_button: -1     # hold to drive with the turbo scales (enables on its own)
require_enable_button: true
axis_linear: {x: 1, y: 0}   # left stick: up = +x (forward), left = +y
scale_linear: {x: 0.3, y: 0.3}          # m/s at full deflection
scale_linear_turbo: {x: 0.4, y: 0.4}    # m/s; 0.4 is the base's speed limit
axis_angular: {yaw: 3}
scale_angular: {yaw: 1.0}               # rad/s
# The paper's push buttons to turn on the spot: they replace the stick's yaw while held.
turn_left_button: 4
turn_right_button: 5
turn_speed: 1.0             # rad/s
joy_timeout: 0.5            # s of ROS time without /joy before one zero command and silence
