<library path="lib/libomni_control_nodelets">
  <class name="omni_control/ControlLoop" type="omni_control::ControlLoopNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Fixed-rate control loop: hardware read, base controller (cmd_vel through inverse
      kinematics, limits, timeout), hardware write; publishes joint_states, odom and tf.
    </description>
  </class>
</library>
