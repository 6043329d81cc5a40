<launch>
  <!-- Camera + odometry fusion: tf world -> odom and /omni_control/pose, from /omni_vision/pose
       and /odom. Loaded into a nodelet manager when `manager` is set, else its own process.
       Shared by sim.launch and robot.launch. -->
  <arg name="manager" default="" doc="nodelet manager to load into; empty: a standalone node"/>
  <arg name="config" default="$(find omni_control)/config/pose_fusion.yaml"/>
  <arg name="initial_x" default="0.0" doc="world -> odom until the first fix (m)"/>
  <arg name="initial_y" default="0.0"/>
  <arg name="initial_yaw" default="0.0" doc="rad"/>
  <arg name="pose_topic" default="/omni_vision/pose" doc="camera fixes in"/>

  <node name="pose_fusion" clear_params="true" output="screen" required="true"
        pkg="$(eval 'omni_control' if manager == '' else 'nodelet')"
        type="$(eval 'pose_fusion_node' if manager == '' else 'nodelet')"
        args="$(eval '' if manager == '' else 'load omni_control/PoseFusion ' + manager)">
    <!-- A nodelet's loader needs no clock (the nodelet runs on its manager's): spare it the
         simulator's /clock traffic. -->
    <remap if="$(eval manager != '')" from="/clock" to="/clock_unused"/>
    <rosparam command="load" file="$(arg config)"/>
    <param name="initial_x" value="$(arg initial_x)"/>
    <param name="initial_y" value="$(arg initial_y)"/>
    <param name="initial_yaw" value="$(arg initial_yaw)"/>
    <remap from="omni_vision/pose" to="$(arg pose_topic)"/>
  </node>
</launch>
