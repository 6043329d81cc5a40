<?xml version="1.0"?>
<package format="3">
  <name>omni_control</name>
  <version>0.1.0</version>
  <description>
    Control of the four-omniwheel base: N-wheel kinematics read from the URDF, the base
    controller (cmd_vel through inverse kinematics with limits and a timeout, wheel
    odometry) and the fixed-rate control loop around the hardware interface.
  </description>
  <maintainer email="omni@example.com">Omni Stack Team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>move_base_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>omni_description</depend>
  <depend>omni_hw</depend>
  <depend>omni_msgs</depend>
  <depend>eigen</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rospy</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>python3-rospkg</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>roslib</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>tf2_msgs</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
