<launch>
  <!-- make demo-obstacle: the seed run (0, 1.2) -> (0.40, 2.00) with a box 0.25 x 0.25 x 0.15 m
       at (0.2, 1.6), midway on the seed line; the robot goes round it under camera feedback.
       The monitor (omni_system/obstacle_demo.py) prints the figures and writes the plot. -->
  <arg name="rviz" default="false"/>
  <arg name="sim_speed" default="1.0" doc="1 = real time, 0 = as fast as the CPU allows"/>
  <arg name="output_dir" default="" doc="where the plot and result go; empty: ./output/demo_obstacle"/>
  <arg name="obstacles" value="$(find omni_system)/config/demo_obstacle.yaml"/>
  <include file="$(find omni_system)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="sim_speed" value="$(arg sim_speed)"/>
    <arg name="start_x" value="0.0"/>
    <arg name="start_y" value="1.2"/>
    <arg name="obstacles" value="$(arg obstacles)"/>
  </include>
  <node pkg="omni_system" type="obstacle_demo.py" name="obstacle_demo" clear_params="true" output="screen" required="true">
    <param name="goal_x" value="0.4"/>
    <param name="goal_y" value="2.0"/>
    <param name="obstacles" value="$(arg obstacles)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
  </node>
</launch>
