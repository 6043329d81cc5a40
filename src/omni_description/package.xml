<?xml version="1.0"?>
<package format="3">
  <name>omni_description</name>
  <version>0.1.0</version>
  <description>
    Robot description of the four-omniwheel base: the URDF, the rviz config, the URDF readers
    every package shares (wheels, markers, the simulator's model; ROS-free) and small roscpp
    helpers (parameters, the inline callback queue, the thread guard, message conversions). It depends on no other
    package of the stack.
  </description>

  <maintainer email="omni@example.com">Omni Stack Team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>geometry_msgs</depend>
  <depend>roscpp</depend>
  <depend>eigen</depend>
  <depend>liburdfdom-dev</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- used by launch/display.launch -->
  <exec_depend>joint_state_publisher</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>std_msgs</test_depend>
</package>
