cmake_minimum_required(VERSION 3.0.2)
project(omni_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

add_message_files(FILES SimSync.msg)
add_service_files(FILES SetDriverFault.srv SetWheelFault.srv)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs)
