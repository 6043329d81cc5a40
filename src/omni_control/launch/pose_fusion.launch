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

  <node if="$(eval manager == '')" pkg="omni_control" type="pose_fusion_node" name="pose_fusion"
        output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="initial_x" value="$(arg initial_x)"/>
    <param name="initial_y" value="$(arg initial_y)"/>
    <param name="initial_yaw" value="$(arg initial_yaw)"/>
    <remap from="omni_vision/pose" to="$(arg pose_topic)"/>
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="pose_fusion" output="screen"
        args="load omni_control/PoseFusion $(arg manager)" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="initial_x" value="$(arg initial_x)"/>
    <param name="initial_y" value="$(arg initial_y)"/>
    <param name="initial_yaw" value="$(arg initial_yaw)"/>
    <remap from="omni_vision/pose" to="$(arg pose_topic)"/>
  </node>
</launch>
