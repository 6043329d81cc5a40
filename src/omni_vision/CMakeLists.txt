cmake_minimum_required(VERSION 3.0.2)
project(omni_vision)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  actionlib camera_calibration_parsers camera_info_manager cv_bridge diagnostic_msgs diagnostic_updater dynamic_reconfigure
  geometry_msgs image_transport nav_msgs nodelet omni_description omni_msgs pluginlib roscpp
  rosgraph_msgs roslib sensor_msgs std_srvs tf2 tf2_eigen tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d videoio imgcodecs)

generate_dynamic_reconfigure_options(cfg/TrackerParams.cfg cfg/ObstacleParams.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_colours ${PROJECT_NAME}_core ${PROJECT_NAME}_obstacles
  CATKIN_DEPENDS actionlib camera_calibration_parsers camera_info_manager cv_bridge diagnostic_msgs diagnostic_updater
    dynamic_reconfigure geometry_msgs image_transport nav_msgs nodelet omni_description omni_msgs
    pluginlib roscpp rosgraph_msgs roslib sensor_msgs std_srvs tf2 tf2_eigen tf2_ros
  DEPENDS EIGEN3 OpenCV
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# ROS-free core of the tracker: camera model (exact pixel <-> world), marker detection.
add_library(${PROJECT_NAME}_core src/ball_silhouette.cpp src/camera_model.cpp src/marker_tracker.cpp)
target_link_libraries(${PROJECT_NAME}_core ${OpenCV_LIBRARIES})

# ROS-free obstacle sensing: floor model, segmentation, floor grid geometry, self-mask, map.
add_library(${PROJECT_NAME}_obstacles src/floor_grid.cpp src/floor_model.cpp src/floor_segmenter.cpp
  src/obstacle_map.cpp src/obstacle_sensor.cpp src/robot_self_mask.cpp)
# omni_description: the URDF hull outlines (ROS-free).
target_link_libraries(${PROJECT_NAME}_obstacles ${PROJECT_NAME}_core ${omni_description_LIBRARIES} ${OpenCV_LIBRARIES})

# Extrinsic calibration (ROS-free): camera pose in world from measured floor points, its check
# against the odometry; the calibration tools' YAML files.
add_library(${PROJECT_NAME}_calibration src/extrinsic_calibration.cpp src/extrinsic_check.cpp src/yaml_file.cpp)
target_link_libraries(${PROJECT_NAME}_calibration ${PROJECT_NAME}_core ${OpenCV_LIBRARIES})

# calibrate_extrinsics --camera-info CAMERA.yaml --points POINTS.yaml --output EXTRINSICS.yaml
add_executable(calibrate_extrinsics src/calibrate_extrinsics.cpp src/extrinsic_verify.cpp)
target_link_libraries(calibrate_extrinsics ${PROJECT_NAME}_calibration ${catkin_LIBRARIES})
add_dependencies(calibrate_extrinsics ${catkin_EXPORTED_TARGETS})
install(TARGETS calibrate_extrinsics RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Colour calibration (ROS-free): saturated blobs, the marker pair among them, HSV ranges fitted
# to the balls' pixels, checked with the tracker; the markers YAML.
add_library(${PROJECT_NAME}_colours src/colour_blobs.cpp src/colour_calibration.cpp src/hsv_range_fit.cpp
  src/marker_pair_search.cpp src/markers_yaml.cpp)
target_link_libraries(${PROJECT_NAME}_colours ${PROJECT_NAME}_calibration ${PROJECT_NAME}_core ${OpenCV_LIBRARIES})

# calibrate_colours [--frames N] [--out FILE] [--base FILE]: on the running camera.
add_executable(calibrate_colours src/calibrate_colours.cpp)
target_link_libraries(calibrate_colours ${PROJECT_NAME}_colours ${catkin_LIBRARIES})
add_dependencies(calibrate_colours ${catkin_EXPORTED_TARGETS})
install(TARGETS calibrate_colours RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Thin ROS layer: every nodelet of the package (camera capture, tracker, obstacle sensing), in
# one plugin library.
add_library(${PROJECT_NAME}_nodelets src/capture_nodelet.cpp src/obstacle_nodelet.cpp src/tracker_nodelet.cpp)
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core ${PROJECT_NAME}_obstacles ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

# The camera -> world static transform from the extrinsics YAML.
add_executable(camera_tf_publisher src/camera_tf_publisher.cpp)
target_link_libraries(camera_tf_publisher ${PROJECT_NAME}_core ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_calibration ${PROJECT_NAME}_colours ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_obstacles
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

  catkin_add_gtest(test_${PROJECT_NAME}_core test/test_ball_silhouette.cpp test/test_camera_model.cpp
    test/test_marker_tracker.cpp)
  target_link_libraries(test_${PROJECT_NAME}_core ${PROJECT_NAME}_core gtest_main)

  # Colour calibration on synthetic frames, exact and noisy, and its refusals.
  catkin_add_gtest(test_${PROJECT_NAME}_colours test/test_colour_blobs.cpp test/test_colour_calibration.cpp
    test/test_hsv_range_fit.cpp test/test_marker_pair_search.cpp test/test_markers_yaml.cpp)
  target_link_libraries(test_${PROJECT_NAME}_colours ${PROJECT_NAME}_colours gtest_main)
  target_compile_definitions(test_${PROJECT_NAME}_colours PRIVATE
    MARKERS_YAML_PATH="${CMAKE_CURRENT_SOURCE_DIR}/config/markers.yaml")

  catkin_add_executable_with_gtest(bench_tracker test/bench_tracker.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(bench_tracker ${PROJECT_NAME}_core benchmark::benchmark)
  add_dependencies(tests bench_tracker)

  # Obstacle sensing on synthetic frames of the seed camera (test/obstacle_scene.hpp).
  catkin_add_gtest(test_${PROJECT_NAME}_obstacles test/test_floor_model.cpp test/test_floor_segmenter.cpp
    test/test_floor_grid.cpp test/test_obstacle_map.cpp test/test_robot_self_mask.cpp)
  target_link_libraries(test_${PROJECT_NAME}_obstacles ${PROJECT_NAME}_obstacles gtest_main)
  target_compile_definitions(test_${PROJECT_NAME}_obstacles PRIVATE OMNI_URDF_PATH="${OMNI_URDF}")

  catkin_add_executable_with_gtest(bench_obstacles test/bench_obstacles.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(bench_obstacles ${PROJECT_NAME}_obstacles benchmark::benchmark)
  target_compile_definitions(bench_obstacles PRIVATE OMNI_URDF_PATH="${OMNI_URDF}")
  add_dependencies(tests bench_obstacles)

  catkin_add_gtest(test_${PROJECT_NAME}_calibration test/test_extrinsic_calibration.cpp
    test/test_extrinsic_check.cpp test/test_calibrate_extrinsics_cli.cpp)
  target_link_libraries(test_${PROJECT_NAME}_calibration ${PROJECT_NAME}_calibration
    ${PROJECT_NAME}_core gtest_main)
  target_compile_definitions(test_${PROJECT_NAME}_calibration PRIVATE
    CALIBRATE_EXTRINSICS_PATH="$<TARGET_FILE:calibrate_extrinsics>")
  add_dependencies(test_${PROJECT_NAME}_calibration calibrate_extrinsics)
  add_rostest(test/capture.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  # Intrinsics from OpenCV's sample chessboard photos through Debian's camera_calibration.
  add_rostest(test/intrinsics.test DEPENDENCIES ${PROJECT_NAME}_nodelets camera_tf_publisher)
endif()
