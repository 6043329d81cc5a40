<library path="lib/libomni_control_nodelets">
  <class name="omni_control/ControlLoop" type="omni_control::ControlLoopNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Fixed-rate control loop: hardware read, base controller (cmd_vel through inverse
      kinematics, limits, timeout), hardware write; publishes joint_states, odom and tf.
    </description>
  </class>
  <class name="omni_control/PoseFusion" type="omni_control::PoseFusionNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Camera + odometry fusion: broadcasts tf world -> odom (latency-compensated camera
      correction) and publishes the fused pose /omni_control/pose while fixes are fresh.
    </description>
  </class>
  <class name="omni_control/Teleop" type="omni_control::TeleopNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Joystick teleop: sensor_msgs/Joy on joy -> geometry_msgs/Twist on teleop/cmd_vel, with
      teleop_twist_joy's enable/turbo buttons and axis maps, turn buttons and a joy timeout.
    </description>
  </class>
  <class name="omni_control/Follower" type="omni_control::FollowerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Goal inputs (/move_base_simple/goal, /move_base action), straight-line trajectory with
      PID feedback (paper eq. 2), and the command mux (teleop over follower) to /cmd_vel.
    </description>
  </class>
</library>
