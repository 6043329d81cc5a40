cmake_minimum_required(VERSION 3.0.2)
project(omni_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS camera_info_manager diagnostic_msgs diagnostic_updater image_transport
  nav_msgs nodelet omni_description omni_hw omni_msgs pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs
  visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
# Bullet through its own pkg-config file: the float64 build, whose flags carry
# BT_USE_DOUBLE_PRECISION, so that the headers always match the libraries.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED bullet-float64)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_camera ${PROJECT_NAME}_drivers ${PROJECT_NAME}_obstacles ${PROJECT_NAME}_ros
    ${PROJECT_NAME}_world
  CATKIN_DEPENDS camera_info_manager diagnostic_msgs diagnostic_updater image_transport nav_msgs nodelet
    omni_description omni_hw omni_msgs pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs visualization_msgs
  DEPENDS EIGEN3 OpenCV
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${BULLET_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# ROS-free core: the motor driver's PI loop on the motor, and the motor-driver stations on
# CUnet (the driver simulator's).
add_library(${PROJECT_NAME}_drivers src/driver_station.cpp src/motor_driver.cpp src/station_wiring.cpp src/unit_faults.cpp)
target_link_libraries(${PROJECT_NAME}_drivers ${omni_hw_LIBRARIES})

# ROS-free core: the Bullet world with the base in it and the RobotHW over it, and the
# lockstep barrier.
# ROS-free core: an obstacle of the world (its pose over time), for the physics and the camera.
add_library(${PROJECT_NAME}_obstacles src/obstacle.cpp)

add_library(${PROJECT_NAME}_world src/lockstep_barrier.cpp src/omni_physics.cpp src/sim_robot_hw.cpp
  src/true_geometry.cpp)
target_compile_options(${PROJECT_NAME}_world PUBLIC ${BULLET_CFLAGS_OTHER})
target_link_libraries(${PROJECT_NAME}_world ${PROJECT_NAME}_drivers ${PROJECT_NAME}_obstacles ${BULLET_LDFLAGS})

# ROS-free simulated camera: when frames are taken, and ray-cast images of the robot's
# marker balls and chassis on a textured floor, with its own projection code (none of the
# tracker's).
add_library(${PROJECT_NAME}_camera src/floor_texture.cpp src/frame_scheduler.cpp src/image_noise.cpp
  src/sim_camera_renderer.cpp)
target_link_libraries(${PROJECT_NAME}_camera ${PROJECT_NAME}_obstacles ${OpenCV_LIBRARIES})

# Thin ROS layer: the drivers' parameters and the obstacles' messages; the simulated base as the hardware plugin "bullet"
# (ground truth, wheel faults, the clock); the simulated camera nodelet; the CUnet driver
# simulator (launch/driver_sim.launch).
add_library(${PROJECT_NAME}_ros src/driver_params_ros.cpp src/obstacle_ros.cpp)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_drivers ${PROJECT_NAME}_obstacles ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})
add_library(${PROJECT_NAME}_hardware src/bullet_hardware_plugin.cpp src/ground_truth_robot_hw.cpp
  src/lockstep_clock.cpp)
target_link_libraries(${PROJECT_NAME}_hardware ${PROJECT_NAME}_ros ${PROJECT_NAME}_world ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_hardware ${catkin_EXPORTED_TARGETS})
add_library(${PROJECT_NAME}_nodelets src/sim_camera_nodelet.cpp)
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_camera ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})
add_executable(cunet_driver_sim src/cunet_driver_sim_node.cpp)
target_link_libraries(cunet_driver_sim ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
add_dependencies(cunet_driver_sim ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}_camera ${PROJECT_NAME}_drivers ${PROJECT_NAME}_hardware ${PROJECT_NAME}_nodelets
  ${PROJECT_NAME}_obstacles
  ${PROJECT_NAME}_ros ${PROJECT_NAME}_world
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS cunet_driver_sim RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES hardware_plugins.xml nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/bad_parameters.test)
  set(OMNI_URDF "${CMAKE_CURRENT_SOURCE_DIR}/../omni_description/urdf/omni.urdf")
  catkin_add_gtest(test_${PROJECT_NAME}_world test/test_omni_physics.cpp test/test_obstacles.cpp test/test_true_geometry.cpp
    test/test_lockstep_barrier.cpp)
  target_link_libraries(test_${PROJECT_NAME}_world ${PROJECT_NAME}_world gtest_main)
  # The motor driver, and the CUnet hardware interface against the simulated driver stations.
  catkin_add_gtest(test_${PROJECT_NAME}_drivers test/test_motor_driver.cpp test/test_unit_faults.cpp
    test/test_cunet_robot_hw.cpp)
  target_link_libraries(test_${PROJECT_NAME}_drivers ${PROJECT_NAME}_drivers gtest_main)
  # The control loop's runaway stop against both simulated plants of a lifted wheel (and the
  # benchmark below: the control loop's core).
  find_package(omni_control REQUIRED)
  catkin_add_gtest(test_runaway_stop test/test_runaway_stop.cpp)
  target_include_directories(test_runaway_stop SYSTEM PRIVATE ${omni_control_INCLUDE_DIRS})
  target_link_libraries(test_runaway_stop ${PROJECT_NAME}_world ${omni_control_LIBRARIES} gtest_main)

  # The renderer against cv::projectPoints, the frame schedule. The tests of the camera in lockstep with the
  # simulator and the tracker's accuracy on its frames are omni_system's.
  catkin_add_gtest(test_sim_camera_renderer test/test_sim_camera_renderer.cpp test/test_sim_camera_obstacles.cpp
    test/test_frame_scheduler.cpp test/test_image_noise.cpp)
  target_link_libraries(test_sim_camera_renderer ${PROJECT_NAME}_camera ${OpenCV_LIBRARIES} gtest_main)

  # Benchmarks are built with the tests and run by `make bench`, never as tests.
  find_package(benchmark REQUIRED)
  catkin_add_executable_with_gtest(bench_sim_camera test/bench_sim_camera.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(bench_sim_camera ${PROJECT_NAME}_camera ${OpenCV_LIBRARIES} benchmark::benchmark)
  add_dependencies(tests bench_sim_camera)
  # The authenticated frames beside the CRC-only ones; the 1 kHz five-station cycle.
  catkin_add_executable_with_gtest(bench_cunet test/bench_cunet.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(bench_cunet ${PROJECT_NAME}_drivers benchmark::benchmark)
  add_dependencies(tests bench_cunet)
  # The simulated base under the base controller, beside the loop-back fake.
  catkin_add_executable_with_gtest(bench_sim_real_time_factor test/bench_sim_real_time_factor.cpp EXCLUDE_FROM_ALL)
  target_include_directories(bench_sim_real_time_factor SYSTEM PRIVATE ${omni_control_INCLUDE_DIRS})
  target_link_libraries(bench_sim_real_time_factor ${PROJECT_NAME}_world ${omni_control_LIBRARIES}
    ${catkin_LIBRARIES} benchmark::benchmark)
  target_compile_definitions(bench_sim_real_time_factor PRIVATE OMNI_URDF_PATH="${OMNI_URDF}")
  add_dependencies(tests bench_sim_real_time_factor)
endif()
