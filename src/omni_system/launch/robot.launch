<launch>
  <!-- The real robot: the CUnet hardware interface to the four motor
       drivers, camera capture, and the same vision and control as sim.launch. With no
       robot, start launch/driver_sim.launch beside it: this file runs against it unchanged. -->
  <arg name="vision" default="true" doc="false runs the base alone, for driving by /cmd_vel"/>
  <arg name="video_device" default="/dev/video0" doc="a V4L2 device or a video file"/>
  <arg name="camera_info_url" default="package://omni_vision/config/seed_camera.yaml"
       doc="your camera's calibration (camera_calibration); the default is the seed camera's"/>
  <arg name="extrinsics" default="$(find omni_vision)/config/extrinsics_seed.yaml"
       doc="camera_height and camera_tilt_deg, as calibrate_extrinsics writes them; the default is the seed camera's"/>
  <arg name="camera_height" default="" doc="m; empty: the extrinsics YAML's"/>
  <arg name="camera_tilt_deg" default="" doc="deg from the downward vertical; empty: the extrinsics YAML's"/>
  <arg name="floor_model" default="" doc="the obstacle sensing's saved floor model (/omni_vision/learn_floor writes it); empty or missing: the floor is learned at start"/>
  <arg name="markers" default="" doc="the tracker's colour YAML (calibrate_colours writes one); empty: omni_vision's config/markers.yaml"/>
  <arg name="kinematics" default="" doc="a calibrated wheel geometry YAML (wheel_radius, wheel_distance; rosrun omni_control calibrate_kinematics writes it); empty: the URDF's"/>
  <arg name="joy" default="true"/>
  <arg name="joy_dev" default="/dev/input/js0"/>
  <arg name="hardware" default="cunet" doc="cunet (the motor drivers) or loopback (ideal wheels, no drivers)"/>
  <arg name="cunet_config" default="$(find omni_hw)/config/cunet.yaml" doc="transport, ports and memory map"/>
  <arg name="cunet_key" default="" doc="the bus key file (32 bytes, mode 0600; rosrun omni_hw cunet_keygen FILE); empty: cunet.yaml's key_file"/>
  <arg name="cunet_pc_port" default="" doc="UDP port of the PC station; empty: cunet.yaml's"/>
  <arg name="cunet_drivers_port" default="" doc="UDP port of the driver stations; empty: cunet.yaml's"/>
  <arg name="cunet_shm_name" default="" doc="shared-memory segment (transport shm); empty: cunet.yaml's"/>
  <!-- The paper's two-PC split (README "Two PCs"), as in sim.launch: `pc:=control` on the PC
       on the CUnet, `pc:=vision` on the camera's, against one master, clocks kept in step by
       chrony. The groups below are not indented, to keep this file's history readable. -->
  <arg name="pc" default="both"
       doc="both: everything here | vision: the camera side (capture, tracker, camera tf) | control: the rest (CUnet base; fusion, follower and teleop in their manager)"/>
  <arg name="pc_allowed_both_vision_control" value="$(eval {'both': 0, 'vision': 0, 'control': 0}[pc])"/>

  <!-- The robot runs on wall time: a /use_sim_time left true on a long-running master (a bag
       played with clock, a simulation) is reset here, and the control loop refuses real
       hardware under simulated time. -->
  <param name="/use_sim_time" value="false"/>

  <group if="$(eval pc != 'vision')">
  <include file="$(find omni_control)/launch/base.launch">
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="cunet_config" value="$(arg cunet_config)"/>
    <arg name="cunet_key" value="$(arg cunet_key)"/>
    <arg name="cunet_pc_port" value="$(arg cunet_pc_port)"/>
    <arg name="cunet_drivers_port" value="$(arg cunet_drivers_port)"/>
    <arg name="cunet_shm_name" value="$(arg cunet_shm_name)"/>
    <arg name="kinematics" value="$(arg kinematics)"/>
  </include>
  <include file="$(find omni_system)/launch/include/control_side.launch">
    <arg name="fusion" value="$(arg vision)"/>
    <arg name="joy" value="$(arg joy)"/>
    <arg name="joy_dev" value="$(arg joy_dev)"/>
  </include>
  </group>

  <!-- With vision: capture and tracker in one nodelet manager (frames are not copied); the
       control side (fusion, follower, teleop) is in control_side.launch above. -->
  <group if="$(arg vision)">
    <group if="$(eval pc != 'control')">
    <node pkg="nodelet" type="nodelet" name="camera_manager" clear_params="true" args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="capture" clear_params="true" output="screen"
          args="load omni_vision/Capture camera_manager">
      <param name="video_device" value="$(arg video_device)"/>
      <param name="camera_info_url" value="$(arg camera_info_url)"/>
    </node>
    <include file="$(find omni_vision)/launch/tracker.launch">
      <arg name="manager" value="camera_manager"/>
      <arg name="start_manager" value="false"/>
      <arg name="load_description" value="$(eval pc == 'vision')"/>
      <arg name="extrinsics" value="$(arg extrinsics)"/>
      <arg name="camera_height" value="$(arg camera_height)"/>
      <arg name="camera_tilt_deg" value="$(arg camera_tilt_deg)"/>
      <arg name="floor_model" value="$(arg floor_model)"/>
      <arg name="markers" value="$(arg markers)"/>
    </include>
    </group>
  </group>
  <!-- The base alone: world -> odom stays identity, and teleop drives /cmd_vel directly. -->
  <group unless="$(eval vision or pc == 'vision')">
    <node pkg="tf2_ros" type="static_transform_publisher" name="world_to_odom" clear_params="true"
          args="0 0 0 0 0 0 world odom"/>
    <include file="$(find omni_control)/launch/teleop.launch">
      <arg name="joy" value="$(arg joy)"/>
      <arg name="joy_dev" value="$(arg joy_dev)"/>
      <arg name="cmd_vel" value="cmd_vel"/>
    </include>
  </group>
</launch>
