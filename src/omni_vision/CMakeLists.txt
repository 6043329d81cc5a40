cmake_minimum_required(VERSION 3.0.2)
project(omni_vision)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  camera_info_manager cv_bridge diagnostic_msgs diagnostic_updater dynamic_reconfigure
  geometry_msgs image_transport nav_msgs nodelet omni_control omni_hw pluginlib rosgraph_msgs
  roscpp sensor_msgs tf2 tf2_eigen tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d videoio imgcodecs)

generate_dynamic_reconfigure_options(cfg/Tracker.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS camera_info_manager cv_bridge diagnostic_msgs diagnostic_updater
    dynamic_reconfigure geometry_msgs image_transport nav_msgs nodelet omni_control omni_hw
    pluginlib rosgraph_msgs roscpp sensor_msgs tf2 tf2_eigen tf2_ros
  DEPENDS EIGEN3 OpenCV
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# ROS-free core of the tracker: camera model (exact pixel <-> world), marker detection.
add_library(${PROJECT_NAME}_core src/camera_model.cpp src/marker_tracker.cpp)
target_link_libraries(${PROJECT_NAME}_core ${OpenCV_LIBRARIES})

set(NODELET_SOURCES src/tracker_nodelet.cpp)
set(NODELET_LIBRARIES ${PROJECT_NAME}_core)
set(INSTALL_TARGETS ${PROJECT_NAME}_core)

# @@SIM_CAMERA_CMAKE@@

# @@CAPTURE_CALIBRATION_CMAKE@@

# Thin ROS layer: every nodelet of the package, in one plugin library.
add_library(${PROJECT_NAME}_nodelets ${NODELET_SOURCES})
target_link_libraries(${PROJECT_NAME}_nodelets ${NODELET_LIBRARIES} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

# The camera -> world static transform from the extrinsics YAML.
add_executable(camera_tf_publisher src/camera_tf_publisher.cpp)
target_link_libraries(camera_tf_publisher ${PROJECT_NAME}_core ${catkin_LIBRARIES})

install(TARGETS ${INSTALL_TARGETS} ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS camera_tf_publisher RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(benchmark REQUIRED)
  set(OMNI_URDF "${CMAKE_CURRENT_SOURCE_DIR}/../omni_description/urdf/omni.urdf")

  catkin_add_gtest(test_${PROJECT_NAME}_core test/test_camera_model.cpp test/test_marker_tracker.cpp)
  target_link_libraries(test_${PROJECT_NAME}_core ${PROJECT_NAME}_core gtest_main)

  # @@SIM_CAMERA_TESTS@@

  # @@CAPTURE_CALIBRATION_TESTS@@
endif()
