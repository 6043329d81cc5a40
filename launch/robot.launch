<launch>
  <!-- The real robot (shared/INTERFACES.md): CUnet hardware interface, camera capture, and
       the same vision and control as sim.launch. The CUnet interface and the vision
       pipeline arrive with their issues; the arguments are fixed now. -->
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
  <node pkg="omni_control" type="static_transform_publisher" name="world_to_odom"
        args="0 0 0 0 0 0 world odom"/>
</launch>
