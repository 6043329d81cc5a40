<launch>
  <!-- The real robot (shared/INTERFACES.md): CUnet hardware interface, camera capture, and
       the same vision and control as sim.launch. The CUnet interface and the camera
       pipeline arrive with their issue; the arguments are fixed now. -->
  <arg name="vision" default="true" doc="false runs the base alone, for driving by /cmd_vel"/>
  <arg name="video_device" default="/dev/video0" doc="a V4L2 device or a video file"/>
  <arg name="camera_info_url" default=""/>
  <arg name="camera_height" default="1.83"/>
  <arg name="camera_tilt_deg" default="45.47"/>
  <arg name="joy" default="true"/>
  <arg name="joy_dev" default="/dev/input/js0"/>
  <arg name="hardware" default="loopback" doc="until the CUnet interface lands: loopback"/>

  <include file="$(find omni_control)/launch/base.launch">
    <arg name="hardware" value="$(arg hardware)"/>
  </include>
  <node pkg="omni_control" type="static_transform_publisher" name="world_to_map"
        args="0 0 0 0 0 0 world map"/>

  <!-- With vision: the fusion (world -> odom), the follower with the command mux, and teleop
       through it. The camera capture and the tracker join with the CUnet issue. -->
  <group if="$(arg vision)">
    <include file="$(find omni_control)/launch/pose_fusion.launch"/>
    <include file="$(find omni_control)/launch/follower.launch"/>
    <include file="$(find omni_control)/launch/teleop.launch">
      <arg name="joy" value="$(arg joy)"/>
      <arg name="joy_dev" value="$(arg joy_dev)"/>
    </include>
  </group>
  <!-- The base alone: world -> odom stays identity, and teleop drives /cmd_vel directly. -->
  <group unless="$(arg vision)">
    <node pkg="omni_control" type="static_transform_publisher" name="world_to_odom"
          args="0 0 0 0 0 0 world odom"/>
    <include file="$(find omni_control)/launch/teleop.launch">
      <arg name="joy" value="$(arg joy)"/>
      <arg name="joy_dev" value="$(arg joy_dev)"/>
      <arg name="cmd_vel" value="cmd_vel"/>
    </include>
  </group>
</launch>
