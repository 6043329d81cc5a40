cmake_minimum_required(VERSION 3.0.2)
project(omni_msgs)

find_package(catkin REQUIRED COMPONENTS actionlib_msgs geometry_msgs message_generation nav_msgs std_msgs)

add_message_files(FILES SimObstacle.msg SimState.msg SimSync.msg)
add_service_files(FILES RemoveObstacle.srv SetDriverFault.srv SetWheelFault.srv SpawnObstacle.srv TestWheel.srv)
add_action_files(FILES FollowPath.action)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs nav_msgs std_msgs)

catkin_package(CATKIN_DEPENDS actionlib_msgs geometry_msgs message_runtime nav_msgs std_msgs)
