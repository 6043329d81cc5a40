<?xml version="1.0"?>
<package format="3">
  <name>omni_system</name>
  <version>0.1.0</version>
  <description>
    System level: the launch files of the whole system (sim, seed_demo, robot, vision,
    driver_sim, manual_demo), the seed-experiment monitor behind `make demo` (progress, final
    errors, plot, rosbag), the simulator's lockstep client and the CUnet test bench
    (omni_system.sim_client, omni_system.cunet_harness), and the integration rostests.
    It sits above omni_control, omni_vision and omni_hw because it exercises all of them.
  </description>
  <maintainer email="omni@example.com">Omni Stack Team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>roslib</exec_depend>
  <exec_depend>rosnode</exec_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>move_base_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>diagnostic_aggregator</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>omni_hw</exec_depend>
  <exec_depend>omni_control</exec_depend>
  <exec_depend>omni_vision</exec_depend>
  <exec_depend>omni_sim</exec_depend>
  <exec_depend>omni_description</exec_depend>
  <exec_depend>omni_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <test_depend>dynamic_reconfigure</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>visualization_msgs</test_depend>
  <test_depend>python3-opencv</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>tf2_msgs</test_depend>
  <!-- the rviz click test: rviz (an exec_depend, for sim.launch) on a virtual display, driven by xdotool -->
  <test_depend>xvfb</test_depend>
  <test_depend>xdotool</test_depend>
  <!-- libX11 through ctypes: the render window's geometry -->
  <test_depend>libx11</test_depend>
  <test_depend>imagemagick</test_depend>
</package>
