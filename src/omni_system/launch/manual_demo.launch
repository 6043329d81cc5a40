<launch>
  <!-- make demo (for now): the base on the loop-back fake, driven through the paper's
       manual patterns; the launch ends when the pattern driver does. -->
  <arg name="rviz" default="false"/>
  <include file="$(find omni_system)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
  <node pkg="omni_control" type="manual_patterns.py" name="manual_patterns" clear_params="true" output="screen"
        required="true"/>
</launch>
