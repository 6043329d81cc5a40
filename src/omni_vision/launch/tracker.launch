<launch>
  <!-- The marker tracker and the obstacle sensing on /camera/image_raw + /camera/camera_info,
       in a nodelet manager (its own, or the camera's), plus the static camera transform. Used
       by the top-level vision.launch, sim.launch and robot.launch. -->
  <arg name="camera_height" default="" doc="m; empty: the extrinsics YAML's value"/>
  <arg name="camera_tilt_deg" default="" doc="deg from the downward vertical; empty: the YAML's"/>
  <arg name="extrinsics" default="$(find omni_vision)/config/extrinsics_seed.yaml"/>
  <arg name="markers" default="" doc="the colour YAML (calibrate_colours writes one); empty: config/markers.yaml"/>
  <arg name="floor_model" default="" doc="the obstacle sensing's saved floor model (learn_floor writes it); empty or missing: the floor is learned at start"/>
  <arg name="obstacles_config" default="$(find omni_vision)/config/obstacles.yaml"/>
  <arg name="manager" default="vision_manager" doc="nodelet manager the tracker loads into"/>
  <arg name="start_manager" default="true" doc="false: join a manager started elsewhere (with the camera)"/>
  <arg name="load_description" default="true" doc="load robot_description (the markers' geometry)"/>
  <arg name="centroid_method" default="silhouette" doc="silhouette (a fit of each ball's edge) or saturation_weighted (the earlier centroid, to compare)"/>

  <param if="$(arg load_description)" name="robot_description"
         textfile="$(find omni_description)/urdf/omni.urdf"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" clear_params="true" args="manager"
        output="screen"/>
  <node pkg="nodelet" type="nodelet" name="marker_tracker" clear_params="true" output="screen"
        args="load omni_vision/MarkerTracker $(arg manager)">
    <!-- The loader only asks the manager to load the tracker and keeps the bond (on steady
         timers): in simulation, spare it the /clock traffic. The tracker itself runs on the
         manager's clock, which this remapping does not touch. -->
    <remap from="/clock" to="/clock_unused"/>
    <rosparam command="load" file="$(eval markers if markers else find('omni_vision') + '/config/markers.yaml')"/>
    <param name="centroid_method" value="$(arg centroid_method)"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="obstacle_sensor" clear_params="true" output="screen"
        args="load omni_vision/ObstacleSensor $(arg manager)">
    <remap from="/clock" to="/clock_unused"/>
    <rosparam command="load" file="$(arg obstacles_config)"/>
    <param name="floor_model" value="$(arg floor_model)"/>
  </node>

  <node pkg="omni_vision" type="camera_tf_publisher" name="camera_tf" clear_params="true" output="screen">
    <!-- A static transform needs no time: in simulation, spare it the /clock traffic. -->
    <remap from="/clock" to="/clock_unused"/>
    <rosparam command="load" file="$(arg extrinsics)"/>
    <param if="$(eval camera_height != '')" name="camera_height" value="$(arg camera_height)"/>
    <param if="$(eval camera_tilt_deg != '')" name="camera_tilt_deg" value="$(arg camera_tilt_deg)"/>
  </node>
</launch>
