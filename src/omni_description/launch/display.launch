<?xml version="1.0"?>
<!-- Show the omni base URDF: robot_state_publisher, a fixed world -> base_link pose,
     zero wheel joint states from joint_state_publisher, and rviz. -->
<launch>
  <arg name="rviz" default="true" doc="start rviz with rviz/omni.rviz"/>

  <param name="robot_description" textfile="$(find omni_description)/urdf/omni.urdf"/>

  <node name="robot_state_publisher" clear_params="true" pkg="robot_state_publisher" type="robot_state_publisher"/>

  <!-- Fixed world -> base_link pose (x 0, y 1.2, z 0, no rotation), latched on /tf_static. -->
  <node name="world_to_base_link" clear_params="true" pkg="tf2_ros" type="static_transform_publisher"
        args="0 1.2 0 0 0 0 world base_link"/>

  <!-- The four continuous wheel joints at zero, read from robot_description. -->
  <node name="joint_state_publisher" clear_params="true" pkg="joint_state_publisher" type="joint_state_publisher"/>

  <node if="$(arg rviz)" name="rviz" clear_params="true" pkg="rviz" type="rviz"
        args="-d $(find omni_description)/rviz/omni.rviz"/>
</launch>
