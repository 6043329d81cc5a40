<?xml version="1.0"?>
<package format="3">
  <name>omni_msgs</name>
  <version>0.1.0</version>
  <description>
    Every message, service and action of the omni stack: the simulator's lockstep (SimSync), its
    world (SimState, SimObstacle) and obstacles (SpawnObstacle, RemoveObstacle),
    and the fault injection of the simulated wheels and motor drivers (SetWheelFault,
    SetDriverFault), and the path action (FollowPath). It depends on no other package of the stack.
  </description>
  <maintainer email="omni@example.com">Omni Stack Team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>actionlib_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>std_msgs</depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>
</package>
