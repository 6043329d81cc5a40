<?xml version="1.0"?>
<package format="3">
  <name>omni_description</name>
  <version>0.1.0</version>
  <description>Robot description (URDF) and rviz config of the four-omniwheel base.</description>

  <maintainer email="omni@example.com">Omni Stack Team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- used by launch/display.launch -->
  <exec_depend>joint_state_publisher</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
</package>
