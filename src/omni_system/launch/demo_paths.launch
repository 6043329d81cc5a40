<launch>
  <!-- make demo-paths: the paper's manual patterns and a square, a figure 8 and a circle while
       turning, as camera-guided paths on the whole simulated system (the seed camera, 320x240,
       carpet). The monitor (omni_system/demo_paths.py) drives them through the path action,
       prints the errors against the ground truth and writes a plot of each into output_dir;
       the launch ends when it is done. -->
  <arg name="rviz" default="false"/>
  <arg name="sim_speed" default="0.0" doc="1 = real time, 0 = as fast as the CPU allows"/>
  <arg name="output_dir" default="" doc="where the plots go; empty: $ROS_HOME/demo_paths"/>
  <arg name="floor" default="carpet"/>
  <arg name="patterns" default="" doc="names to run, in order (space-separated); empty: all eight"/>

  <include file="$(find omni_system)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="sim_speed" value="$(arg sim_speed)"/>
    <arg name="floor" value="$(arg floor)"/>
  </include>
  <!-- The monitor steps the simulator with its record, so no ground-truth sample is lost. -->
  <rosparam param="control_loop/sync_clients">[/sim_camera, /follower, /demo_paths]</rosparam>
  <param name="control_loop/ground_truth_rate" value="500.0"/>

  <node pkg="omni_system" type="demo_paths.py" name="demo_paths" clear_params="true" output="screen" required="true">
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="patterns" value="$(arg patterns)" type="str"/>
  </node>
</launch>
