cmake_minimum_required(VERSION 3.0.2)
project(omni_description)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

# The bottom of the stack: the URDF and what every package reads from it, plus the small
# roscpp helpers the nodes share. It depends on no package of ours.
find_package(catkin REQUIRED COMPONENTS geometry_msgs roscpp)
find_package(Eigen3 REQUIRED)
# The rosdep key of urdfdom is liburdfdom-dev (as in ROS' own urdf package); catkin_lint
# maps the two only with a rosdep database, which an offline machine does not have.
#catkin_lint: ignore missing_depend
find_package(urdfdom REQUIRED)

# omni_description_urdf: the ROS-free URDF readers (wheels, markers, the simulator's model).
# The ROS helpers (parameters, the inline callback queue, the thread guard, message
# conversions) are header-only.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_urdf
  CATKIN_DEPENDS geometry_msgs roscpp
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})

add_library(${PROJECT_NAME}_urdf src/urdf_geometry.cpp)
target_link_libraries(${PROJECT_NAME}_urdf ${urdfdom_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_urdf
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch rviz urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  # The URDF readers against the real URDF and hand-written ones.
  catkin_add_gtest(test_${PROJECT_NAME}_urdf test/test_urdf_geometry.cpp)
  target_link_libraries(test_${PROJECT_NAME}_urdf ${PROJECT_NAME}_urdf gtest_main)
  target_compile_definitions(test_${PROJECT_NAME}_urdf PRIVATE
    OMNI_URDF_PATH="${CMAKE_CURRENT_SOURCE_DIR}/urdf/omni.urdf")

  # The box corners (header only).
  catkin_add_gtest(test_box_corner test/test_box_corner.cpp)
  target_link_libraries(test_box_corner gtest_main)

  # The thread guard: death tests, no master needed.
  catkin_add_gtest(test_guarded_thread test/test_guarded_thread.cpp)
  target_link_libraries(test_guarded_thread ${catkin_LIBRARIES})

  # The inline callback queue, against a live master.
  find_package(rostest REQUIRED)
  find_package(std_msgs REQUIRED)
  add_rostest_gtest(test_inline_callback_queue test/inline_callback_queue.test test/test_inline_callback_queue.cpp)
  target_include_directories(test_inline_callback_queue SYSTEM PRIVATE ${std_msgs_INCLUDE_DIRS})
  target_link_libraries(test_inline_callback_queue ${catkin_LIBRARIES})
endif()
