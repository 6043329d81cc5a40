<launch>
  <!-- The marker tracker alone on /camera/image_raw + /camera/camera_info, plus the
       static camera transform (shared/INTERFACES.md). Filled in by the vision issue. -->
  <arg name="camera_height" default="1.83"/>
  <arg name="camera_tilt_deg" default="45.47"/>
</launch>
