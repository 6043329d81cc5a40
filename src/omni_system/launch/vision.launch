<launch>
  <!-- The marker tracker and the obstacle sensing on /camera/image_raw + /camera/camera_info
       (from whatever provides the images), plus the static camera transform. -->
  <arg name="camera_height" default="" doc="m; empty: the extrinsics YAML's value (1.83)"/>
  <arg name="camera_tilt_deg" default="" doc="deg from the downward vertical; empty: the YAML's (45.47)"/>
  <arg name="extrinsics" default="$(find omni_vision)/config/extrinsics_seed.yaml"/>
  <arg name="floor_model" default="" doc="the obstacle sensing's saved floor model; empty or missing: the floor is learned at start"/>
  <arg name="markers" default="" doc="the tracker's colour YAML (calibrate_colours writes one); empty: omni_vision's config/markers.yaml"/>

  <include file="$(find omni_vision)/launch/tracker.launch">
    <arg name="camera_height" value="$(arg camera_height)"/>
    <arg name="camera_tilt_deg" value="$(arg camera_tilt_deg)"/>
    <arg name="extrinsics" value="$(arg extrinsics)"/>
    <arg name="floor_model" value="$(arg floor_model)"/>
    <arg name="markers" value="$(arg markers)"/>
  </include>
</launch>
